#pragma once
// The `acql` controller: the paper's baseline ACQL (its ref. [jin2022unknown]; docs/acql.md)
// — online payload identification, then trotting with an inverse-dynamics QP, no prediction.
//
// Phases (from reset() at t₀):
//   identification  control::IdentificationController (stand, hold the orientation, run the
//                   OPI laws) until the estimate settles or identification max_time; skipped
//                   when `identify` is false (ω̂ = 0, or the truth with mass_model).
//   trot            gait and reference start at the hand-over time t₁ (position and yaw of
//                   the robot then); telemetry().tracking from t₁ on.
// Trot, every tick (1 kHz; the QP every qp_decimation ticks):
//   desired accelerations (PID on pose, PD on twist; orientation error e_R = log(R_ref Rᵀ),
//   gains per torso axis):
//     a_des = Kp (p_ref − p) + Kd (v_ref − v) + Ki ∫(p_ref − p)
//     α_des = R (Kp_R e_R,B + Kd_R (ω_ref − ω)_B + Ki_R ∫ e_R,B)
//   desired wrench of the feet on the robot (about the nominal CoM c_W = R com_B, world):
//     f_des = (m + m̂_p) (a_des + g e_z),   τ_des = I_W α_des − I_W p̂ − I_W k
//   (m̂_p, p̂ the identified payload — frozen at t₁ unless identification continuous —,
//   k the legs' weight term of ident::PayloadIdentifier)
//   stance forces: the wrench QP below (AcqlForceQp), then the shared gait-and-legs layer
//   (LocomotionAssembly: stance τ = −J_Fᵀ F, swing PD).
#include <memory>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "control/identification_controller.hpp"
#include "control/locomotion_assembly.hpp"
#include "control/pose_pid.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "locomotion/state_estimator.hpp"
#include "qp/solver.hpp"

namespace pinnpc::control {

// The stance-force QP (12 variables F = [F_LF … F_RH], N, world; 20 rows):
//   min ½ ‖A F − w‖²_S + ½ α ‖F‖² + ½ β ‖F − F_prev‖²
//   s.t. per stance foot: |f_x|, |f_y| ≤ μ f_z (pyramid, 4 rows), fz_min ≤ f_z ≤ fz_max;
//        per swing foot: every row = 0 (F = 0)
// with A = [I … I; [r_1]× … [r_4]×] (6×12; r_i the contact point minus the CoM, world) and
// w = [f_des; τ_des]. P = AᵀSA + (α + β) I changes with r_i (values only; the pattern, the
// dense upper triangle, is fixed at setup), so each solve updates P, q and the bounds and
// warm-starts from the previous solution. Allocation-free and non-throwing after setup.
// The default solver settings of the force QP: tolerances 1e-4 relative to forces of
// hundreds of N, termination checks every 5 iterations, warm start, no polishing.
qp::Settings default_acql_qp_settings();

struct AcqlQpSettings {
  Vec3 force_weight = Vec3::Constant(1.0);    // S for f_x, f_y, f_z, 1/N², > 0
  Vec3 moment_weight = Vec3::Constant(20.0);  // S for τ_x, τ_y, τ_z, 1/(N·m)², > 0
  double regularization = 1e-4;               // α, 1/N², ≥ 0
  double smoothing = 0.0;                     // β, 1/N², ≥ 0 (tie to the previous forces)
  double mu = 0.6;                            // friction coefficient of the pyramid, in (0, 2]
  double fz_min = 10.0;                       // N, least normal force of a stance foot, ≥ 0
  double fz_max = 2500.0;                     // N, largest normal force, > fz_min
  qp::Settings qp = default_acql_qp_settings();  // solver settings (tolerances, iterations)
  // Throws InputError("acql settings", "qp.<field>", "expected …, got …").
  void validate() const;
};

enum class ForceQpStatus { solved, inaccurate, failed };

class AcqlForceQp {
 public:
  // Sets the QP up (allocates). Throws InputError on bad settings.
  explicit AcqlForceQp(const AcqlQpSettings& settings);
  // Solves for the stance set `stance`, lever arms r (12, m, world, contact point − CoM),
  // desired wrench w = [f (N); τ (N·m)] (world). On failed the previous solution is kept.
  ForceQpStatus solve(const std::array<bool, kNumLegs>& stance, const FootVecs& r,
                      const Eigen::Matrix<double, 6, 1>& w) noexcept;
  const Input& forces() const noexcept { return F_; }  // N, world, the last usable solution
  void reset(const Input& F) noexcept;                  // sets F_prev (and the held forces)
  const qp::Solver& solver() const noexcept { return solver_; }
  const AcqlQpSettings& settings() const noexcept { return settings_; }
  // The wrench matrix A (6×12) of the last solve.
  const Eigen::Matrix<double, 6, 12>& wrench_matrix() const noexcept { return A_; }

