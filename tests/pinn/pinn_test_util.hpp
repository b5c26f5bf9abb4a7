#pragma once
// Shared by the PINN tests and benchmark: seeded random models and points, and synthetic
// training pairs generated from the SRB model (the exact solution of the physics the
// trainer's physics loss encodes).
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <unistd.h>

#include "common/rotation.hpp"
#include "dynamics/rk4.hpp"
#include "pinn/dataset.hpp"
#include "pinn/model_file.hpp"
#include "pinn/training_pairs.hpp"

namespace pinnpc::pinn::test_util {

inline std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("pinnpc_test_" + name + "_" + std::to_string(::getpid()))).string();
}

inline dynamics::SrbParams kirin_like_srb(bool com_offset = true, bool gyroscopic = false) {
  dynamics::SrbParams p;
  p.mass = 52.0;
  p.inertia_B << 1.1, 0.02, -0.03,
                 0.02, 2.4, 0.01,
                 -0.03, 0.01, 2.9;
  p.com_B = com_offset ? Vec3(0.012, -0.004, -0.03) : Vec3::Zero();
  p.gyroscopic = gyroscopic;
  return p;
}

class Sampler {
 public:
  explicit Sampler(unsigned seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(rng_); }
  Vec3 vec3(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }

  // Trotting-like states: |roll|, |pitch| ≤ 0.15 rad, any heading, walking speeds.
  State state() {
    State x;
    x.segment<3>(sx::p) = Vec3(uniform(-2.0, 2.0), uniform(-2.0, 2.0), uniform(0.33, 0.43));
    x.segment<3>(sx::theta) = Vec3(uniform(-0.15, 0.15), uniform(-0.15, 0.15), uniform(-std::numbers::pi, std::numbers::pi));
    x.segment<3>(sx::v) = Vec3(uniform(-0.5, 0.5), uniform(-0.3, 0.3), uniform(-0.2, 0.2));
    x.segment<3>(sx::w) = vec3(-0.8, 0.8);
    return x;
  }
  // Feet near the corners of a 0.7 m × 0.4 m stance under the base, turned with the heading.
  FootVecs feet(double yaw) {
    const Mat3 Rz = rotation_from_rpy(Vec3(0.0, 0.0, yaw));
    FootVecs r;
    const double sx_[4] = {1, 1, -1, -1}, sy_[4] = {1, -1, 1, -1};
    for (int i = 0; i < kNumLegs; ++i)
      r.segment<3>(3 * i) = Rz * (Vec3(0.35 * sx_[i], 0.2 * sy_[i], -0.38) + vec3(-0.05, 0.05));
    return r;
  }
  // Stance forces carrying a total weight `weight` N on a random pair or all four feet.
  Input forces(double weight, double yaw) {
    const Mat3 Rz = rotation_from_rpy(Vec3(0.0, 0.0, yaw));
    Input u = Input::Zero();
    const int pattern = static_cast<int>(uniform(0.0, 3.0));  // 0: all, 1: LF+RH, 2: RF+LH
    const bool on[3][4] = {{true, true, true, true}, {true, false, false, true}, {false, true, true, false}};
    const int n = pattern == 0 ? 4 : 2;
    for (int i = 0; i < kNumLegs; ++i) {
      if (!on[pattern][i]) continue;
      const double fz = weight / n * uniform(0.8, 1.2);
      u.segment<3>(3 * i) = Rz * Vec3(uniform(-0.15, 0.15) * fz, uniform(-0.1, 0.1) * fz, fz);
    }
    return u;
  }
  std::mt19937& rng() { return rng_; }

 private:
  std::mt19937 rng_;
};

