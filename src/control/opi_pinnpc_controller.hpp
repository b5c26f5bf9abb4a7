#pragma once
// The `opi-pinnpc` controller: the paper's method (Algorithm 1; docs/opi-pinnpc.md) —
// online payload identification, then trotting with a nonlinear MPC whose prediction model
// is the PINN (or, for ablations, the SRB-RK4 model), combined with PID feedback into a
// composite controller.
//
// Phases (from reset() at t₀), as `acql`:
//   identification  control::IdentificationController until the estimate settles or
//                   max_time (skipped when `identify` is false: ω̂ = 0, or the truth with
//                   mass_model); ω̂ = [m̂_p, p̂] is then frozen.
//   trot            gait and reference start at the hand-over (position and yaw then).
// Trot:
//   100 Hz (every mpc_decimation ticks, and at once at a planned contact switch): the NMPC
//     (mpc::Mpc with the given predictor, real-time iteration about the previous solution,
//     proximal step weight) over the horizon of the gait plan (control::fill_horizon), the
//     identified payload ω̂ (p̂ at the current attitude) in its data → u_opt (held).
//   1 kHz: PID feedback on the pose (acql's laws without its feed-forward):
//     a_pid = Kp e_p + Kd e_v + Ki ∫e_p,   α_pid = R (Kp_R e_R + Kd_R e_ω + Ki_R ∫e_R)
//   composite forces: the stance forces F realizing the wrench of u_opt plus the PID wrench
//     [(m + m̂_p) a_pid; I_W α_pid] about the CoM, within the friction pyramid (the acql
//     force QP); then the legs (LocomotionAssembly: stance τ = −J_Fᵀ F, swing PD).
#include <memory>

#include "common/robot_description.hpp"
#include "control/acql_controller.hpp"
#include "control/controller.hpp"
#include "control/identification_controller.hpp"
#include "control/locomotion_assembly.hpp"
#include "control/pose_pid.hpp"
#include "dynamics/srb_model.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "locomotion/state_estimator.hpp"
#include "mpc/mpc.hpp"

namespace pinnpc::control {

// The MPC settings of opi-pinnpc: the cmpc problem with the proximal step weight 1e-4 that
// did best in a sweep on the 50 kg trot (docs/opi-pinnpc.md).
mpc::MpcSettings default_opi_pinnpc_mpc_settings();
// The gait and legs of cmpc (its footholds, swing, leg PD and 2 cm touchdown depth).
LocomotionAssemblySettings default_opi_pinnpc_locomotion_settings();
// The PID of the composite controller: ¼ of acql's proportional and derivative gains,
// smaller integral gains (the MPC carries the load).
PosePidSettings default_opi_pinnpc_pid_settings();

struct OpiPinnpcSettings {
  IdentificationControllerSettings identification;  // the OPI phase (stand PID, laws, max_time)
  bool identify = true;       // run the identification phase (false: trot at once, ω̂ = 0)
  bool mass_model = false;    // true: ω̂ = the payload given with set_payload() (an oracle)
  mpc::MpcSettings mpc = default_opi_pinnpc_mpc_settings();  // the NMPC problem
  int mpc_decimation = 10;    // control ticks between MPC updates (100 Hz at 1 kHz), ≥ 1
  LocomotionAssemblySettings locomotion = default_opi_pinnpc_locomotion_settings();  // as cmpc
  locomotion::ReferenceSettings reference;  // forward speed, height, roll, pitch
  // PID feedback of the composite controller (acql's law; a zero gain switches a term off).
  PosePidSettings pid = default_opi_pinnpc_pid_settings();
  bool com_footholds = true;  // shift the footholds under the loaded CoM (as acql)
  AcqlQpSettings qp;          // the force QP of the composite forces
  // Throws InputError("opi-pinnpc settings" or the sub-settings' source, field, …).
  void validate() const;
};

class OpiPinnpcController final : public Controller {
 public:
  // `predictor` is the NMPC's model (mpc::PinnPredictor or mpc::SrbRk4Predictor); `robot`
  // gives the nominal mass, inertia, CoM, hips, foot radius and effort limits. Validates
  // (throws InputError); allocates the MPC and the force QP.
  OpiPinnpcController(const RobotDescription& robot, const OpiPinnpcSettings& settings,
                      std::shared_ptr<const mpc::Predictor> predictor);

  std::string name() const override { return "opi-pinnpc"; }
  void reset(const RobotMeasurement& m) override;
  void step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  const ControllerTelemetry& telemetry() const override { return telemetry_; }
  bool identifies_payload() const override { return true; }

  // The payload used when settings().mass_model (ignored otherwise): mass (kg, ≥ 0) and CoM
  // (m, torso frame, from the torso origin). Throws InputError("", "payload.<field>", …).
  void set_payload(double mass_kg, const Vec3& com_offset_B);

  const OpiPinnpcSettings& settings() const { return settings_; }
  const mpc::Mpc& mpc() const { return *mpc_; }
  bool trotting() const { return trotting_; }
  double trot_start_time() const { return trot_start_; }
  int mpc_updates() const { return mpc_updates_; }
  int mpc_failures() const { return mpc_failures_; }
  int qp_failures() const { return qp_failures_; }

 private:
  void update_payload() noexcept;
  void start_trot(const RobotMeasurement& m) noexcept;
  void trot_step(const RobotMeasurement& m, Vec12& tau) noexcept;
  void update_mpc(const RobotMeasurement& m, const State& x, double t) noexcept;

  RobotDescription robot_;
  OpiPinnpcSettings settings_;
  std::shared_ptr<const mpc::Predictor> predictor_;
  std::unique_ptr<mpc::Mpc> mpc_;
  dynamics::SrbModel srb_;  // the nominal robot: p̂ from (m̂_p, r̂_p)
  IdentificationController identification_;
  LocomotionAssembly legs_;
  locomotion::ReferenceTrajectory ref_;
  locomotion::GroundTruthEstimator estimator_;
  AcqlForceQp qp_;

  double oracle_mass_ = 0.0;
  Vec3 oracle_com_B_ = Vec3::Zero();
  double yaw0_ = 0.0;
  bool trotting_ = false;
  double trot_start_ = 0.0, t_prev_ = 0.0;
  double m_p_ = 0.0;           // kg, payload mass in use
  Vec3 r_p_B_ = Vec3::Zero();  // m, torso frame from the torso origin, payload CoM in use
  Input u_opt_ = Input::Zero();  // N, world: the NMPC's force being applied
  PosePid pid_;
  int ticks_to_mpc_ = 0, mpc_updates_ = 0, mpc_failures_ = 0, qp_failures_ = 0;
  ControllerTelemetry telemetry_;
};

}  // namespace pinnpc::control
