#pragma once
// PinnModel: the real-time inference kernel of the PINN (Eigen only, no libtorch). It
// evaluates the trained network x(T) = Φ(x₀, u, r_c, T, ω̂) (pinn/layout.hpp) and its exact
// Jacobians ∂x(T)/∂x₀ and ∂x(T)/∂u, for one point or along a horizon.
//
//   x₀ (12)  [p_W m, Θ rad (roll, pitch, yaw ZYX), v_W m/s, ω_W rad/s]   (docs/design.md)
//   u  (12)  ground reaction forces on the robot at LF, RF, LH, RH, world frame, N
//   r_c (12) foot positions minus the base origin, world frame, m
//   T        s, in [0, t_max()] (the network was trained there; outside it extrapolates)
//   w  (4)   ω̂ = [m̂_p kg, p̂ (3) rad/s² world]
//   ctx      StepContext: the planned stance of the step (models with contact inputs) and the
//            identified payload CoM r̂_p (residual models with the composite payload)
//
// Model options (ModelFile::form, contact_inputs; pinn/layout.hpp): the residual form adds one
// RK4 step over T of the model file's SRB (dynamics/rk4.hpp, the payload entering as in the
// physics loss: paper — through ω̂; composite — as the rigid body of the robot and the payload
// of mass m̂_p at r̂_p) to the network's term, and its exact discrete Jacobians to the network's.
//
// Arithmetic is double precision (weights stored as double; the float32 libtorch network they
// come from agrees to ~1e-7 relative), except the batched forward pass with
// Precision::float32, which runs the layers on float copies of the folded weights (docs/pinn.md,
// "float32 inference"). Constant model + mutable
// workspace: PinnModel is immutable after construction and may be shared; each thread uses
// its own PinnWorkspace. predict*/rollout allocate nothing, do no I/O and never throw.
// With ReLU the map is piecewise linear in the inputs: the Jacobians are those of the
// linear piece the point lies in (exact away from the kinks, where they jump).
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/types.hpp"
#include "dynamics/srb_model.hpp"
#include "pinn/model_file.hpp"

namespace pinnpc::pinn {

struct PinnJacobians {
  Mat12 A = Mat12::Zero();  // ∂x(T)/∂x₀ (12×12)
  Mat12 B = Mat12::Zero();  // ∂x(T)/∂u  (12×12)
};

// What a step needs besides (x₀, u, r_c, T, ω̂) for the model options; a model ignores what
// its options do not use (the paper's form uses nothing of it).
struct StepContext {
  StepContext() noexcept : r_p_B(Vec3::Zero()) {}  // noexcept: the default argument of the hot-path calls
  std::array<bool, kNumLegs> stance{true, true, true, true};  // planned stance of LF, RF, LH, RH over the step
  Vec3 r_p_B;  // m, identified payload CoM, torso frame, from the base origin (residual form
               // with the composite payload; held over the step); default 0
};

class PinnWorkspace;

// Most points of one batched call (predict_body_jacobians_batch); ≥ the MPC's kMaxHorizon.
inline constexpr int kMaxBatch = 64;

// Arithmetic of the network's layers in the batched forward pass: float64 (the default), or
// float32 (the features and the network's rates converted at the ends; the SRB step and its
// Jacobians stay double). docs/pinn.md "float32 inference" has the measured accuracy and time.
enum class Precision { float64, float32 };

class PinnModel {
 public:
  // Reads and validates the model file (throws InputError naming file and object).
  static PinnModel load(const std::string& path);
  // From an in-memory model (validated; throws InputError naming `source`).
  explicit PinnModel(ModelFile model, const std::string& source = "model");

  const ModelFile& file() const noexcept { return file_; }
  double t_max() const noexcept { return file_.t_max; }
  int hidden_width() const noexcept { return file_.hidden_width(); }
  int hidden_layers() const noexcept { return file_.hidden_layers(); }

  ModelForm form() const noexcept { return file_.form; }
  bool contact_inputs() const noexcept { return file_.contact_inputs; }

