#pragma once
// The `l1-mpc` controller: the convex MPC of cmpc augmented with an L1 adaptive controller,
// after Sombolestan & Nguyen (IROS 2021; arXiv 2307.04030) as docs/l1-mpc.md reads them — the
// adaptive force-based baseline that needs no identification phase.
//
//   1 kHz (every step()):  ground-truth state estimate; the L1 adaptation (control::L1Adaptation)
//                          on the base's velocities z = [v, ω] (world): the adaptation law and the
//                          filter at this sample → σ_f = C(s) σ̂ (6: m/s², rad/s²); then the
//                          convex-MPC trot (control::ConvexMpcTrot, the same part as cmpc: gait,
//                          footholds, swing, leg torques); then the L1 state predictor over the
//                          next tick with the nominal model's acceleration a_nom under the forces
//                          applied now (the MPC's own convex SRB model at the current contact
//                          points and yaw, stance legs' held MPC forces).
//   100 Hz (every mpc_decimation ticks, and at once at a planned contact switch): the MPC with
//                          the robot's nominal mass and inertia (the payload is unknown) and σ_f
//                          as a known acceleration disturbance held over its horizon
//                          (mpc::HorizonData::accel_disturbance): its forces compensate the
//                          estimated uncertainty, i.e. they carry u_ad = −C(s) σ̂.
//
// Phases: from reset() the stand phase of stand_time s (all feet in stance, the MPC holding the
// start pose, the adaptation running from the first tick), then the trot (ConvexMpcTrot;
// tracking from the gait's start). No identification phase: the payload is never told or
// identified; the adaptation absorbs its weight and torque.
//
// Telemetry: mpc_ms, tracking, the forces and the reference as cmpc; mass_est_kg is the payload
// mass the filtered vertical estimate implies, −m σ_f,z / g (the robot's nominal mass m; what an
// unknown payload at rest causes, docs/l1-mpc.md), p_est the filtered angular estimate σ_f,ω
// (rad/s², world: the convention's p). identifies_payload() is false: there is no
// identification phase and the estimate is a lumped disturbance, not a payload.
#include <memory>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "control/convex_mpc_trot.hpp"
#include "control/l1_adaptation.hpp"
#include "locomotion/kinematic_inertial_estimator.hpp"
#include "locomotion/state_estimator.hpp"
#include "mpc/predictor.hpp"

namespace pinnpc::control {

// The MPC problem and decimation, the trotting defaults and the reference (ConvexMpcTrotSettings:
// cmpc's), and the L1 adaptation (its sample_time must be the control tick, 1 ms).
struct L1MpcSettings : ConvexMpcTrotSettings {
  // cmpc's MPC problem with up to 1000 ADMM iterations per QP (cmpc: 400): at the tuned weights
  // the QPs at the trot's first contact switches need up to ≈ 700 (as opi-pinnpc's,
  // docs/opi-pinnpc.md).
  L1MpcSettings() { mpc.qp.max_iter = 1000; }

  L1AdaptationSettings adaptation;

  // Throws InputError("L1MpcSettings" or the sub-settings' source, field, "expected …, got …").
  void validate() const;
};

class L1MpcController final : public Controller {
 public:
  // `robot` supplies the nominal mass, inertia and CoM (the SRB model of the MPC and of the L1
  // predictor), the hips, the foot radius and the effort limits. Validates (throws InputError);
  // allocates the MPC.
  explicit L1MpcController(const RobotDescription& robot, const L1MpcSettings& settings = {});

  // Starts at m.t: the stand phase (gait and reference start stand_time later from the measured
  // base position and yaw), the held forces at the nominal weight / 4 per foot, the adaptation at
  // the measured velocities with σ̂ = σ_f = 0.
  void reset(const RobotMeasurement& m) override;
  void step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  const ControllerTelemetry& telemetry() const override { return telemetry_; }

  const L1MpcSettings& settings() const { return settings_; }
  const L1Adaptation& adaptation() const { return l1_; }
  const mpc::Mpc& mpc() const { return trot_.mpc(); }
  bool record_mpc_qps(mpc::QpLog* log) override {
    trot_.record_mpc_qps(log);
    return true;
  }
  double trot_start_time() const { return trot_.trot_start_time(); }  // s
  int mpc_failures() const { return trot_.mpc_failures(); }  // since reset()
  int mpc_updates() const { return trot_.mpc_updates(); }    // since reset()

 private:
  // a_nom (6) [v̇ m/s², ω̇ rad/s²]: the MPC's convex model's acceleration at the state x under the
  // forces F (12, N, world) on the feet at their measured contact points.
  Vec6 nominal_acceleration(const RobotMeasurement& m, const State& x, const Input& F) noexcept;
  void fill_adaptation_telemetry() noexcept;

  L1MpcSettings settings_;
  double robot_mass_ = 0.0;   // kg, the nominal mass (the SRB model's)
  double foot_radius_ = 0.0;  // m
  ConvexMpcTrot trot_;        // the MPC, legs and reference (constructed validated)
  L1Adaptation l1_;
  std::unique_ptr<locomotion::StateEstimator> estimator_;  // settings.locomotion.estimator
  mpc::HorizonData now_;      // step 0 of the L1 predictor's model: contact points, yaw
  mpc::AffineModel model_;    // the convex model over one control tick
  ControllerTelemetry telemetry_;
};

}  // namespace pinnpc::control
