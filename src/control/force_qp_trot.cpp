#include "control/force_qp_trot.hpp"

#include "control/payload.hpp"

namespace pinnpc::control {

ForceQpTrot::ForceQpTrot(const RobotDescription& robot, const LocomotionAssemblySettings& locomotion,
                         const locomotion::ReferenceSettings& reference, const StanceForceQpSettings& qp,
                         const PosePidSettings& pid, dynamics::PayloadModel payload_model)
    : robot_(robot),
      legs_(robot, locomotion),
      ref_(reference),
      qp_(qp),
      pid_(pid),
      payload_model_(payload_model),
      robot_srb_(dynamics::srb_params_from_robot(robot)) {
  body_.com_B = robot.com_B;
  body_.inertia_B = robot.inertia_B;
}

const ForceQpTrot::WrenchBody& ForceQpTrot::wrench_body(const dynamics::PayloadEstimate& payload) noexcept {
  if (payload == body_payload_) return body_;
  body_payload_ = payload;
  const mpc::HorizonData::PayloadBody b = payload_body(payload_model_, robot_.payload_box, payload);
  if (b.composite && b.mass_kg > 0.0) {
    // A valid robot plus a payload of mass > 0 with a box's inertia: composite_srb_params does not throw.
    const dynamics::SrbParams c =
        dynamics::composite_srb_params(robot_srb_, b.mass_kg, b.com_B, b.inertia_B);
    body_.com_B = c.com_B;
    body_.inertia_B = c.inertia_B;
  } else {
    body_.com_B = robot_.com_B;
    body_.inertia_B = robot_.inertia_B;
  }
  return body_;
}

void ForceQpTrot::begin(const RobotMeasurement& m, const State& x, double yaw0,
                        const dynamics::PayloadEstimate& payload, Input& F0) noexcept {
  const double t_start = legs_.begin(m.t);  // stand_time of standing under the controller first
  ref_.start(t_start, x(sx::p), x(sx::p + 1), yaw0);
  pid_.reset();
  F0.setZero();
  const double weight = (robot_.mass_total + payload.mass_kg) * kGravity;
  for (int l = 0; l < kNumLegs; ++l) F0(3 * l + 2) = weight / kNumLegs;
  qp_.reset(F0);
}

}  // namespace pinnpc::control