  // x(T) for one point.
  State predict(PinnWorkspace& ws, const State& x0, const Input& u, const FootVecs& r_c, double T,
                const dynamics::Payload& w, const StepContext& ctx = {}) const noexcept;
  // x(T) and J.A = ∂x(T)/∂x₀, J.B = ∂x(T)/∂u (ctx held: r̂_p is a parameter of the step).
  State predict_jacobians(PinnWorkspace& ws, const State& x0, const Input& u, const FootVecs& r_c, double T,
                          const dynamics::Payload& w, PinnJacobians& J, const StepContext& ctx = {}) const noexcept;
  // Residual form only: x(T) of the whole model (the SRB step plus the network's term) and the
  // SRB step's own Jacobians J.A = ∂x_SRB(T)/∂x₀, J.B = ∂x_SRB(T)/∂u — the network's term
  // enters as a value at the point, its derivatives are neglected (docs/pinn.md, "Jacobians of
  // the residual"). One forward pass, no reverse sweep. For a direct-form model it returns
  // predict() and leaves J untouched (the caller checks form()).
  State predict_body_jacobians(PinnWorkspace& ws, const State& x0, const Input& u, const FootVecs& r_c, double T,
                               const dynamics::Payload& w, PinnJacobians& J,
                               const StepContext& ctx = {}) const noexcept;
  // predict_body_jacobians for n = x0.size() ≤ kMaxBatch points at once (u, r_c, ctx, x, J: n
  // entries each): the network's layers as one matrix product each for all n points (the
  // MPC's horizon), the SRB steps one by one. Equal to n calls of predict_body_jacobians up to
  // the rounding of the products' summation order (docs/pinn.md). Residual form only; a
  // direct-form model leaves x and J untouched (the caller checks form()). `precision`: the
  // layers' arithmetic (Precision; float32 differs from float64 by the float rounding).
  void predict_body_jacobians_batch(PinnWorkspace& ws, std::span<const State> x0, std::span<const Input> u,
                                    std::span<const FootVecs> r_c, double T, const dynamics::Payload& w,
                                    std::span<const StepContext> ctx, std::span<State> x,
                                    std::span<PinnJacobians> J,
                                    Precision precision = Precision::float64) const noexcept;
  // Open-loop horizon of N = x.size() steps of length T: x[k] = Φ(x[k−1], u[k], r_c[k], T, w, ctx[k])
  // with x[−1] = x0. u and r_c hold N entries each, ctx N or none (the default context). If J
  // is non-empty (N entries), J[k] gets the one-step Jacobians at (x[k−1], u[k]) (the MPC
  // chains them itself).
  void rollout(PinnWorkspace& ws, const State& x0, std::span<const Input> u, std::span<const FootVecs> r_c,
               double T, const dynamics::Payload& w, std::span<State> x, std::span<PinnJacobians> J = {},
               std::span<const StepContext> ctx = {}) const noexcept;

  // The network input features of a point (layout.hpp): the 37 of every model, then the 4
  // stance flags of ctx (used by models with contact inputs only).
  static Eigen::Matrix<double, kMaxFeatures, 1> features(const State& x0, const Input& u, const FootVecs& r_c,
                                                         double T, const dynamics::Payload& w,
                                                         const StepContext& ctx = {}) noexcept;

 private:
  friend class PinnWorkspace;
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using RowMatF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  // Rates g(φ) = μ_out + σ_out ⊙ N((φ − μ_in)/σ_in); keeps per-layer activation slopes in ws.
  void forward(PinnWorkspace& ws, bool keep_slopes) const noexcept;
  // The same for the first n columns of ws.phi_batch into ws.rate_batch (no slopes), in the
  // given arithmetic (float32: through ws's float buffers and W32_, b32_).
  void forward_batch(PinnWorkspace& ws, int n, Precision precision) const noexcept;
  // x += Q(ψ₀) T·rate: the network's term (rate: a forward pass's output), mapped to the world.
  static void add_network_term(const Eigen::Matrix<double, kNumOutputs, 1>& rate, const State& x0, double T,
                               State& x) noexcept;
  // The SRB body of the residual term and the payload vector it takes (paper: the nominal
  // body and ω̂; composite: the composite body of (m̂_p, r̂_p), cached in ws, and 0).
  const dynamics::SrbModel& residual_body(PinnWorkspace& ws, const dynamics::Payload& w, const StepContext& ctx,
                                          dynamics::Payload& w_body) const noexcept;

  ModelFile file_;
  std::optional<dynamics::SrbModel> srb_;  // the nominal SRB of the file (residual form)
  // Normalization folded into the first and last layers: layer 0 maps raw features,
  // the last layer returns rates in units of x per s.
  std::vector<RowMat> W_;
  std::vector<Eigen::VectorXd> b_;
  // The same folded layers rounded to float (Precision::float32).
  std::vector<RowMatF> W32_;
  std::vector<Eigen::VectorXf> b32_;
};

// Preallocated buffers of one evaluation (sized from the model; reusable for any point).
class PinnWorkspace {
 public:
  explicit PinnWorkspace(const PinnModel& model);

 private:
  friend class PinnModel;
  Eigen::Matrix<double, kMaxFeatures, 1> phi;  // the first file().num_features() are used
  std::vector<Eigen::VectorXd> h;      // activations per hidden layer (width)
  std::vector<Eigen::VectorXd> slope;  // activation derivatives per hidden layer (width)
  Eigen::Matrix<double, kNumOutputs, 1> rate;
  // Batched evaluation (forward_batch): features, activations and rates of kMaxBatch points
  // as columns (num_features() × kMaxBatch, width × kMaxBatch per layer, 12 × kMaxBatch).
  Eigen::MatrixXd phi_batch;
  std::vector<Eigen::MatrixXd> h_batch;
  Eigen::MatrixXd rate_batch;
  // Their float counterparts (Precision::float32).
  Eigen::MatrixXf phi_batch32;
  std::vector<Eigen::MatrixXf> h_batch32;
  Eigen::MatrixXf rate_batch32;
  PinnModel::RowMat M0, M1;             // 12 × width reverse-mode sweeps
  Eigen::Matrix<double, kNumOutputs, kMaxFeatures, Eigen::RowMajor> G;  // ∂rate/∂φ (first num_features() columns)
  // Residual form: the composite body of (body_m kg, body_r m) and the SRB step's Jacobians.
  std::optional<dynamics::SrbModel> body;
  double body_m = -1.0;
  Vec3 body_r = Vec3::Zero();
  dynamics::SrbJacobians J_srb;
};

}  // namespace pinnpc::pinn
