#include "pinn/pinn_model.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "dynamics/rk4.hpp"

namespace pinnpc::pinn {

namespace {

using Feat = Eigen::Matrix<double, kMaxFeatures, 1>;

// a_H = Rz(ψ)ᵀ a for a world vector a, with c = cos ψ, s = sin ψ.
inline Vec3 to_heading(double c, double s, const Vec3& a) {
  return {c * a.x() + s * a.y(), -s * a.x() + c * a.y(), a.z()};
}
// Rz(ψ) a_H.
inline Vec3 to_world(double c, double s, const Vec3& a) {
  return {c * a.x() - s * a.y(), s * a.x() + c * a.y(), a.z()};
}

// Row blocks of x that Q(ψ) rotates (p, v, ω); Θ is passed through.
constexpr int kRotated[3] = {sx::p, sx::v, sx::w};
// Feature groups that are heading-frame vectors: v, ω, F_i, r_i, p̂.
constexpr int kVectorGroups[11] = {feat::v, feat::w, feat::F, feat::F + 3, feat::F + 6, feat::F + 9,
                                   feat::r, feat::r + 3, feat::r + 6, feat::r + 9, feat::p};

// z ← act(z) elementwise and, if slope is given, slope ← act′ at the input (same shape).
template <class Z, class S>
void activate(Activation act, Z&& z, S* slope) {
  switch (act) {
    case Activation::relu:
      if (slope) *slope = (z.array() > 0.0).template cast<double>();
      z = z.cwiseMax(0.0);
      break;
    case Activation::tanh:
      z.array() = 1.0 - 2.0 / (1.0 + (2.0 * z.array()).exp());  // tanh through the vectorized exp
      if (slope) slope->array() = 1.0 - z.array().square();
      break;
    case Activation::silu:
      if (slope) {
        slope->array() = (1.0 + (-z.array()).exp()).inverse();            // σ(z)
        z.array() *= slope->array();                                      // silu(z) = z σ(z)
        slope->array() += z.array() * (1.0 - slope->array());             // σ (1 + z (1 − σ))
      } else {
        z.array() *= (1.0 + (-z.array()).exp()).inverse();  // the same operations as with slopes
      }
      break;
  }
}

// The activation in float (the batched float32 pass; no slopes).
template <class Z>
void activate_float(Activation act, Z&& z) {
  switch (act) {
    case Activation::relu:
      z = z.cwiseMax(0.0f);
      break;
    case Activation::tanh:
      z.array() = 1.0f - 2.0f / (1.0f + (2.0f * z.array()).exp());
      break;
    case Activation::silu:
      z.array() *= (1.0f + (-z.array()).exp()).inverse();
      break;
  }
}

}  // namespace

PinnModel PinnModel::load(const std::string& path) { return PinnModel(read_model_file(path), path); }

PinnModel::PinnModel(ModelFile model, const std::string& source) : file_(std::move(model)) {
  file_.validate(source);
  srb_.emplace(file_.srb, source + ": srb");
  const int n_in = file_.num_features();
  const std::size_t n = file_.layers.size();
  W_.resize(n);
  b_.resize(n);
  for (std::size_t l = 0; l < n; ++l) {
    const DenseLayer& L = file_.layers[l];
    W_[l] = Eigen::Map<const RowMat>(L.W.data(), L.rows, L.cols);
    b_[l] = Eigen::Map<const Eigen::VectorXd>(L.b.data(), L.rows);
  }
  // Fold z = (φ − μ_in)/σ_in into layer 0 and rate = μ_out + σ_out ⊙ y into the last one.
  const Eigen::Map<const Eigen::VectorXd> mu_in(file_.norm.input_mean.data(), n_in);
  const Eigen::Map<const Eigen::VectorXd> sd_in(file_.norm.input_std.data(), n_in);
  const Eigen::Map<const Eigen::VectorXd> mu_out(file_.norm.output_mean.data(), kNumOutputs);
  const Eigen::Map<const Eigen::VectorXd> sd_out(file_.norm.output_std.data(), kNumOutputs);
  W_[0] = W_[0] * sd_in.cwiseInverse().asDiagonal();
  b_[0] -= W_[0] * mu_in;
  W_[n - 1] = sd_out.asDiagonal() * W_[n - 1];
  b_[n - 1] = sd_out.cwiseProduct(b_[n - 1]) + mu_out;
  W32_.resize(n);
  b32_.resize(n);
  for (std::size_t l = 0; l < n; ++l) {
    W32_[l] = W_[l].cast<float>();
    b32_[l] = b_[l].cast<float>();
  }
  // Finite weights can still overflow (e.g. 1e308): such a network predicts nothing, and the
  // controllers would only find out inside their solvers. Its output at the mean of its
  // training inputs must be finite.
  PinnWorkspace ws(*this);
  ws.phi.head(n_in) = mu_in;
  forward(ws, false);
  if (!ws.rate.allFinite())
    throw pinnpc::InputError(source, "network",
                     "expected finite outputs at the mean of the training inputs, got non-finite ones (the layers "
                     "overflow: weights too large)");
}

PinnWorkspace::PinnWorkspace(const PinnModel& model) {
  const int H = model.hidden_width();
  const int L = model.hidden_layers();
  phi.setZero();
  h.assign(L, Eigen::VectorXd::Zero(H));
  slope.assign(L, Eigen::VectorXd::Zero(H));
  for (int l = 0; l < L; ++l) {
    h[l].resize(model.W_[l].rows());
    slope[l].resize(model.W_[l].rows());
  }
  rate.setZero();
  phi_batch.setZero(model.file().num_features(), kMaxBatch);
  h_batch.resize(L);
  for (int l = 0; l < L; ++l) h_batch[l].setZero(model.W_[l].rows(), kMaxBatch);
  rate_batch.setZero(kNumOutputs, kMaxBatch);
  phi_batch32.setZero(model.file().num_features(), kMaxBatch);
  h_batch32.resize(L);
  for (int l = 0; l < L; ++l) h_batch32[l].setZero(model.W_[l].rows(), kMaxBatch);
  rate_batch32.setZero(kNumOutputs, kMaxBatch);
  M0.setZero(kNumOutputs, H);
  M1.setZero(kNumOutputs, H);
  G.setZero();
  J_srb = dynamics::SrbJacobians{};
}

Feat PinnModel::features(const State& x0, const Input& u, const FootVecs& r_c, double T,
                         const dynamics::Payload& w, const StepContext& ctx) noexcept {
  const double c = std::cos(x0(sx::theta + 2)), s = std::sin(x0(sx::theta + 2));
  Feat phi;
  phi(feat::roll) = x0(sx::theta);
  phi(feat::pitch) = x0(sx::theta + 1);
  phi.segment<3>(feat::v) = to_heading(c, s, x0.segment<3>(sx::v));
  phi.segment<3>(feat::w) = to_heading(c, s, x0.segment<3>(sx::w));
  for (int i = 0; i < kNumLegs; ++i) {
    phi.segment<3>(feat::F + 3 * i) = to_heading(c, s, u.segment<3>(3 * i));
    phi.segment<3>(feat::r + 3 * i) = to_heading(c, s, r_c.segment<3>(3 * i));
  }
  phi(feat::t) = T;
  phi(feat::m_p) = w(0);
  phi.segment<3>(feat::p) = to_heading(c, s, w.segment<3>(1));
  for (int i = 0; i < kNumLegs; ++i) phi(feat::stance + i) = ctx.stance[i] ? 1.0 : 0.0;
  return phi;
}

const dynamics::SrbModel& PinnModel::residual_body(PinnWorkspace& ws, const dynamics::Payload& w,
                                                   const StepContext& ctx, dynamics::Payload& w_body) const noexcept {
  if (file_.payload.model != dynamics::PayloadModel::composite) {
    w_body = w;
    return *srb_;
  }
  w_body.setZero();  // the composite body carries the payload; gravity acts at its CoM
  const double m = std::max(0.0, w(0));
  const Vec3 r = ctx.r_p_B.allFinite() ? ctx.r_p_B : Vec3::Zero();
  if (!ws.body || ws.body_m != m || ws.body_r != r) {
    // A valid robot plus a payload of mass ≥ 0 with a valid inertia is a valid body: the
    // constructor's validation does not throw here.
    ws.body.emplace(dynamics::composite_srb_params(file_.srb, m, r, m * file_.payload.inertia_per_kg), "composite");
    ws.body_m = m;
    ws.body_r = r;
  }
  return *ws.body;
}

void PinnModel::forward(PinnWorkspace& ws, bool keep_slopes) const noexcept {
  const int L = hidden_layers();
  for (int l = 0; l < L; ++l) {
    Eigen::VectorXd& z = ws.h[l];
    if (l == 0)
      z.noalias() = W_[0] * ws.phi.head(W_[0].cols());
    else
      z.noalias() = W_[l] * ws.h[l - 1];
    z += b_[l];
    activate(file_.activation, z, keep_slopes ? &ws.slope[l] : nullptr);
  }
  ws.rate.noalias() = W_[L] * ws.h[L - 1];
  ws.rate += b_[L];
}

void PinnModel::forward_batch(PinnWorkspace& ws, int n, Precision precision) const noexcept {
  const int L = hidden_layers();
  if (precision == Precision::float32) {
    ws.phi_batch32.leftCols(n) = ws.phi_batch.leftCols(n).cast<float>();
    for (int l = 0; l < L; ++l) {
      auto Z = ws.h_batch32[l].leftCols(n);
      if (l == 0)
        Z.noalias() = W32_[0] * ws.phi_batch32.leftCols(n);
      else
        Z.noalias() = W32_[l] * ws.h_batch32[l - 1].leftCols(n);
      Z.colwise() += b32_[l];
      activate_float(file_.activation, Z);
    }
    auto R = ws.rate_batch32.leftCols(n);
    R.noalias() = W32_[L] * ws.h_batch32[L - 1].leftCols(n);
    R.colwise() += b32_[L];
    ws.rate_batch.leftCols(n) = R.cast<double>();
    return;
  }
  for (int l = 0; l < L; ++l) {
    auto Z = ws.h_batch[l].leftCols(n);
    if (l == 0)
      Z.noalias() = W_[0] * ws.phi_batch.leftCols(n);
    else
      Z.noalias() = W_[l] * ws.h_batch[l - 1].leftCols(n);
    Z.colwise() += b_[l];
    activate(file_.activation, Z, static_cast<Eigen::MatrixXd*>(nullptr));
  }
  auto R = ws.rate_batch.leftCols(n);
  R.noalias() = W_[L] * ws.h_batch[L - 1].leftCols(n);
  R.colwise() += b_[L];
}

State PinnModel::predict(PinnWorkspace& ws, const State& x0, const Input& u, const FootVecs& r_c, double T,
                         const dynamics::Payload& w, const StepContext& ctx) const noexcept {
  ws.phi = features(x0, u, r_c, T, w, ctx);
  forward(ws, false);
  State x = x0;
  if (file_.form == ModelForm::residual) {
    dynamics::Payload w_body;
    const dynamics::SrbModel& body = residual_body(ws, w, ctx, w_body);
    x = dynamics::rk4_step(body, x0, u, r_c, w_body, T);
  }
  add_network_term(ws.rate, x0, T, x);
  return x;
}

void PinnModel::add_network_term(const Eigen::Matrix<double, kNumOutputs, 1>& rate, const State& x0, double T,
                                 State& x) noexcept {
  const double c = std::cos(x0(sx::theta + 2)), s = std::sin(x0(sx::theta + 2));
  for (int blk : kRotated) x.segment<3>(blk) += to_world(c, s, T * rate.segment<3>(blk));
  x.segment<3>(sx::theta) += T * rate.segment<3>(sx::theta);
}

State PinnModel::predict_body_jacobians(PinnWorkspace& ws, const State& x0, const Input& u, const FootVecs& r_c,
                                        double T, const dynamics::Payload& w, PinnJacobians& J,
                                        const StepContext& ctx) const noexcept {
  if (file_.form != ModelForm::residual) return predict(ws, x0, u, r_c, T, w, ctx);
  ws.phi = features(x0, u, r_c, T, w, ctx);
  forward(ws, false);
  dynamics::Payload w_body;
  const dynamics::SrbModel& body = residual_body(ws, w, ctx, w_body);
  State x = dynamics::rk4_step_jacobians(body, x0, u, r_c, w_body, T, ws.J_srb);
  add_network_term(ws.rate, x0, T, x);
  J.A = ws.J_srb.A;
  J.B = ws.J_srb.B;
  return x;
}

void PinnModel::predict_body_jacobians_batch(PinnWorkspace& ws, std::span<const State> x0, std::span<const Input> u,
                                             std::span<const FootVecs> r_c, double T, const dynamics::Payload& w,
                                             std::span<const StepContext> ctx, std::span<State> x,
                                             std::span<PinnJacobians> J, Precision precision) const noexcept {
  if (file_.form != ModelForm::residual) return;
  const int n = static_cast<int>(std::min<std::size_t>(x0.size(), kMaxBatch));
  const int F = file_.num_features();
  for (int k = 0; k < n; ++k) ws.phi_batch.col(k) = features(x0[k], u[k], r_c[k], T, w, ctx[k]).head(F);
  forward_batch(ws, n, precision);
  for (int k = 0; k < n; ++k) {
    dynamics::Payload w_body;
    const dynamics::SrbModel& body = residual_body(ws, w, ctx[k], w_body);
    x[k] = dynamics::rk4_step_jacobians(body, x0[k], u[k], r_c[k], w_body, T, ws.J_srb);
    add_network_term(ws.rate_batch.col(k), x0[k], T, x[k]);
    J[k].A = ws.J_srb.A;
    J[k].B = ws.J_srb.B;
  }
}

State PinnModel::predict_jacobians(PinnWorkspace& ws, const State& x0, const Input& u, const FootVecs& r_c,
                                   double T, const dynamics::Payload& w, PinnJacobians& J,
                                   const StepContext& ctx) const noexcept {
  ws.phi = features(x0, u, r_c, T, w, ctx);
  forward(ws, true);
  const int L = hidden_layers();

  // Reverse sweep: G = ∂rate/∂φ = W_L D_{L−1} W_{L−1} … D_0 W_0 (D_l = diag of slopes).
  ws.M0 = W_[L] * ws.slope[L - 1].asDiagonal();
  for (int l = L - 1; l >= 1; --l) {
    ws.M1.noalias() = ws.M0 * W_[l];
    ws.M0 = ws.M1 * ws.slope[l - 1].asDiagonal();
  }
  ws.G.leftCols(W_[0].cols()).noalias() = ws.M0 * W_[0];

  const double psi = x0(sx::theta + 2);
  const double c = std::cos(psi), s = std::sin(psi);
  // Rzᵀ as a matrix, for the right factors ∂φ_group/∂(world vector) = Rzᵀ.
  Mat3 RzT;
  RzT << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  // ∂rate/∂ψ through the rotated feature groups: ∂(Rzᵀ a)/∂ψ = −e_z × a_H = (a_H.y, −a_H.x, 0).
  Eigen::Matrix<double, kNumOutputs, 1> drate_dpsi = Eigen::Matrix<double, kNumOutputs, 1>::Zero();
  for (int g : kVectorGroups) drate_dpsi += ws.G.col(g) * ws.phi(g + 1) - ws.G.col(g + 1) * ws.phi(g);

  // ∂rate/∂x₀ and ∂rate/∂u (12 × 12 each), written into J then mapped through x = x₀ + Q T rate.
  Mat12& A = J.A;
  Mat12& B = J.B;
  A.block<12, 3>(0, sx::p).setZero();
  A.col(sx::theta) = ws.G.col(feat::roll);
  A.col(sx::theta + 1) = ws.G.col(feat::pitch);
  A.col(sx::theta + 2) = drate_dpsi;
  A.block<12, 3>(0, sx::v).noalias() = ws.G.block<12, 3>(0, feat::v) * RzT;
  A.block<12, 3>(0, sx::w).noalias() = ws.G.block<12, 3>(0, feat::w) * RzT;
  for (int i = 0; i < kNumLegs; ++i) B.block<12, 3>(0, 3 * i).noalias() = ws.G.block<12, 3>(0, feat::F + 3 * i) * RzT;

  A *= T;
  B *= T;
  Mat3 Rz = RzT.transpose();
  for (int blk : kRotated) {
    A.block<3, 12>(blk, 0) = (Rz * A.block<3, 12>(blk, 0)).eval();
    B.block<3, 12>(blk, 0) = (Rz * B.block<3, 12>(blk, 0)).eval();
  }
  State x = x0;
  for (int blk : kRotated) {
    const Vec3 d = to_world(c, s, T * ws.rate.segment<3>(blk));
    x.segment<3>(blk) += d;
    // ∂(Rz a)/∂ψ = e_z × (Rz a).
    A(blk, sx::theta + 2) -= d.y();
    A(blk + 1, sx::theta + 2) += d.x();
  }
  x.segment<3>(sx::theta) += T * ws.rate.segment<3>(sx::theta);
  if (file_.form == ModelForm::residual) {
    // x = RK4(x₀) + (network term): x₀'s identity is the RK4 step's (its A includes it).
    dynamics::Payload w_body;
    const dynamics::SrbModel& body = residual_body(ws, w, ctx, w_body);
    const State x_srb = dynamics::rk4_step_jacobians(body, x0, u, r_c, w_body, T, ws.J_srb);
    x += x_srb - x0;
    A += ws.J_srb.A;
    B += ws.J_srb.B;
    return x;
  }
  A.diagonal().array() += 1.0;
  return x;
}

void PinnModel::rollout(PinnWorkspace& ws, const State& x0, std::span<const Input> u, std::span<const FootVecs> r_c,
                        double T, const dynamics::Payload& w, std::span<State> x, std::span<PinnJacobians> J,
                        std::span<const StepContext> ctx) const noexcept {
  const std::size_t N = x.size();
  const State* prev = &x0;
  const StepContext none;
  for (std::size_t k = 0; k < N && k < u.size() && k < r_c.size(); ++k) {
    const StepContext& c = ctx.size() >= N ? ctx[k] : none;
    x[k] = J.size() >= N ? predict_jacobians(ws, *prev, u[k], r_c[k], T, w, J[k], c)
                         : predict(ws, *prev, u[k], r_c[k], T, w, c);
    prev = &x[k];
  }
}

}  // namespace pinnpc::pinn