 private:
  AcqlQpSettings settings_;
  qp::Solver solver_;
  qp::SparseMatrix P_, C_;
  Eigen::VectorXd q_, l_, u_;
  Eigen::Matrix<double, 6, 12> A_ = Eigen::Matrix<double, 6, 12>::Zero();
  Input F_ = Input::Zero();
};

struct AcqlSettings {
  IdentificationControllerSettings identification;  // the OPI phase (stand PID, laws, max_time)
  bool identify = true;        // run the identification phase (false: trot at once, ω̂ = 0)
  // false: ω̂ from the identification; true: the payload given with set_payload() (an oracle).
  bool mass_model = false;
  LocomotionAssemblySettings locomotion;       // gait, footholds, swing, legs (as cmpc)
  locomotion::ReferenceSettings reference;     // forward speed, height, roll, pitch
  PosePidSettings pid;  // the pose PID (gains per axis, integral clamps; control/pose_pid.hpp)
  // Shift the footholds by the horizontal CoM displacement the payload causes,
  // m̂_p (r̂_p − com_B)_xy / (m + m̂_p) (torso frame), so that a trot's diagonal support line
  // passes under the loaded robot's CoM (docs/acql.md).
  bool com_footholds = true;
  int qp_decimation = 1;       // control ticks between force-QP solves (1: 1 kHz), ≥ 1
  AcqlQpSettings qp;           // the stance-force QP
  // Throws InputError("acql settings" or the sub-settings' source, field, "expected …, got …").
  void validate() const;
};

class AcqlController final : public Controller {
 public:
  // Validates (throws InputError); sets the force QP up.
  explicit AcqlController(const RobotDescription& robot, const AcqlSettings& settings = {});

  std::string name() const override { return "acql"; }
  void reset(const RobotMeasurement& m) override;
  void step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  const ControllerTelemetry& telemetry() const override { return telemetry_; }
  bool identifies_payload() const override { return true; }

  // The payload used when settings().mass_model (ignored otherwise): mass (kg, ≥ 0) and CoM
  // (m, torso frame, from the torso origin). Throws InputError("", "payload.<field>", …).
  void set_payload(double mass_kg, const Vec3& com_offset_B);

  const AcqlSettings& settings() const { return settings_; }
  bool trotting() const { return trotting_; }
  double trot_start_time() const { return trot_start_; }  // s, valid once trotting()
  const ident::PayloadIdentifier& identifier() const { return identification_.identifier(); }
  const AcqlForceQp& force_qp() const { return qp_; }
  int qp_failures() const { return qp_failures_; }
  int qp_solves() const { return qp_solves_; }
  // The payload terms in use: kg, and N·m (world) of the payload weight about the CoM.
  double payload_mass() const { return m_p_; }
  const Vec3& payload_moment_W() const { return tau_p_W_; }

 private:
  void start_trot(const RobotMeasurement& m) noexcept;
  void update_payload_terms() noexcept;
  void trot_step(const RobotMeasurement& m, Vec12& tau) noexcept;

  RobotDescription robot_;
  AcqlSettings settings_;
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
  double m_p_ = 0.0;               // kg, payload mass used
  Vec3 r_p_B_ = Vec3::Zero();      // m, torso frame, payload CoM offset used (foothold shift)
  Vec3 tau_p_W_ = Vec3::Zero();    // N·m, world, payload weight moment about the CoM used
  PosePid pid_;
  int ticks_to_qp_ = 0, qp_failures_ = 0, qp_solves_ = 0;
  ControllerTelemetry telemetry_;
};

}  // namespace pinnpc::control
