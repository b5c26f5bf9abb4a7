#pragma once
// The `opi-pinnpc` controller: the paper's method (Algorithm 1; docs/opi-pinnpc.md) —
// online payload identification, then trotting with a nonlinear MPC whose prediction model
// is the PINN (or, for ablations, the SRB-RK4 model), combined with PID feedback into a
// composite controller.
//
// Phases (from reset() at t₀), as `acql` (control::IdentifyThenTrot):
//   identification  the OPI phase until the estimate settles or max_time (none when the
//                   payload is ignored or given by the oracle); ω̂ = [m̂_p, p̂] is then frozen
//                   (with identification continuous: the running estimate).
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
#include <optional>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "control/force_qp_trot.hpp"
#include "control/identify_then_trot.hpp"
#include "control/identifying_force_qp_controller.hpp"
#include "control/locomotion_assembly.hpp"
#include "control/pose_pid.hpp"
#include "control/stance_force_qp.hpp"
#include "dynamics/srb_model.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "locomotion/state_estimator.hpp"
#include "mpc/mpc.hpp"
#include "mpc/online_residual.hpp"

namespace pinnpc::control {

// The MPC settings of opi-pinnpc: the cmpc problem with the proximal step weight 1e-4 that
// did best in a sweep on the 50 kg trot, and up to 1000 ADMM iterations per QP (docs/opi-pinnpc.md).
mpc::MpcSettings default_opi_pinnpc_mpc_settings();
// The PID of the composite controller: ¼ of acql's proportional and derivative gains,
// smaller integral gains (the MPC carries the load).
PosePidSettings default_opi_pinnpc_pid_settings();

// How the NMPC's forces reach the legs (the composite controller's parts, for ablations):
//   nmpc          u_opt itself on the stance feet (as cmpc applies its MPC's forces)
//   nmpc_qp       the force QP redistributes u_opt's wrench about the CoM
//   nmpc_pid_qp   the force QP realizes u_opt's wrench plus the PID wrench (the paper's composite)
enum class Composite { nmpc, nmpc_qp, nmpc_pid_qp };

// What the composite's PID feedback tracks (docs/opi-pinnpc.md, the PID feedback):
//   reference   the reference trajectory, as acql's feedback does (the paper's reading of ACQL's
//               composite; this struct's default, the untuned start): the PID and the NMPC both
//               act on the same pose error
//   (default_opi_pinnpc_settings, the tuned defaults every scenario starts from, take plan since
//   round 7: with both loops on one error the composite loses control at the motors' bounds;
//   docs/tuning.md "Round 7")
//   plan        the NMPC's planned state at the tick's time, interpolated along its last usable
//               solution (x_0 = the state the plan started from, x_k at k·dt after it): the PID
//               corrects the deviation from the plan between MPC updates, and its integral the
//               model's bias along it; the reference when there is no usable plan of the last
//               N·dt (before the first solution, after a reset, or when the solves keep failing)
enum class PidTarget { reference, plan };

// Online adaptation of the NMPC's model while walking (mpc/online_residual.hpp; docs/pinn.md
// "Online adaptation"): none (the offline model as trained), or rls — a residual acceleration
// learned by recursive least squares from the model's one-step prediction error at every MPC
// update, added to every step of the horizon.
enum class Adaptation { none, rls };

struct OpiPinnpcSettings {
  // What the controller knows of the payload and its OPI phase (control/identify_then_trot.hpp):
  // identified by default — the paper's method.
  IdentifyThenTrotSettings payload;
  mpc::MpcSettings mpc = default_opi_pinnpc_mpc_settings();  // the NMPC problem
  int mpc_decimation = 10;    // control ticks between MPC updates (100 Hz at 1 kHz), ≥ 1
  // SQP iterations per MPC update, in [1, 10]: 1 is the real-time iteration (one QP about the
  // previous update's solution); each more re-linearizes about the last QP's trajectory.
  int sqp_iterations = 1;
  LocomotionAssemblySettings locomotion;  // gait, footholds, swing, legs: the trotting defaults
  locomotion::ReferenceSettings reference;  // forward speed, height, roll, pitch
  Composite composite = Composite::nmpc_pid_qp;  // the composite's parts (above)
  // PID feedback of the composite controller (acql's law; a zero gain switches a term off).
  PosePidSettings pid = default_opi_pinnpc_pid_settings();
  PidTarget pid_target = PidTarget::reference;  // what the PID tracks (above)
  StanceForceQpSettings qp;          // the force QP of the composite forces
  Adaptation adaptation = Adaptation::none;  // online adaptation of the model (above)
  mpc::OnlineResidualSettings residual;      // its settings (rls)
  // Throws InputError("OpiPinnpcSettings" or the sub-settings' source, field, …).
  void validate() const;
};

class OpiPinnpcController final : public IdentifyingForceQpController {
 public:
  // `predictor` is the NMPC's model (mpc::PinnPredictor or mpc::SrbRk4Predictor); `robot`
  // gives the nominal mass, inertia, CoM, hips, foot radius and effort limits. Validates
  // (throws InputError); allocates the MPC and the force QP.
  OpiPinnpcController(const RobotDescription& robot, const OpiPinnpcSettings& settings,
                      std::shared_ptr<const mpc::Predictor> predictor);

