#include "mpc/convex_predictor.hpp"

#include <cmath>

#include "common/rotation.hpp"

namespace pinnpc::mpc {

ConvexSrbPredictor::ConvexSrbPredictor(const dynamics::SrbParams& params, const std::string& source)
    : params_(params) {
  params_.validate(source);
  inertia_inv_B_ = params_.inertia_B.inverse();
}

ModelStructure ConvexSrbPredictor::structure() const {
  ModelStructure s;
  s.A = Mask12::Identity();
  for (int i = 0; i < 3; ++i) s.A(sx::p + i, sx::v + i) = true;
  // Rz(ψ)ᵀ = [c s 0; −s c 0; 0 0 1]
  s.A.block<2, 2>(sx::theta, sx::w).setConstant(true);
  s.A(sx::theta + 2, sx::w + 2) = true;
  s.B = Mask12::Constant(true);
  return s;
}

void ConvexSrbPredictor::linearize(const HorizonData& data, int k, double dt, const State& /*x_bar*/,
                                   const Input& /*u_bar*/, AffineModel& out) const noexcept {
  const double yaw = data.x_ref[k](sx::theta + 2);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Mat3 Rz;
  Rz << cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0;
  // The body: the robot with the paper's payload terms (m_p in the mass, p its weight's angular
  // acceleration), or the composite of robot and payload (gravity at the composite CoM).
  const HorizonData::PayloadBody& pb = data.payload_body;
  const bool composite = pb.composite && pb.mass_kg > 0.0;
  if (composite && (!composite_valid_ || !pb.same_as(composite_key_))) {
    composite_ = dynamics::composite_srb_params(params_, pb.mass_kg, pb.com_B, pb.inertia_B);
    composite_inertia_inv_B_ = composite_.inertia_B.inverse();
    composite_key_ = pb;
    composite_valid_ = true;
  }
  const dynamics::SrbParams& body = composite ? composite_ : params_;
  const Mat3& inertia_inv_B = composite ? composite_inertia_inv_B_ : inertia_inv_B_;
  const Mat3 Iinv_W = Rz * inertia_inv_B * Rz.transpose();
  const Vec3 c = Rz * body.com_B;
  const Mat3 Sc = skew(c);
  const double m_p = pb.composite ? 0.0 : data.payload(0);
  const Vec3 p = pb.composite ? Vec3::Zero() : Vec3(data.payload.segment<3>(1));
  const double inv_mass = 1.0 / (body.mass + m_p);
  const FootVecs& r = data.r_c[k];

  // Continuous B_c rows of v̇ and ω̇, and the affine term g_c.
  Eigen::Matrix<double, 3, 12> Bv, Bw;
  for (int i = 0; i < kNumLegs; ++i) {
    const Mat3 dw = Iinv_W * skew(r.segment<3>(3 * i) - c);
    Bw.block<3, 3>(0, 3 * i) = dw;
    Bv.block<3, 3>(0, 3 * i) = Sc * dw;
    Bv.block<3, 3>(0, 3 * i).diagonal().array() += inv_mass;
  }
  const Vec3 gw = p;
  const Vec3 gv = Vec3(0.0, 0.0, -body.gravity) + Sc * p;

  // Discretization: rows of p and Θ pick up the dt²/2 A_c terms (A_c maps v → ṗ, ω → Θ̇).
  const double h2 = 0.5 * dt * dt;
  out.A.setIdentity();
  out.A.block<3, 3>(sx::p, sx::v) = dt * Mat3::Identity();
  out.A.block<3, 3>(sx::theta, sx::w) = dt * Rz.transpose();
  out.B.block<3, 12>(sx::p, 0) = h2 * Bv;
  out.B.block<3, 12>(sx::theta, 0) = h2 * Rz.transpose() * Bw;
  out.B.block<3, 12>(sx::v, 0) = dt * Bv;
  out.B.block<3, 12>(sx::w, 0) = dt * Bw;
  out.c.segment<3>(sx::p) = h2 * gv;
  out.c.segment<3>(sx::theta) = h2 * Rz.transpose() * gw;
  out.c.segment<3>(sx::v) = dt * gv;
  out.c.segment<3>(sx::w) = dt * gw;
}

}  // namespace pinnpc::mpc
