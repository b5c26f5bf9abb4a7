#pragma once
// The controller interface. A controller sees only RobotMeasurement (as a real robot's
// hardware layer gives it) and returns joint efforts; it never sees MuJoCo.
// It carries no scenario name: the controller registry of experiments/ names each
// controller and builds it (experiments/scenario/controller_registry.hpp).
#include <string>

#include "common/robot_measurement.hpp"
#include "common/types.hpp"

namespace pinnpc::mpc {
class QpLog;  // mpc/qp_log.hpp
}

namespace pinnpc::control {

// What a controller reports each tick for logging and metrics (not used for control).
struct ControllerTelemetry {
  State x = State::Zero();          // estimated state used by the controller
  State x_ref = State::Zero();      // reference at this tick
  Input u_cmd = Input::Zero();      // commanded ground reaction forces, world, N
  std::array<bool, kNumLegs> stance{};  // planned stance per leg
  bool tracking = false;            // true during the tracked (trotting) phase
  double mpc_ms = -1.0;             // wall time of the MPC update done this tick, ms; <0 if none
  double estimator_ms = -1.0;       // wall time of the state estimator's update this tick, ms; <0 if none
  int mpc_status = -1;              // mpc::MpcStatus (as int) of that update's last solve; <0 if none
  // The stance-force QP solved this tick (acql, the composites; control/stance_force_qp.hpp):
  // 0 by the active set, 1 by the ADMM fallback, 2 failed (the previous forces kept); <0 if none.
  int force_qp_path = -1;
  // Online adaptation of the MPC's model (opi-pinnpc's `adaptation: rls`): the wall time of its
  // update this tick (ms, within mpc_ms; < 0 if none), the residual acceleration in use
  // [d_v m/s², d_ω rad/s²] world, and the monitor's resets so far.
  double adaptation_ms = -1.0;
  Vec6 accel_residual = Vec6::Zero();
  int adaptation_resets = 0;
  // its monitor: the exponentially weighted RMS of the model's one-step residual acceleration,
  // and of the residual left after the adaptation's correction (OnlineResidual's mean squares)
  double adaptation_model_rms = 0.0, adaptation_adapted_rms = 0.0;
  // Payload estimate ω̂ = [m̂_p, p̂] and derived CoM offset estimate (torso frame).
  double mass_est_kg = 0.0;
  Vec3 p_est = Vec3::Zero();
  Vec3 offset_est_m = Vec3::Zero();
  bool identification_done = false;
  // s, time at which the payload estimate settled (e ≤ e_threshold, docs/ident.md); < 0 if it
  // has not (yet) or the controller does not identify.
  double identification_settled_s = -1.0;
  // s, the last payload change detected during the trot by a continuous identification
  // (docs/ident.md "Continuous identification during the trot"); < 0 if none.
  double identification_change_s = -1.0;
  // Per joint (12, order of q): |τ| the leg controller asked of the motor this tick, before the
  // clip to the effort limit, over that limit (> 1: the command was clipped by that factor;
  // docs/outputs.md "motor_saturation"). Meaningful when effort_bound_share > 0.
  Vec12 effort_ratio = Vec12::Zero();
  // The share of each motor's limit the controller's force QP bounds the stance efforts to
  // (1 − the QP's effort_margin; 1 without effort rows); 0: the controller reports no
  // effort_ratio (stand, the identification phase).
  double effort_bound_share = 0.0;
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Called once before the first step, outside the real-time loop (may allocate).
  virtual void reset(const RobotMeasurement& m) = 0;
  // Called at 1 kHz: joint efforts (N·m for hinges, N for slides), joint order of
  // RobotMeasurement. No heap allocation, no I/O, never throws.
  virtual void step(const RobotMeasurement& m, Vec12& tau) noexcept = 0;
  virtual const ControllerTelemetry& telemetry() const = 0;
  // Whether the controller estimates the payload itself (its telemetry's estimate is then
  // an identification result, reported in metrics.json's `identification` block).
  virtual bool identifies_payload() const { return false; }
  // Records every QP its MPC solves into `log` (mpc/qp_log.hpp; not owned, outlives the
  // controller's steps) and returns true; false for a controller without an MPC. Called
  // before reset(), outside the real-time loop.
  virtual bool record_mpc_qps(mpc::QpLog* log) {
    (void)log;
    return false;
  }
};

}  // namespace pinnpc::control
