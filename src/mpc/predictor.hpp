#pragma once
// The prediction model of the MPC: per horizon step k an affine model
//   x_{k+1} ≈ A_k x_k + B_k u_k + c_k
// obtained by linearizing a discrete model x_{k+1} = g_k(x_k, u_k) about a point (x̄_k, ū_k):
//   A_k = ∂g_k/∂x,  B_k = ∂g_k/∂u,  c_k = g_k(x̄_k, ū_k) − A_k x̄_k − B_k ū_k.
// A predictor whose model is already affine (the convex MPC's) ignores the point; nonlinear
// predictors (SRB-RK4 with its Jacobians, the PINN) use it, and an SQP / real-time iteration
// loop re-linearizes along its latest predicted trajectory.
//
// Dimensions: x (12) [p_W m, Θ rad ZYX roll-pitch-yaw, v_W m/s, ω_W rad/s]; u (12) ground
// reaction forces on the robot at LF, RF, LH, RH, world frame, N (docs/design.md).
#include <array>
#include <span>
#include <string>

#include "common/types.hpp"
#include "dynamics/payload_estimate.hpp"
#include "dynamics/srb_model.hpp"
#include "mpc/effort_limits.hpp"
#include "mpc/settings.hpp"

namespace pinnpc::mpc {

// x_{k+1} ≈ A x_k + B u_k + c.
struct AffineModel {
  Mat12 A = Mat12::Identity();  // (12×12)
  Mat12 B = Mat12::Zero();      // (12×12), per N
  State c = State::Zero();      // (12)
};

// Entries of A_k and B_k that may be non-zero for some k and some data; the MPC's QP has
// exactly these entries (its sparsity pattern is fixed at setup). A predictor must leave
// every other entry zero.
using Mask12 = Eigen::Matrix<bool, 12, 12>;
struct ModelStructure {
  Mask12 A = Mask12::Constant(true);
  Mask12 B = Mask12::Constant(true);
};

// What the MPC knows of the horizon besides the current state: filled by the controller
// before each solve (fixed-size tables; entries beyond N are ignored). Mpc zero-fills its
// own copy at construction (all feet in stance).
struct HorizonData {
  // x_ref[k]: reference at the knot t0 + k dt, k = 0..N (the cost uses k = 1..N; predictors
  // may use any, e.g. the convex MPC's reference yaw).
  std::array<State, kMaxHorizon + 1> x_ref{};
  // r_c[k] (12) m, world: contact points minus the base origin during step k, k = 0..N−1.
  std::array<FootVecs, kMaxHorizon> r_c{};
  // stance[k][leg]: planned contact of `leg` during step k (a swing foot gets zero force).
  std::array<std::array<bool, kNumLegs>, kMaxHorizon> stance{};
  // Payload parameters ω = [m_p kg, p (3) rad/s², world] the model uses (zero: nominal robot).
  dynamics::Payload payload = dynamics::Payload::Zero();
  // The payload estimate ω is formed from (dynamics::SrbModel::payload_params at the controller's
  // attitude): the PINN predictor's payload CoM r̂_p (its composite residual body) is its p_BP_B.
  dynamics::PayloadEstimate payload_estimate;
  // The payload as part of the body (dynamics/srb_params.hpp PayloadModel::composite): with
  // `composite`, the rigid-body predictors (srb-rk4, convex) predict with the composite body of the
  // robot and this payload, gravity at the composite CoM, and ignore `payload`. The PINN predictor
  // does not read it (its model file says how it treats the payload; it reads `payload`).
  struct PayloadBody {
    bool composite = false;
    double mass_kg = 0.0;             // kg, ≥ 0
    Vec3 com_B = Vec3::Zero();        // m, the payload's CoM, torso frame, from the torso origin
    Mat3 inertia_B = Mat3::Zero();    // kg·m², about the payload's CoM, torso axes (symmetric PSD)
    bool same_as(const PayloadBody& o) const noexcept {
      return composite == o.composite && mass_kg == o.mass_kg && com_B == o.com_B && inertia_B == o.inertia_B;
    }
  } payload_body;
  // A known additive disturbance of the model's accelerations, held over the horizon:
  // [d_v (3) m/s² on v̇, d_ω (3) rad/s² on ω̇], world (l1-mpc's adaptive estimate). Not read by
  // the predictors: Mpc::solve adds it to every step's affine model (mpc/mpc.hpp). Zero: none.
  Vec6 accel_disturbance = Vec6::Zero();
  // Known additive accelerations per step, [d_v; d_ω] world (the online adaptation's residual
  // along the horizon, mpc/online_residual.hpp): step k < accel_residual_steps gets
  // accel_residual[k] on top of accel_disturbance, the same zero-order hold. Not read by the
  // predictors. 0 steps: none.
  std::array<Vec6, kMaxHorizon> accel_residual{};
  int accel_residual_steps = 0;
  // The stance legs' effort maps and motor limits (mpc/effort_limits.hpp), held over the
  // horizon (the configuration is known only now). Not read by the predictors: Mpc's effort
  // rows (MpcSettings::effort_steps). Default: no limit.
  LegEffortLimits efforts;
};

class Predictor {
 public:
  virtual ~Predictor() = default;
  virtual std::string name() const = 0;
  // Which entries of A_k, B_k can be non-zero (read once, when the MPC is set up).
  virtual ModelStructure structure() const = 0;
  // The affine model of step k (0 ≤ k < N) of length dt (s) about (x̄, ū), written into
  // `out`. Allocation-free, no I/O, never throws.
  virtual void linearize(const HorizonData& data, int k, double dt, const State& x_bar, const Input& u_bar,
                         AffineModel& out) const noexcept = 0;
  // The affine models of steps 0..n−1 (n = out.size() ≤ kMaxHorizon; x_bar, u_bar: n entries),
  // equal to n linearize() calls (a predictor may batch them, e.g. the PINN's layers over the
  // horizon). Allocation-free, no I/O, never throws.
  virtual void linearize_horizon(const HorizonData& data, double dt, std::span<const State> x_bar,
                                 std::span<const Input> u_bar, std::span<AffineModel> out) const noexcept {
    for (std::size_t k = 0; k < out.size(); ++k) linearize(data, static_cast<int>(k), dt, x_bar[k], u_bar[k], out[k]);
  }
};

}  // namespace pinnpc::mpc
