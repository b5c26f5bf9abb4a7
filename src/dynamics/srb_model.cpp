#include "dynamics/srb_model.hpp"

#include <cmath>

#include "common/rotation.hpp"

namespace pinnpc::dynamics {

namespace {

// ∂(E(Θ)⁻¹ ω)/∂Θ for fixed ω (3×3). E⁻¹ depends on pitch θ and yaw ψ only; with
// a = cψ ωx + sψ ωy and b = −sψ ωx + cψ ωy, E⁻¹ ω = [a / cθ, b, a tθ + ωz].
Mat3 euler_rate_jacobian_rpy(const Vec3& rpy, const Vec3& w) {
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  const double a = cy * w.x() + sy * w.y();
  const double b = -sy * w.x() + cy * w.y();
  const double inv_cp = 1.0 / cp;
  Mat3 D;
  D << 0.0, a * sp * inv_cp * inv_cp, b * inv_cp,
       0.0, 0.0, -a,
       0.0, a * inv_cp * inv_cp, b * sp * inv_cp;
  return D;
}

// The shared evaluation; with J != nullptr the analytic Jacobians are written too.
// ∂R/∂Θ_k = [E_k]× R (E_k: column k of E(Θ)) gives, for Y = R X Rᵀ and fixed a,
// ∂(Y a)/∂Θ = −[Y a]× E + Y [a]× E, used for I_W, I_W⁻¹ and c_W = R com_B.
State evaluate(const SrbParams& prm, const Mat3& inertia_inv_B, const State& x, const Input& u,
               const FootVecs& r_c, const Payload& pl, SrbJacobians* J) {
  const Vec3 rpy = x.segment<3>(sx::theta);
  const Vec3 v = x.segment<3>(sx::v);
  const Vec3 w = x.segment<3>(sx::w);
  const double gyro = prm.gyroscopic ? 1.0 : 0.0;

  const Mat3 R = rotation_from_rpy(rpy);
  const Mat3 Einv = omega_world_to_euler_rate(rpy);
  const double inv_mass = 1.0 / (prm.mass + pl(0));
  const Vec3 c = R * prm.com_B;

  Vec3 F_sum = Vec3::Zero();
  Vec3 tau = Vec3::Zero();
  for (int i = 0; i < kNumLegs; ++i) {
    const Vec3 F = u.segment<3>(3 * i);
    F_sum += F;
    tau += (r_c.segment<3>(3 * i) - c).cross(F);
  }
  const Vec3 L = R * (prm.inertia_B * (R.transpose() * w));  // I_W ω, about the CoM
  const Vec3 n = tau - gyro * w.cross(L);                     // net moment about the CoM
  const Vec3 alpha0 = R * (inertia_inv_B * (R.transpose() * n));
  const Vec3 alpha = alpha0 + pl.segment<3>(1);
  const Vec3 wxc = w.cross(c);

  State xdot;
  xdot.segment<3>(sx::p) = v;
  xdot.segment<3>(sx::theta) = Einv * w;
  xdot.segment<3>(sx::v) = F_sum * inv_mass - prm.gravity * Vec3::UnitZ() - alpha.cross(c) - w.cross(wxc);
  xdot.segment<3>(sx::w) = alpha;
  if (J == nullptr) return xdot;

  const Mat3 E = euler_rate_to_omega_world(rpy);
  const Mat3 I_W = R * prm.inertia_B * R.transpose();
  const Mat3 Iinv_W = R * inertia_inv_B * R.transpose();
  const Mat3 Sc = skew(c);
  const Mat3 Sw = skew(w);
  const Mat3 dc_dth = -Sc * E;

  // ω̇ = α
  const Mat3 dtau_dth = skew(F_sum) * dc_dth;
  const Mat3 dL_dth = -skew(L) * E + I_W * Sw * E;
  const Mat3 dn_dth = dtau_dth - gyro * Sw * dL_dth;
  const Mat3 dn_dw = -gyro * (Sw * I_W - skew(L));
  const Mat3 dalpha_dth = -skew(alpha0) * E + Iinv_W * skew(n) * E + Iinv_W * dn_dth;
  const Mat3 dalpha_dw = Iinv_W * dn_dw;
  // v̇ = ΣF/M − g e_z + c × α − ω × (ω × c)
  const Mat3 dacc_dth = Sc * dalpha_dth - skew(alpha) * dc_dth - Sw * Sw * dc_dth;
  const Mat3 dacc_dw = Sc * dalpha_dw + skew(wxc) + Sw * Sc;

  J->A.setZero();
  J->A.block<3, 3>(sx::p, sx::v).setIdentity();
  J->A.block<3, 3>(sx::theta, sx::theta) = euler_rate_jacobian_rpy(rpy, w);
  J->A.block<3, 3>(sx::theta, sx::w) = Einv;
  J->A.block<3, 3>(sx::v, sx::theta) = dacc_dth;
  J->A.block<3, 3>(sx::v, sx::w) = dacc_dw;
  J->A.block<3, 3>(sx::w, sx::theta) = dalpha_dth;
  J->A.block<3, 3>(sx::w, sx::w) = dalpha_dw;

  J->B.setZero();
  for (int i = 0; i < kNumLegs; ++i) {
    const Mat3 dalpha_dF = Iinv_W * skew(r_c.segment<3>(3 * i) - c);
    J->B.block<3, 3>(sx::w, 3 * i) = dalpha_dF;
    J->B.block<3, 3>(sx::v, 3 * i) = Sc * dalpha_dF;
    J->B.block<3, 3>(sx::v, 3 * i).diagonal().array() += inv_mass;
  }

  J->G.setZero();
  J->G.block<3, 1>(sx::v, 0) = -F_sum * (inv_mass * inv_mass);
  J->G.block<3, 3>(sx::v, 1) = Sc;
  J->G.block<3, 3>(sx::w, 1).setIdentity();
  return xdot;
}

}  // namespace

SrbModel::SrbModel(const SrbParams& params, const std::string& source) : params_(params) {
  params_.validate(source);
  inertia_inv_B_ = params_.inertia_B.inverse();
}

State SrbModel::f(const State& x, const Input& u, const FootVecs& r_c, const Payload& w) const noexcept {
  return evaluate(params_, inertia_inv_B_, x, u, r_c, w, nullptr);
}

State SrbModel::f_jacobians(const State& x, const Input& u, const FootVecs& r_c, const Payload& w,
                            SrbJacobians& J) const noexcept {
  return evaluate(params_, inertia_inv_B_, x, u, r_c, w, &J);
}

Payload SrbModel::payload_params(const Vec3& rpy, double m_p, const Vec3& r_p_B) const noexcept {
  const Mat3 R = rotation_from_rpy(rpy);
  const Vec3 torque = (R * r_p_B).cross(Vec3(0.0, 0.0, -m_p * params_.gravity));
  Payload pl;
  pl(0) = m_p;
  pl.segment<3>(1) = R * (inertia_inv_B_ * (R.transpose() * torque));
  return pl;
}

Payload SrbModel::payload_params(const Vec3& rpy, const PayloadEstimate& payload) const noexcept {
  const Mat3 R = rotation_from_rpy(rpy);
  const Vec3 torque = payload.gravity_moment_W(R, params_.com_B, params_.gravity);
  Payload pl;
  pl(0) = payload.mass_kg;
  pl.segment<3>(1) = R * (inertia_inv_B_ * (R.transpose() * torque));
  return pl;
}

}  // namespace pinnpc::dynamics
