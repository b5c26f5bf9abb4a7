#include "control/opi_stand_controller.hpp"

#include <Eigen/LU>
#include <algorithm>

#include "common/rotation.hpp"

namespace pinnpc::control {

void OpiStandSettings::validate() const {
  stand.validate();
  ident.validate();
}

namespace {
StandSettings nominal(StandSettings s) {
  s.mass_model = false;
  return s;
}
}  // namespace

OpiStandController::OpiStandController(const RobotDescription& robot,
                                                   const OpiStandSettings& settings)
    : robot_(robot),
      settings_(settings),
      stand_(robot, nominal(settings.stand)),
      identifier_(robot, settings.ident) {
  settings_.validate();
  telemetry_.stance.fill(true);
}

void OpiStandController::reset(const RobotMeasurement& m) {
  stand_.reset(m);
  identifier_.reset(m);
  R_ref_ = rotation_from_rpy(Vec3(0.0, 0.0, stand_.telemetry().x_ref(sx::theta + 2)));
  telemetry_ = stand_.telemetry();
  telemetry_.tracking = false;
  telemetry_.mass_est_kg = 0.0;
  telemetry_.identification_done = identifier_.done();
  telemetry_.identification_settled_s = -1.0;
}

void OpiStandController::step(const RobotMeasurement& m, Vec12& tau) noexcept {
  identifier_.update(m);
  stand_.step(m, tau);
  const ident::PayloadIdentifier& id = identifier_;
  const Vec3 F_nominal(0.0, 0.0, stand_.model_mass() * kGravity / kNumLegs);
  for (int l = 0; l < kNumLegs; ++l) telemetry_.u_cmd.segment<3>(3 * l) = F_nominal;
  if (settings_.feedforward) {
    // Vertical foot forces f (4) with Σ f = (m + m̂_p) g and the moment I_W u_aux in x, y:
    // least norm, f = Aᵀ (A Aᵀ)⁻¹ b.
    const Eigen::AngleAxisd e_aa(id.R_WB() * R_ref_.transpose());
    const Vec3 e1 = e_aa.angle() * e_aa.axis();
    const Vec3 moment = id.inertia_W() * id.auxiliary_control(e1);
    const Vec3 c_W = id.R_WB() * robot_.com_B;
    Eigen::Matrix<double, 3, 4> A;
    for (int l = 0; l < kNumLegs; ++l) {
      const Vec3 r = m.p_WF[l] - m.p_WB - c_W;
      A.col(l) << 1.0, r.y(), -r.x();
    }
    const double weight = (robot_.mass_total + std::max(0.0, id.payload_mass())) * kGravity;
    const Vec3 b(weight, moment.x(), moment.y());
    const Vec4 f = A.transpose() * (A * A.transpose()).inverse() * b;
    for (int l = 0; l < kNumLegs; ++l) {
      const Vec3 F(0.0, 0.0, f(l));
      if (!F.allFinite()) continue;
      tau.segment<3>(kJointsPerLeg * l) -= m.J_F[l].transpose() * (F - F_nominal);
      telemetry_.u_cmd.segment<3>(3 * l) = F;
    }
  }
  const ControllerTelemetry& st = stand_.telemetry();
  telemetry_.x = st.x;
  telemetry_.x_ref = st.x_ref;
  telemetry_.tracking = false;
  telemetry_.mass_est_kg = id.payload_mass();
  telemetry_.p_est = id.payload_p();
  telemetry_.offset_est_m = id.estimate().p_BP_B;
  telemetry_.identification_done = id.done();
  telemetry_.identification_settled_s = id.settled_time();
}

}  // namespace pinnpc::control