// n pairs (x₀, u, r_c, T, ω̂) → x(T) by RK4 with 8 substeps of the SRB model, payloads
// m_p ∈ [mass_lo, mass_hi] kg with CoM offsets up to ±0.08 m, T ∈ (0, t_max].
inline TrainingPairs synthetic_pairs(const dynamics::SrbModel& model, std::size_t n, unsigned seed, double t_max,
                                     double mass_lo = 0.0, double mass_hi = 100.0) {
  Sampler s(seed);
  TrainingPairs p;
  const double g = model.params().gravity;
  for (std::size_t k = 0; k < n; ++k) {
    const State x0 = s.state();
    const double yaw = x0(sx::theta + 2);
    const double m_p = s.uniform(mass_lo, mass_hi);
    const dynamics::Payload w =
        model.payload_params(x0.segment<3>(sx::theta), m_p, Vec3(s.uniform(-0.08, 0.08), s.uniform(-0.05, 0.05), 0.1));
    const Input u = s.forces((model.params().mass + m_p) * g * s.uniform(0.85, 1.15), yaw);
    const FootVecs r = s.feet(yaw);
    const double T = s.uniform(0.05 * t_max, t_max);
    State x = x0;
    for (int i = 0; i < 8; ++i) x = dynamics::rk4_step(model, x, u, r, w, T / 8.0);
    auto put = [](std::vector<double>& v, const auto& a) { v.insert(v.end(), a.data(), a.data() + a.size()); };
    put(p.x0, x0);
    put(p.u, u);
    put(p.r_c, r);
    p.T.push_back(T);
    put(p.w, w);
    put(p.w_true, w);
    put(p.xT, x);
    p.instance.push_back(static_cast<std::int64_t>(k));
    p.k0.push_back(0);
  }
  return p;
}

// A model file with random weights (He-scaled) and plausible normalization, for tests of the
// kernel that do not need a trained network; optionally with the model options (the residual
// form with the paper's or the composite payload — a 0.4 × 0.3 × 0.2 m box —, contact inputs).
inline ModelFile random_model(int hidden_layers, int width, Activation act, unsigned seed,
                              ModelForm form = ModelForm::direct, bool contact = false,
                              dynamics::PayloadModel payload = dynamics::PayloadModel::paper) {
  Sampler s(seed);
  ModelFile m;
  m.activation = act;
  m.form = form;
  m.contact_inputs = contact;
  m.payload.model = payload;
  if (payload == dynamics::PayloadModel::composite) m.payload.inertia_per_kg = dynamics::box_inertia_per_kg(Vec3(0.4, 0.3, 0.2));
  const int n_in = m.num_features();
  int in = n_in;
  for (int l = 0; l <= hidden_layers; ++l) {
    DenseLayer L;
    L.rows = l == hidden_layers ? kNumOutputs : width;
    L.cols = in;
    const double scale = std::sqrt(2.0 / in);
    for (int i = 0; i < L.rows * L.cols; ++i) L.W.push_back(scale * s.normal());
    for (int i = 0; i < L.rows; ++i) L.b.push_back(0.1 * s.normal());
    m.layers.push_back(std::move(L));
    in = width;
  }
  for (int i = 0; i < n_in; ++i) {
    m.norm.input_mean.push_back(0.1 * s.normal());
    m.norm.input_std.push_back(s.uniform(0.2, 2.0));
  }
  for (int i = kNumFeatures; i < n_in; ++i) {  // stance flags
    m.norm.input_mean[i] = 0.5;
    m.norm.input_std[i] = 0.5;
  }
  // Forces and payload mass on their physical scales, so that the first layer sees O(1) inputs.
  for (int i = feat::F; i < feat::F + 12; ++i) {
    m.norm.input_mean[i] = (i - feat::F) % 3 == 2 ? 200.0 : 0.0;
    m.norm.input_std[i] = s.uniform(60.0, 150.0);
  }
  m.norm.input_mean[feat::m_p] = 50.0;
  m.norm.input_std[feat::m_p] = 30.0;
  m.norm.input_mean[feat::t] = 0.015;
  m.norm.input_std[feat::t] = 0.009;
  for (int i = 0; i < kNumOutputs; ++i) {
    m.norm.output_mean.push_back(0.1 * s.normal());
    m.norm.output_std.push_back(s.uniform(0.2, 3.0));
    m.norm.data_scale.push_back(s.uniform(0.001, 0.05));
  }
  m.t_min = 0.01;
  m.t_max = 0.03;
  m.payload_mass_range = {0.0, 100.0};
  m.payload_p_range = {-2, -2, -2, 2, 2, 2};
  m.srb = kirin_like_srb();
  m.training.history_columns = {"epoch", "loss"};
  m.training.history = {0, 1.0, 1, 0.5};
  m.training.config_yaml = "seed: 1\n";
  m.training.data_source = "random";
  return m;
}

