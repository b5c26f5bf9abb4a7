#include "pinn/torch_pinn.hpp"

#include <cmath>

namespace pinnpc::pinn::torch_impl {

namespace {

using torch::indexing::Slice;

// Columns [from, from + n) of a B × k tensor.
torch::Tensor cols(const torch::Tensor& a, int from, int n) { return a.index({Slice(), Slice(from, from + n)}); }

// Rotates every consecutive 3-vector of a (B × 3n) about z: sign = +1 gives Rz(ψ)ᵀ a
// (world → heading), −1 gives Rz(ψ) a (heading → world). c, s: B × 1.
torch::Tensor rotate_z(const torch::Tensor& a, const torch::Tensor& c, const torch::Tensor& s, double sign) {
  const auto v = a.reshape({a.size(0), -1, 3});
  const auto cc = c.unsqueeze(2), ss = sign * s.unsqueeze(2);
  const auto x = v.index({Slice(), Slice(), Slice(0, 1)});
  const auto y = v.index({Slice(), Slice(), Slice(1, 2)});
  const auto z = v.index({Slice(), Slice(), Slice(2, 3)});
  return torch::cat({cc * x + ss * y, -ss * x + cc * y, z}, 2).reshape({a.size(0), -1});
}

torch::Tensor wrap(const torch::Tensor& a) { return torch::atan2(torch::sin(a), torch::cos(a)); }

torch::Tensor mat3(const Mat3& m, const torch::TensorOptions& o) {
  auto t = torch::empty({3, 3}, torch::TensorOptions().dtype(torch::kDouble));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = m(i, j);
  return t.to(o);
}

// (B×3×3) · (B×3).
torch::Tensor bmat_vec(const torch::Tensor& M, const torch::Tensor& v) { return torch::matmul(M, v.unsqueeze(2)).squeeze(2); }
torch::Tensor cross3(const torch::Tensor& a, const torch::Tensor& b) { return torch::linalg_cross(a, b, 1); }

torch::Tensor vec_tensor(const std::vector<double>& v, torch::Dtype dtype) {
  return torch::tensor(v, torch::TensorOptions().dtype(torch::kDouble)).to(dtype);
}

}  // namespace

torch::Tensor features(const torch::Tensor& x0, const torch::Tensor& u, const torch::Tensor& r_c,
                       const torch::Tensor& t, const torch::Tensor& w, const torch::Tensor& stance) {
  const auto psi = cols(x0, sx::theta + 2, 1);
  const auto c = torch::cos(psi), s = torch::sin(psi);
  std::vector<torch::Tensor> parts = {cols(x0, sx::theta, 2), rotate_z(cols(x0, sx::v, 3), c, s, 1.0),
                                      rotate_z(cols(x0, sx::w, 3), c, s, 1.0), rotate_z(u, c, s, 1.0),
                                      rotate_z(r_c, c, s, 1.0), t.reshape({-1, 1}), cols(w, 0, 1),
                                      rotate_z(cols(w, 1, 3), c, s, 1.0)};
  if (stance.defined()) parts.push_back(stance.to(x0.scalar_type()));
  return torch::cat(parts, 1);
}

torch::Tensor heading_deltas(const torch::Tensor& x0, const torch::Tensor& xT) {
  const auto psi = cols(x0, sx::theta + 2, 1);
  const auto c = torch::cos(psi), s = torch::sin(psi);
  const auto d = xT - x0;
  return torch::cat({rotate_z(cols(d, sx::p, 3), c, s, 1.0), wrap(cols(d, sx::theta, 3)),
                     rotate_z(cols(d, sx::v, 3), c, s, 1.0), rotate_z(cols(d, sx::w, 3), c, s, 1.0)},
                    1);
}

torch::Tensor compose_state(const torch::Tensor& x0, const torch::Tensor& delta_H) {
  const auto psi = cols(x0, sx::theta + 2, 1);
  const auto c = torch::cos(psi), s = torch::sin(psi);
  return x0 + torch::cat({rotate_z(cols(delta_H, sx::p, 3), c, s, -1.0), cols(delta_H, sx::theta, 3),
                          rotate_z(cols(delta_H, sx::v, 3), c, s, -1.0),
                          rotate_z(cols(delta_H, sx::w, 3), c, s, -1.0)},
                         1);
}

BodyRows composite_rows(const dynamics::SrbParams& srb, const dynamics::PayloadPhysics& payload,
                        const torch::Tensor& m_p, const torch::Tensor& r_p) {
  const auto o = r_p.options();
  const auto B = r_p.size(0);
  const auto com_r = torch::tensor({srb.com_B.x(), srb.com_B.y(), srb.com_B.z()},
                                   torch::TensorOptions().dtype(torch::kDouble))
                         .to(o)
                         .expand({B, 3});
  const auto mp = m_p.reshape({B, 1});
  BodyRows b;
  b.mass = srb.mass + mp;
  b.com = (srb.mass * com_r + mp * r_p) / b.mass;
  // S(d) = |d|² I − d dᵀ, batched.
  const auto eye = torch::eye(3, o).expand({B, 3, 3});
  const auto S = [&](const torch::Tensor& d) {
    return d.square().sum(1).reshape({B, 1, 1}) * eye - d.unsqueeze(2) * d.unsqueeze(1);
  };
  const auto m3 = mp.reshape({B, 1, 1});
  b.I = mat3(srb.inertia_B, o).expand({B, 3, 3}) + srb.mass * S(com_r - b.com) +
        m3 * mat3(payload.inertia_per_kg, o).expand({B, 3, 3}) + m3 * S(r_p - b.com);
  b.I_inv = torch::linalg_inv(b.I);
  return b;
}

BodyRows select_rows(const BodyRows& b, const torch::Tensor& idx) {
  return {b.mass.index_select(0, idx), b.com.index_select(0, idx), b.I.index_select(0, idx),
          b.I_inv.index_select(0, idx)};
}

torch::Tensor srb_f_rows(const dynamics::SrbParams& srb, const BodyRows& body, const torch::Tensor& x,
                         const torch::Tensor& u, const torch::Tensor& r_c, const torch::Tensor& p) {
  const auto o = x.options();
  const auto r = x.select(1, sx::theta), pt = x.select(1, sx::theta + 1), y = x.select(1, sx::theta + 2);
  const auto cr = torch::cos(r), sr = torch::sin(r), cp = torch::cos(pt), sp = torch::sin(pt);
  const auto cy = torch::cos(y), sy = torch::sin(y);
  // R = Rz(y) Ry(p) Rx(r), B × 3 × 3.
  const auto R = torch::stack({cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
                               sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,  //
                               -sp, cp * sr, cp * cr},
                              1)
                     .reshape({-1, 3, 3});
  const auto Rt = R.transpose(1, 2);
  const auto v = cols(x, sx::v, 3), om = cols(x, sx::w, 3);
  // Θ̇ = E(Θ)⁻¹ ω.
  const auto a = cy * om.select(1, 0) + sy * om.select(1, 1);
  const auto b = -sy * om.select(1, 0) + cy * om.select(1, 1);
  const auto theta_dot = torch::stack({a / cp, b, a * torch::tan(pt) + om.select(1, 2)}, 1);

  const auto c = bmat_vec(R, body.com);
  const auto F = u.reshape({-1, 4, 3});
  const auto F_sum = F.sum(1);
  const auto arm = r_c.reshape({-1, 4, 3}) - c.unsqueeze(1);
  const auto tau = torch::linalg_cross(arm, F, 2).sum(1);
  auto n = tau;
  if (srb.gyroscopic) {
    const auto L = bmat_vec(R, bmat_vec(body.I, bmat_vec(Rt, om)));
    n = tau - cross3(om, L);
  }
  auto alpha = bmat_vec(R, bmat_vec(body.I_inv, bmat_vec(Rt, n)));
  if (p.defined()) alpha = alpha + p;
  auto acc = F_sum / body.mass - cross3(alpha, c) - cross3(om, cross3(om, c));
  acc = acc - torch::tensor({0.0, 0.0, srb.gravity}, torch::TensorOptions().dtype(torch::kDouble)).to(o);
  return torch::cat({v, theta_dot, acc, alpha}, 1);
}

torch::Tensor srb_f(const dynamics::SrbParams& srb, const torch::Tensor& x, const torch::Tensor& u,
                    const torch::Tensor& r_c, const torch::Tensor& w) {
  const auto o = x.options();
  const auto B = x.size(0);
  BodyRows body;
  body.mass = srb.mass + cols(w, 0, 1);
  body.com = torch::tensor({srb.com_B.x(), srb.com_B.y(), srb.com_B.z()}, torch::TensorOptions().dtype(torch::kDouble))
                 .to(o)
                 .expand({B, 3});
  body.I = mat3(srb.inertia_B, o).expand({B, 3, 3});
  body.I_inv = mat3(srb.inertia_B.inverse(), o).expand({B, 3, 3});
  return srb_f_rows(srb, body, x, u, r_c, cols(w, 1, 3));
}

torch::Tensor heading_state(const torch::Tensor& phi, const torch::Tensor& delta_H) {
  return torch::cat({cols(delta_H, sx::p, 3), cols(phi, feat::roll, 2) + cols(delta_H, sx::theta, 2),
                     cols(delta_H, sx::theta + 2, 1), cols(phi, feat::v, 3) + cols(delta_H, sx::v, 3),
                     cols(phi, feat::w, 3) + cols(delta_H, sx::w, 3)},
                    1);
}

torch::Tensor heading_f(const dynamics::SrbParams& srb, const torch::Tensor& phi, const torch::Tensor& delta_H,
                        const dynamics::PayloadPhysics& payload, const torch::Tensor& r_p) {
  if (payload.model == dynamics::PayloadModel::composite)
    return heading_f_body(srb, phi, delta_H, composite_rows(srb, payload, cols(phi, feat::m_p, 1), r_p.to(phi.scalar_type())));
  return srb_f(srb, heading_state(phi, delta_H), cols(phi, feat::F, 12), cols(phi, feat::r, 12),
               torch::cat({cols(phi, feat::m_p, 1), cols(phi, feat::p, 3)}, 1));
}

torch::Tensor heading_f_body(const dynamics::SrbParams& srb, const torch::Tensor& phi, const torch::Tensor& delta_H,
                             const BodyRows& body) {
  return srb_f_rows(srb, body, heading_state(phi, delta_H), cols(phi, feat::F, 12), cols(phi, feat::r, 12), {});
}

torch::Tensor srb_rk4_delta(const dynamics::SrbParams& srb, const torch::Tensor& phi, const torch::Tensor& t,
                            const BodyRows& body) {
  const auto x0 = heading_state(phi, torch::zeros({phi.size(0), kNumOutputs}, phi.options()));
  const auto u = cols(phi, feat::F, 12), r = cols(phi, feat::r, 12);
  const auto w = torch::cat({cols(phi, feat::m_p, 1), cols(phi, feat::p, 3)}, 1);
  const auto f = [&](const torch::Tensor& x) {
    return body.mass.defined() ? srb_f_rows(srb, body, x, u, r, {}) : srb_f(srb, x, u, r, w);
  };
  const auto h = t.reshape({-1, 1});
  const auto k1 = f(x0);
  const auto k2 = f(x0 + 0.5 * h * k1);
  const auto k3 = f(x0 + 0.5 * h * k2);
  const auto k4 = f(x0 + h * k3);
  return (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

PinnNetImpl::PinnNetImpl(int hidden_layers, int hidden_width, Activation activation, const Normalization& norm,
                         torch::Dtype dtype, int inputs, bool force_inputs)
    : activation_(activation) {
  int in = inputs;
  for (int l = 0; l <= hidden_layers; ++l) {
    const int out = l == hidden_layers ? kNumOutputs : hidden_width;
    linears_.push_back(register_module("linear" + std::to_string(l), torch::nn::Linear(in, out)));
    in = out;
  }
  to(dtype);
  if (!force_inputs) {
    auto mask = torch::ones({1, inputs}, torch::TensorOptions().dtype(dtype));
    mask.index_put_({Slice(), Slice(feat::F, feat::F + 12)}, 0.0);
    torch::NoGradGuard ng;
    linears_[0]->weight.mul_(mask);
    linears_[0]->weight.register_hook([mask](torch::Tensor g) { return g * mask; });
  }
  mu_in_ = register_buffer("mu_in", vec_tensor(norm.input_mean, dtype));
  sd_in_ = register_buffer("sd_in", vec_tensor(norm.input_std, dtype));
  mu_out_ = register_buffer("mu_out", vec_tensor(norm.output_mean, dtype));
  sd_out_ = register_buffer("sd_out", vec_tensor(norm.output_std, dtype));
}

torch::Tensor PinnNetImpl::act(const torch::Tensor& z) const {
  switch (activation_) {
    case Activation::relu: return torch::relu(z);
    case Activation::tanh: return torch::tanh(z);
    case Activation::silu: return torch::silu(z);
  }
  return z;
}

torch::Tensor PinnNetImpl::act_slope(const torch::Tensor& z, const torch::Tensor& a) const {
  switch (activation_) {
    case Activation::relu: return (z > 0).to(z.scalar_type());
    case Activation::tanh: return 1.0 - a * a;
    case Activation::silu: {
      const auto s = torch::sigmoid(z);
      return s * (1.0 + z * (1.0 - s));
    }
  }
  return torch::ones_like(z);
}

torch::Tensor PinnNetImpl::rate(const torch::Tensor& phi) {
  auto h = (phi - mu_in_) / sd_in_;
  const std::size_t L = linears_.size() - 1;
  for (std::size_t l = 0; l < L; ++l) h = act(linears_[l]->forward(h));
  return mu_out_ + sd_out_ * linears_[L]->forward(h);
}

std::pair<torch::Tensor, torch::Tensor> PinnNetImpl::rate_and_dt(const torch::Tensor& phi) {
  auto h = (phi - mu_in_) / sd_in_;
  // ∂z₀/∂t = W₀[:, t] / σ_t, the same for every row.
  auto dh = (linears_[0]->weight.select(1, feat::t) / sd_in_[feat::t]).unsqueeze(0);
  const std::size_t L = linears_.size() - 1;
  for (std::size_t l = 0; l < L; ++l) {
    const auto z = linears_[l]->forward(h);
    const auto dz = l == 0 ? dh : torch::matmul(dh, linears_[l]->weight.t());
    h = act(z);
    dh = act_slope(z, h) * dz;
  }
  const auto out = linears_[L]->forward(h);
  const auto dout = torch::matmul(dh, linears_[L]->weight.t());
  return {mu_out_ + sd_out_ * out, sd_out_ * dout};
}

std::pair<torch::Tensor, torch::Tensor> PinnNetImpl::delta_and_dt(const torch::Tensor& phi) {
  const auto t = phi.select(1, feat::t).unsqueeze(1);
  auto [r, dr] = rate_and_dt(phi);
  return {t * r, r + t * dr};
}

std::vector<DenseLayer> PinnNetImpl::export_layers() const {
  std::vector<DenseLayer> out;
  torch::NoGradGuard ng;
  for (const auto& lin : linears_) {
    DenseLayer L;
    const auto W = lin->weight.to(torch::kDouble).contiguous();
    const auto b = lin->bias.to(torch::kDouble).contiguous();
    L.rows = static_cast<int>(W.size(0));
    L.cols = static_cast<int>(W.size(1));
    L.W.assign(W.data_ptr<double>(), W.data_ptr<double>() + W.numel());
    L.b.assign(b.data_ptr<double>(), b.data_ptr<double>() + b.numel());
    out.push_back(std::move(L));
  }
  return out;
}

void PinnNetImpl::import_layers(const std::vector<DenseLayer>& layers) {
  torch::NoGradGuard ng;
  for (std::size_t l = 0; l < linears_.size() && l < layers.size(); ++l) {
    const DenseLayer& L = layers[l];
    auto& lin = linears_[l];
    const auto dt = lin->weight.scalar_type();
    lin->weight.copy_(torch::tensor(L.W, torch::TensorOptions().dtype(torch::kDouble)).reshape({L.rows, L.cols}).to(dt));
    lin->bias.copy_(torch::tensor(L.b, torch::TensorOptions().dtype(torch::kDouble)).to(dt));
  }
}

}  // namespace pinnpc::pinn::torch_impl
