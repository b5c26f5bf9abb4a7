#include <algorithm>
#include <cmath>
#include <vector>

#include "pinn/trainer_internal.hpp"

namespace pinnpc::pinn::training {

// Σ of squared normalized residuals (sums, not means, so that chunks add up). srb_delta: the
// SRB term Δ_H^SRB(T) of the residual form (undefined: direct form).
torch::Tensor data_sq_sum(ti::PinnNet& net, const torch::Tensor& phi, const torch::Tensor& delta, const Scales& sc,
                          const torch::Tensor& srb_delta) {
  const auto t = phi.select(1, feat::t).unsqueeze(1);
  auto pred = t * net->rate(phi);
  if (srb_delta.defined()) pred = pred + srb_delta;
  return ((pred - delta) / sc.data_scale).square().sum();
}

// The bodies of collocation points φ_c whose payload CoMs are r_p_c.
PointBodies bodies_of(const Physics& ph, const torch::Tensor& phi_c, const torch::Tensor& r_p_c) {
  if (ph.payload.model != dynamics::PayloadModel::composite) return {};
  torch::NoGradGuard ng;
  return {true, ti::composite_rows(ph.srb, ph.payload, phi_c.index({Slice(), Slice(feat::m_p, feat::m_p + 1)}), r_p_c)};
}

PointBodies select(const PointBodies& b, const torch::Tensor& idx) {
  return b.composite ? PointBodies{true, ti::select_rows(b.body, idx)} : PointBodies{};
}

// The residual form's SRB term at points φ (float) whose payload CoMs are r_p: Δ_H^SRB(t) and
// dΔ_H^SRB/dt, computed in double without gradients (the term does not depend on the weights),
// the derivative by a central difference of h = 1e-6 s (truncation O(h²) ≈ 1e-12 of the
// rates, rounding ≈ 1e-10). Returned in φ's dtype.
SrbTerm srb_term(const Physics& ph, const torch::Tensor& phi, const torch::Tensor& r_p, bool with_dt) {
  torch::NoGradGuard ng;
  const auto phi64 = phi.to(torch::kDouble);
  ti::BodyRows body;
  if (ph.payload.model == dynamics::PayloadModel::composite)
    body = ti::composite_rows(ph.srb, ph.payload, phi64.index({Slice(), Slice(feat::m_p, feat::m_p + 1)}).clamp_min(0.0),
                              r_p.to(torch::kDouble));
  const auto t = phi64.select(1, feat::t);
  SrbTerm out;
  out.delta = ti::srb_rk4_delta(ph.srb, phi64, t, body).to(phi.scalar_type());
  if (with_dt) {
    constexpr double h = 1e-6;
    out.ddelta = ((ti::srb_rk4_delta(ph.srb, phi64, t + h, body) - ti::srb_rk4_delta(ph.srb, phi64, t - h, body)) /
                  (2.0 * h))
                     .to(phi.scalar_type());
  }
  return out;
}

// The SRB term of a whole set, in chunks (residual form; undefined otherwise).
torch::Tensor srb_deltas(const Physics& ph, const torch::Tensor& phi, const torch::Tensor& r_p, bool residual) {
  if (!residual) return {};
  constexpr std::int64_t kChunk = 16384;
  std::vector<torch::Tensor> parts;
  for (std::int64_t i = 0; i < phi.size(0); i += kChunk) {
    const auto s = Slice(i, std::min(i + kChunk, phi.size(0)));
    parts.push_back(srb_term(ph, phi.index({s}), r_p.index({s}), false).delta);
  }
  return torch::cat(parts, 0);
}

torch::Tensor physics_sq_sum(ti::PinnNet& net, const Physics& ph, const torch::Tensor& phi_c, const PointBodies& bodies,
                             const Scales& sc, const SrbTerm& srb) {
  auto [delta, ddelta] = net->delta_and_dt(phi_c);
  if (srb.delta.defined()) {
    delta = delta + srb.delta;
    ddelta = ddelta + srb.ddelta;
  }
  const auto f = bodies.composite ? ti::heading_f_body(ph.srb, phi_c, delta, bodies.body) : ti::heading_f(ph.srb, phi_c, delta);
  return (((ddelta - f) / sc.output_std).square() * sc.row_weight).sum();
}

// Features with the t column replaced by collocation times.
torch::Tensor with_times(const torch::Tensor& phi, const torch::Tensor& t) {
  auto c = phi.clone();
  c.index_put_({Slice(), feat::t}, t);
  return c;
}

// Collocation inputs: the pairs' features, optionally jittered by Gaussian noise of
// `jitter_sd` (37, zero for t) per feature, with times drawn from U[0, t_max].
torch::Tensor collocation(const torch::Tensor& phi, const torch::Tensor& jitter_sd, double t_max) {
  auto c = with_times(phi, torch::rand({phi.size(0)}, phi.options()) * t_max);
  if (jitter_sd.defined()) {
    c += torch::randn_like(c) * jitter_sd;
    c.index_put_({Slice(), feat::m_p}, c.select(1, feat::m_p).clamp_min(0.0));  // a payload has mass ≥ 0
  }
  return c;
}

// Rows of a tensor that may be undefined (then undefined).
torch::Tensor rows_of(const torch::Tensor& t, const Slice& s) { return t.defined() ? t.index({s}) : t; }
torch::Tensor rows_of(const torch::Tensor& t, const torch::Tensor& idx) { return t.defined() ? t.index_select(0, idx) : t; }
SrbTerm rows_of(const SrbTerm& t, const Slice& s) { return {rows_of(t.delta, s), rows_of(t.ddelta, s)}; }

// Mean losses over a whole set, in chunks, without gradients. srb_delta / srb_c: the SRB
// terms of the data and collocation points (residual form; undefined otherwise).
EvalLosses evaluate(ti::PinnNet& net, const Physics& ph, const torch::Tensor& phi, const torch::Tensor& delta,
                    const torch::Tensor& phi_c, const PointBodies& bodies_c, const Scales& sc,
                    const torch::Tensor& srb_delta, const SrbTerm& srb_c) {
  torch::NoGradGuard ng;
  constexpr std::int64_t kChunk = 16384;
  double d = 0.0, p = 0.0;
  for (std::int64_t i = 0; i < phi.size(0); i += kChunk) {
    const auto s = Slice(i, std::min(i + kChunk, phi.size(0)));
    d += data_sq_sum(net, phi.index({s}), delta.index({s}), sc, rows_of(srb_delta, s)).item<double>();
  }
  for (std::int64_t i = 0; i < phi_c.size(0); i += kChunk) {
    const auto s = Slice(i, std::min(i + kChunk, phi_c.size(0)));
    const auto rows = torch::arange(i, std::min(i + kChunk, phi_c.size(0)), torch::TensorOptions().dtype(torch::kLong));
    p += physics_sq_sum(net, ph, phi_c.index({s}), select(bodies_c, rows), sc, rows_of(srb_c, s)).item<double>();
  }
  return {d / (12.0 * phi.size(0)), p / (12.0 * phi_c.size(0))};
}

CollocationPoints collocation_points(const TrainInputs& in, const torch::Tensor& phi_rows, const torch::Tensor& idx) {
  CollocationPoints c;
  c.n = std::max<std::int64_t>(1, std::llround(in.settings.collocation_fraction * phi_rows.size(0)));
  c.phi = collocation(phi_rows.index({Slice(0, c.n)}), in.jitter_sd, in.t_max);
  const auto idx_c = idx.index({Slice(0, c.n)});
  c.bodies = in.jitter_sd.defined() ? bodies_of(in.physics, c.phi, in.r_p.index_select(0, idx_c))
                                    : select(in.bodies, idx_c);
  c.srb = in.residual ? srb_term(in.physics, c.phi, in.r_p.index_select(0, idx_c), true) : SrbTerm{};
  return c;
}

}  // namespace pinnpc::pinn::training