  void reset(const RobotMeasurement& m) override;

  const OpiPinnpcSettings& settings() const { return settings_; }
  const mpc::Mpc& mpc() const { return *mpc_; }
  bool record_mpc_qps(mpc::QpLog* log) override {
    mpc_->set_recorder(log);
    return true;
  }
  int mpc_updates() const { return mpc_updates_; }
  int mpc_failures() const { return mpc_failures_; }
  int qp_failures() const { return qp_failures_; }
  // The online adaptation (null: none).
  const mpc::OnlineResidual* online_residual() const { return residual_ ? &*residual_ : nullptr; }

 private:
  void start_trot(const RobotMeasurement& m) noexcept;
  void begin_trot(const RobotMeasurement& m) noexcept override;
  void payload_changed_in_trot() noexcept override;
  void trot_step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  void update_mpc(const RobotMeasurement& m, const State& x, double t) noexcept;
  // The PID's target at time t (s): PidTarget's plan or x_ref.
  State pid_target(const State& x_ref, double t) const noexcept;
  // The trot tick's telemetry: states, stance, commanded forces, effort use, payload, adaptation.
  void fill_trot_telemetry(const RobotMeasurement& m, const State& x, const State& x_ref,
                           const std::array<bool, kNumLegs>& stance, const Input& F) noexcept;
  // rls: the model's prediction error over the interval since the last MPC update into the
  // residual, then the residual of now into the horizon's data (after fill_horizon).
  void adapt_before_fill(const State& x, double t) noexcept;
  void adapt_after_fill(const State& x, double t) noexcept;

  OpiPinnpcSettings settings_;
  std::shared_ptr<const mpc::Predictor> predictor_;
  std::unique_ptr<mpc::Mpc> mpc_;
  dynamics::SrbModel srb_;  // the nominal robot: p̂ from (m̂_p, r̂_p)
  Input u_opt_ = Input::Zero();  // N, world: the NMPC's force being applied
  Input F_ = Input::Zero();      // N, world: the stance forces of this tick
  int ticks_to_mpc_ = 0, mpc_updates_ = 0, mpc_failures_ = 0, qp_failures_ = 0;
  double t_plan_ = 0.0;  // s, time of the last usable MPC solution (the fallback's plan)
  // rls adaptation: the residual, the last MPC update's input and time, the residual it used, the
  // forces applied since (their sum over F_count_ ticks), the affine model of the measurement.
  std::optional<mpc::OnlineResidual> residual_;
  mpc::ResidualInput before_;
  Vec6 d_applied_ = Vec6::Zero();
  Input F_sum_ = Input::Zero();
  int F_count_ = 0;
  double t_before_ = 0.0;
  bool have_before_ = false;
  mpc::AffineModel measured_;
};

}  // namespace pinnpc::control
