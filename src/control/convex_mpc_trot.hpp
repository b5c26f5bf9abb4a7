#pragma once
// The convex-MPC trot on the locomotion layer, the part `cmpc` and `l1-mpc` share
// (docs/cmpc.md "Structure", docs/l1-mpc.md):
//
//   1 kHz (every step()):  gait phases, Raibert footholds and swing trajectories of the swing
//                          legs, leg torques (stance τ = −Jᵀ F with the latest MPC force held,
//                          swing Cartesian PD); all on a LocomotionAssembly.
//   100 Hz (every mpc_decimation ticks, and at once when a leg's planned contact switches):
//                          the MPC (mpc::Mpc with the ConvexSrbPredictor, N = 10 × 0.03 s) over
//                          the reference, the contact schedule and the contact points
//                          (control::fill_horizon), with the payload ω and the known
//                          acceleration disturbance set by the controller.
//
// Phases: begin() stands the robot for stand_time s, all feet in stance, the MPC holding the
// start pose (position of begin(), reference height, roll and pitch, yaw of begin()); then the
// gait and the reference start together (forward speed along that heading). The telemetry's
// tracking flag is true from the gait's start on (the RMSE window).
//
// The owner estimates the state and passes it in. Allocation-free and non-throwing after
// construction.
#include <memory>

#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "control/controller.hpp"
#include "control/locomotion_assembly.hpp"
#include "dynamics/srb_model.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "mpc/convex_predictor.hpp"
#include "mpc/mpc.hpp"

namespace pinnpc::control {

struct ConvexMpcTrotSettings {
  mpc::MpcSettings mpc = mpc::default_controller_mpc_settings();  // the MPC problem (horizon, weights, bounds, QP path)
  int mpc_decimation = 10;                  // control ticks between MPC updates (100 Hz at 1 kHz), ≥ 1
  // Gait, footholds, swing, legs, touchdown depth: the trotting defaults (t_start set by begin()).
  LocomotionAssemblySettings locomotion;
  locomotion::ReferenceSettings reference;  // forward speed, height, roll, pitch, speed ramp

  // Throws InputError(source or the sub-settings' source, field, "expected …, got …").
  void validate(const char* source) const;
};

class ConvexMpcTrot {
 public:
  // `robot` supplies the nominal mass, inertia and CoM (the SRB model), the hips, the foot
  // radius and the effort limits. `settings` must have been validated (the sub-settings'
  // constructors check again and throw InputError); allocates the MPC.
  ConvexMpcTrot(const RobotDescription& robot, const ConvexMpcTrotSettings& settings);

  // The stand phase from m.t, then the trot: the gait starts stand_time later, the reference
  // there from x's position and yaw; the payload (mass ≥ 0) enters the MPC's model at the
  // reference attitude of the start and shifts the footholds; the held forces become the robot's
  // and payload's weight / 4 per foot. Fills the telemetry's stance (all) and u_cmd.
  void begin(const RobotMeasurement& m, const State& x, const dynamics::PayloadEstimate& payload,
             ControllerTelemetry& telemetry) noexcept;
  // A new payload in use (as begin()), its moment at the attitude of x_at.
  void set_payload(const dynamics::PayloadEstimate& payload, const State& x_at) noexcept;
  // How the MPC's model carries the payload from the next set_payload() on (control/payload.hpp
  // payload_body; paper until set).
  void set_payload_model(dynamics::PayloadModel model) noexcept { payload_model_ = model; }
  // The known acceleration disturbance of the MPC's model from the next MPC update on:
  // [d_v m/s², d_ω rad/s²], world (mpc::HorizonData::accel_disturbance).
  void set_accel_disturbance(const Vec6& d) noexcept { accel_disturbance_ = d; }

  // One tick at m.t with the state x: the plan, the MPC when due, the joint efforts tau; the
  // telemetry's x, x_ref, stance, u_cmd (the held forces of the stance legs, zero in swing),
  // tracking and mpc_ms (< 0 without an MPC update this tick).
  void step(const RobotMeasurement& m, const State& x, Vec12& tau, ControllerTelemetry& telemetry) noexcept;

  const LocomotionAssembly& legs() const noexcept { return legs_; }
  const locomotion::ReferenceTrajectory& reference() const noexcept { return ref_; }
  const mpc::Mpc& mpc() const { return *mpc_; }
  // The MPC's QPs into `log` (Controller::record_mpc_qps).
  void record_mpc_qps(mpc::QpLog* log) noexcept { mpc_->set_recorder(log); }
  const mpc::ConvexSrbPredictor& predictor() const { return *predictor_; }
  // N, world: the MPC force being applied (held between updates), every foot.
  const Input& held_forces() const noexcept { return u_hold_; }
  // s, time at which the trot (and the tracked phase) starts; valid after begin().
  double trot_start_time() const noexcept { return legs_.gait().start_time(); }
  // MPC updates since begin(), and those whose status was not usable (the previous forces held).
  int mpc_updates() const noexcept { return mpc_updates_; }
  int mpc_failures() const noexcept { return mpc_failures_; }

 private:
  void update_mpc(const RobotMeasurement& m, const State& x, double t, ControllerTelemetry& telemetry) noexcept;

  double robot_mass_ = 0.0;   // kg, the robot without payload
  double foot_radius_ = 0.0;  // m
  int mpc_decimation_ = 1;
  double mpc_dt_ = 0.0;       // s, the MPC's prediction step
  std::shared_ptr<mpc::ConvexSrbPredictor> predictor_;
  std::unique_ptr<mpc::Mpc> mpc_;
  dynamics::SrbModel srb_;    // payload parameters ω from the payload estimate
  LocomotionAssembly legs_;   // gait, footholds, swing, leg torques (constructed validated)
  locomotion::ReferenceTrajectory ref_;

  dynamics::Payload payload_w_ = dynamics::Payload::Zero();  // ω the MPC uses
  dynamics::PayloadModel payload_model_ = dynamics::PayloadModel::paper;
  Vec3 payload_box_ = Vec3::Zero();                      // m, the robot's payload_box
  mpc::HorizonData::PayloadBody payload_body_;           // the payload as part of the body (composite)
  Vec6 accel_disturbance_ = Vec6::Zero();  // the MPC's known acceleration disturbance
  Input u_hold_ = Input::Zero();            // N, world: the MPC force being applied
  int ticks_to_mpc_ = 0;
  int mpc_failures_ = 0, mpc_updates_ = 0;
  double t_plan_ = 0.0;  // s, time of the last usable MPC solution (the fallback's plan)
};

}  // namespace pinnpc::control
