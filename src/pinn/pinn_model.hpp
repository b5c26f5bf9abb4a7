#pragma once
// PinnModel: the real-time inference kernel of the PINN (Eigen only, no libtorch). It
// evaluates the trained network x(T) = Φ(x₀, u, r_c, T, ω̂) (pinn/layout.hpp) and its exact
// Jacobians ∂x(T)/∂x₀ and ∂x(T)/∂u, for one point or along a horizon.
//
//   x₀ (12)  [p_W m, Θ rad (roll, pitch, yaw ZYX), v_W m/s, ω_W rad/s]   (DESIGN.md)
//   u  (12)  ground reaction forces on the robot at LF, RF, LH, RH, world frame, N
//   r_c (12) foot positions minus the base origin, world frame, m
//   T        s, in [0, t_max()] (the network was trained there; outside it extrapolates)
//   w  (4)   ω̂ = [m̂_p kg, p̂ (3) rad/s² world]
//
// Arithmetic is double precision throughout (weights stored as double; the float32
// libtorch network they come from agrees to ~1e-7 relative). Constant model + mutable
// workspace: PinnModel is immutable after construction and may be shared; each thread uses
// its own PinnWorkspace. predict*/rollout allocate nothing, do no I/O and never throw.
// With ReLU the map is piecewise linear in the inputs: the Jacobians are those of the
// linear piece the point lies in (exact away from the kinks, where they jump).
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

class PinnWorkspace;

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

  // x(T) for one point.
  State predict(PinnWorkspace& ws, const State& x0, const Input& u, const FootVecs& r_c, double T,
                const dynamics::Payload& w) const noexcept;
  // x(T) and J.A = ∂x(T)/∂x₀, J.B = ∂x(T)/∂u.
  State predict_jacobians(PinnWorkspace& ws, const State& x0, const Input& u, const FootVecs& r_c, double T,
                          const dynamics::Payload& w, PinnJacobians& J) const noexcept;
  // Open-loop horizon of N = x.size() steps of length T: x[k] = Φ(x[k−1], u[k], r_c[k], T, w)
  // with x[−1] = x0. u and r_c hold N entries each. If J is non-empty (N entries), J[k] gets
  // the one-step Jacobians at (x[k−1], u[k]) (the MPC chains them itself).
  void rollout(PinnWorkspace& ws, const State& x0, std::span<const Input> u, std::span<const FootVecs> r_c,
               double T, const dynamics::Payload& w, std::span<State> x,
               std::span<PinnJacobians> J = {}) const noexcept;

  // The network input features (37, layout.hpp) of a point.
  static Eigen::Matrix<double, kNumFeatures, 1> features(const State& x0, const Input& u, const FootVecs& r_c,
                                                         double T, const dynamics::Payload& w) noexcept;

 private:
  friend class PinnWorkspace;
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  // Rates g(φ) = μ_out + σ_out ⊙ N((φ − μ_in)/σ_in); keeps per-layer activation slopes in ws.
  void forward(PinnWorkspace& ws, bool keep_slopes) const noexcept;

  ModelFile file_;
  // Normalization folded into the first and last layers: layer 0 maps raw features,
  // the last layer returns rates in units of x per s.
  std::vector<RowMat> W_;
  std::vector<Eigen::VectorXd> b_;
};

// Preallocated buffers of one evaluation (sized from the model; reusable for any point).
class PinnWorkspace {
 public:
  explicit PinnWorkspace(const PinnModel& model);

 private:
  friend class PinnModel;
  Eigen::Matrix<double, kNumFeatures, 1> phi;
  std::vector<Eigen::VectorXd> h;      // activations per hidden layer (width)
  std::vector<Eigen::VectorXd> slope;  // activation derivatives per hidden layer (width)
  Eigen::Matrix<double, kNumOutputs, 1> rate;
  PinnModel::RowMat M0, M1;             // 12 × width reverse-mode sweeps
  Eigen::Matrix<double, kNumOutputs, kNumFeatures, Eigen::RowMajor> G;  // ∂rate/∂φ
};

}  // namespace pinnpc::pinn
