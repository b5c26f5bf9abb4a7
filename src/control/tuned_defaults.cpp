#include "control/tuned_defaults.hpp"

namespace pinnpc::control {

void scale_mpc_weights(mpc::MpcSettings& s, const GainMultipliers& g) noexcept {
  s.q_weights.head<6>() *= g.q_pose;
  s.q_weights.tail<6>() *= g.q_twist;
  s.r_weights *= g.r;
}

void scale_pid_gains(PosePidSettings& p, const GainMultipliers& g) noexcept {
  p.kp_position *= g.kp;
  p.kp_orientation *= g.kp;
  p.kd_position *= g.kd;
  p.kd_orientation *= g.kd;
  p.ki_position *= g.ki;
  p.ki_orientation *= g.ki;
}

CmpcSettings default_cmpc_settings(PayloadKnowledge knowledge) {
  CmpcSettings s;
  s.payload.knowledge = knowledge;
  return s;
}

AcqlSettings default_acql_settings() {
  AcqlSettings s;
  return s;
}

OpiPinnpcSettings default_opi_pinnpc_settings(NmpcModel model) {
  OpiPinnpcSettings s;
  (void)model;
  return s;
}

}  // namespace pinnpc::control