// A dataset file whose instances follow the SRB model exactly: 100 Hz samples of 1.5 s of
// near-standing motion under random stance forces with an attitude PD (commanded = measured, redrawn every 3
// samples, i.e. constant over the 0.03 s windows that start at multiples of 3) on feet fixed
// relative to the base, each interval
// integrated with 10 RK4 substeps under the true payload ω (mass 20 + 10 i kg at the CoM,
// so p = 0 at every attitude and a held ω is exact); the "identified" payload has 1.5 kg more
// mass. A push is recorded in instance 0 at t = 0.5 s for 0.1 s (its force is not applied:
// pairs overlapping it are excluded anyway).
inline void write_srb_dataset(const std::string& path, const dynamics::SrbModel& model, int instances,
                              unsigned seed) {
  DatasetHeader h;
  h.robot = "synthetic-srb";
  h.controller = "random stance forces";
  h.identification = "truth + 1.5 kg";
  h.instances_total = instances;
  h.sample_rate_hz = 100.0;
  DatasetWriter w(path, h);
  Sampler s(seed);
  const double g = model.params().gravity;
  const Vec3 r_p = Vec3::Zero();
  for (int i = 0; i < instances; ++i) {
    InstanceRecord r;
    const std::size_t n = 150;
    r.resize(n);
    r.index = i;
    r.seed = seed + i;
    r.payload_mass_kg = 20.0 + 10.0 * i;
    r.payload_com_offset_m = r_p;
    r.mass_est_kg = r.payload_mass_kg + 1.5;
    r.offset_est_m = r_p;
    r.yaw0_rad = 2.95;
    if (i == 0) r.pushes.push_back({0.5, 0.1, Vec3(50.0, 0.0, 0.0)});
    State x = State::Zero();
    x(sx::p + 2) = 0.38;
    x(sx::theta + 1) = -0.05;
    x(sx::theta + 2) = 2.95 + s.uniform(-0.1, 0.1);
    x.segment<3>(sx::v) = rotation_from_rpy(Vec3(0, 0, x(5))) * Vec3(0.2, 0.0, 0.0);
    const double weight = (model.params().mass + r.payload_mass_kg) * g;
    const FootVecs rc = s.feet(x(5));
    Input u = Input::Zero();
    for (std::size_t k = 0; k < n; ++k) {
      r.t[k] = 0.01 * k;
      const Vec3 rpy = x.segment<3>(sx::theta);
      const dynamics::Payload w_true = model.payload_params(rpy, r.payload_mass_kg, r_p);
      const dynamics::Payload w_est = model.payload_params(rpy, r.mass_est_kg, r_p);
      if (k % 3 == 0) {
        // Random forces plus a roll/pitch PD (small-angle, world axes) that keeps the body up.
        const Vec3 tilt = rotation_from_rpy(Vec3(0.0, 0.0, x(5))) * Vec3(x(3), x(4), 0.0);
        const Vec3 tau_d = -300.0 * tilt - 60.0 * Vec3(x(9), x(10), 0.0);
        double sxx = 0.0, syy = 0.0;
        for (int leg = 0; leg < kNumLegs; ++leg) {
          sxx += rc(3 * leg) * rc(3 * leg);
          syy += rc(3 * leg + 1) * rc(3 * leg + 1);
        }
        for (int leg = 0; leg < kNumLegs; ++leg) {
          // τ_x = Σ r_y F_z, τ_y = −Σ r_x F_z.
          const double dfz = tau_d.x() * rc(3 * leg + 1) / syy - tau_d.y() * rc(3 * leg) / sxx;
          u.segment<3>(3 * leg) =
              Vec3(s.uniform(-5.0, 5.0), s.uniform(-5.0, 5.0), weight / 4 * s.uniform(0.95, 1.05) + dfz);
        }
      }
      std::copy(x.data(), x.data() + 12, r.x.begin() + 12 * k);
      std::copy(x.data(), x.data() + 12, r.x_ref.begin() + 12 * k);
      std::copy(u.data(), u.data() + 12, r.u_cmd.begin() + 12 * k);
      std::copy(u.data(), u.data() + 12, r.F_meas.begin() + 12 * k);
      std::copy(rc.data(), rc.data() + 12, r.r_c.begin() + 12 * k);
      std::copy(w_true.data(), w_true.data() + 4, r.w_true.begin() + 4 * k);
      std::copy(w_est.data(), w_est.data() + 4, r.w_est.begin() + 4 * k);
      for (int leg = 0; leg < kNumLegs; ++leg) r.contact[4 * k + leg] = r.stance[4 * k + leg] = 1;
      for (int j = 0; j < 10; ++j) x = dynamics::rk4_step(model, x, u, rc, w_true, 0.001);
    }
    w.append(r);
  }
  w.close();
}

}  // namespace pinnpc::pinn::test_util
