#pragma once
// Multipliers of a controller's default gains: what the tuning protocol searches over
// (docs/tuning.md) and what a scenario's `controller: {…, gains: {…}}` sets.

#include <string_view>

namespace pinnpc::control {

struct GainMultipliers {  // all > 0; 1 keeps a gain
  double q_pose = 1.0;   // MPC Q rows of p and Θ (cmpc, opi-pinnpc, l1-mpc)
  double q_twist = 1.0;  // MPC Q rows of v and ω (cmpc, opi-pinnpc, l1-mpc)
  double r = 1.0;        // MPC R, the Δu weights (cmpc, opi-pinnpc, l1-mpc)
  double kp = 1.0;       // pose PID proportional gains, position and orientation (acql, opi-pinnpc)
  double kd = 1.0;       // pose PID derivative gains (acql, opi-pinnpc)
  double ki = 1.0;       // pose PID integral gains (acql, opi-pinnpc)
  double omega_c = 1.0;  // L1 filter cut-offs ω_c, all six axes (l1-mpc)
  double a_m = 1.0;      // L1 state predictor's poles a (A_s = −diag(a)), all six axes (l1-mpc)
  double qp_force = 1.0;   // stance-force QP: S's weights of the force rows (acql, opi-pinnpc)
  double qp_moment = 1.0;  // stance-force QP: S's weights of the moment rows (acql, opi-pinnpc)
  double qp_reg = 1.0;     // stance-force QP: the regularization α ‖F‖² (acql, opi-pinnpc)
};

// The range of a multiplier a scenario's `gains:` accepts (and the adoption's gain search stays in).
inline constexpr double kGainMultiplierMin = 1e-3, kGainMultiplierMax = 1e3;

// The multiplier named `name` (the field names above, as scenarios and robot maps spell them),
// nullptr for another name.
inline double* gain_field(GainMultipliers& g, std::string_view name) noexcept {
  if (name == "q_pose") return &g.q_pose;
  if (name == "q_twist") return &g.q_twist;
  if (name == "r") return &g.r;
  if (name == "kp") return &g.kp;
  if (name == "kd") return &g.kd;
  if (name == "ki") return &g.ki;
  if (name == "omega_c") return &g.omega_c;
  if (name == "a_m") return &g.a_m;
  if (name == "qp_force") return &g.qp_force;
  if (name == "qp_moment") return &g.qp_moment;
  if (name == "qp_reg") return &g.qp_reg;
  return nullptr;
}

}  // namespace pinnpc::control
