#include "pinn/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "dynamics/rk4.hpp"

namespace pinnpc::pinn {

namespace {

struct SqSums {
  double p = 0.0, th = 0.0, v = 0.0, w = 0.0;
  std::int64_t n = 0;
  void add(const State& pred, const State& truth) {
    p += (pred.segment<3>(sx::p) - truth.segment<3>(sx::p)).squaredNorm();
    th += wrap_angles(pred.segment<3>(sx::theta) - truth.segment<3>(sx::theta)).squaredNorm();
    v += (pred.segment<3>(sx::v) - truth.segment<3>(sx::v)).squaredNorm();
    w += (pred.segment<3>(sx::w) - truth.segment<3>(sx::w)).squaredNorm();
    ++n;
  }
  StateErrors rmse() const {
    if (n == 0) return {};
    const auto N = static_cast<double>(n);
    return {std::sqrt(p / N), std::sqrt(th / N), std::sqrt(v / N), std::sqrt(w / N), (p + th + v + w) / (12.0 * N)};
  }
};

template <int N>
Eigen::Matrix<double, N, 1> row(const std::vector<double>& v, std::size_t i) {
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v.data() + N * i);
}

// The force held over the intervals [s, s + k).
Input held_force(const InstanceRecord& r, const EvalSettings& st, std::size_t s) {
  const std::vector<double>& f = st.input == PairInput::commanded ? r.u_cmd : r.F_meas;
  if (st.hold == PairHold::start) return row<12>(f, s);
  Input u = Input::Zero();
  for (int j = 0; j < st.step_samples; ++j) u += row<12>(f, s + j);
  return u / st.step_samples;
}

// One RK4 step of the SRB `srb` with the payload entering as `payload` says: paper — the
// nominal body and ω = w; composite — the composite body of (w's m_p, r_p) and ω = 0. With
// B != nullptr, B = ∂x⁺/∂u.
State srb_step(const dynamics::SrbParams& srb, const dynamics::PayloadPhysics& payload, const dynamics::Payload& w,
               const Vec3& r_p, const State& x, const Input& u, const FootVecs& r_c, double T, Mat12* B) {
  const bool composite = payload.model == dynamics::PayloadModel::composite;
  const double m = std::max(0.0, w(0));
  const dynamics::SrbModel body(composite ? dynamics::composite_srb_params(srb, m, r_p, m * payload.inertia_per_kg) : srb,
                                "srb");
  const dynamics::Payload wb = composite ? dynamics::Payload::Zero() : w;
  if (B == nullptr) return dynamics::rk4_step(body, x, u, r_c, wb, T);
  dynamics::SrbJacobians J;
  const State xn = dynamics::rk4_step_jacobians(body, x, u, r_c, wb, T, J);
  *B = J.B;
  return xn;
}

bool overlaps_push(const InstanceRecord& r, std::size_t a, std::size_t b) {
  return std::any_of(r.pushes.begin(), r.pushes.end(), [&](const PushRecord& p) {
    return r.t[a] < p.time_s + p.duration_s && p.time_s < r.t[b];
  });
}

}  // namespace

void ForceResponseAccumulator::add(const Mat12& B, const Mat12& B_ref, const std::array<bool, kNumLegs>& stance) {
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!stance[leg]) continue;
    const auto dv = (B - B_ref).block<3, 3>(sx::v, 3 * leg), dw = (B - B_ref).block<3, 3>(sx::w, 3 * leg);
    dv_ += dv.squaredNorm();
    dw_ += dw.squaredNorm();
    rv_ += B_ref.block<3, 3>(sx::v, 3 * leg).squaredNorm();
    rw_ += B_ref.block<3, 3>(sx::w, 3 * leg).squaredNorm();
  }
  ++n_;
}

ForceResponseErrors ForceResponseAccumulator::result() const {
  ForceResponseErrors e;
  if (rv_ > 0.0) e.v_rows = std::sqrt(dv_ / rv_);
  if (rw_ > 0.0) e.w_rows = std::sqrt(dw_ / rw_);
  return e;
}

StepContext pair_context(const TrainingPairs& p, std::size_t i) {
  StepContext c;
  if (p.stance.size() >= kNumLegs * (i + 1))
    for (int leg = 0; leg < kNumLegs; ++leg) c.stance[leg] = p.stance[kNumLegs * i + leg] != 0.0;
  if (p.r_p.size() >= 3 * (i + 1)) c.r_p_B = Vec3(p.r_p[3 * i], p.r_p[3 * i + 1], p.r_p[3 * i + 2]);
  return c;
}

PairSelectionMetrics::PairSelectionMetrics(const TrainingPairs& pairs, const ModelFile& physics,
                                           const std::vector<double>& scale, int rollout_steps, int rollout_starts,
                                           int force_points)
    : pairs_(pairs), physics_(physics), scale_(scale), steps_(rollout_steps) {
  const std::size_t n = pairs.size();
  if (scale_.size() != static_cast<std::size_t>(kNumOutputs))
    throw InputError("pairs", "scale", "expected 12 values, got " + std::to_string(scale_.size()));
  if (pairs.x0.size() != 12 * n || pairs.xT.size() != 12 * n || pairs.u.size() != 12 * n ||
      pairs.r_c.size() != 12 * n || pairs.w.size() != 4 * n || pairs.instance.size() != n)
    throw InputError("pairs", "validation", "expected consistent pair arrays for the selection metrics");
  // Links: pair j + 1 continues pair j.
  std::vector<int> run(n, 1);  // consecutive pairs continuing from j, j included
  for (std::size_t j = n; j-- > 0;) {
    if (j + 1 < n && pairs.instance[j + 1] == pairs.instance[j] && pairs.T[j + 1] == pairs.T[j] &&
        std::equal(pairs.x0.begin() + 12 * (j + 1), pairs.x0.begin() + 12 * (j + 2), pairs.xT.begin() + 12 * j))
      run[j] = run[j + 1] + 1;
  }
  std::vector<std::size_t> all;
  for (std::size_t j = 0; j < n; ++j)
    if (run[j] >= steps_) all.push_back(j);
  const auto spaced = [](const std::vector<std::size_t>& from, int limit) {
    if (limit <= 0 || from.size() <= static_cast<std::size_t>(limit)) return from;
    std::vector<std::size_t> out;
    for (int i = 0; i < limit; ++i) out.push_back(from[from.size() * i / limit]);
    return out;
  };
  starts_ = spaced(all, rollout_starts);
  std::vector<std::size_t> every(n);
  for (std::size_t j = 0; j < n; ++j) every[j] = j;
  force_idx_ = spaced(every, force_points);
  for (std::size_t j : force_idx_) {
    const bool truth = pairs.w_true.size() == 4 * n && pairs.r_p_true.size() == 3 * n;
    const dynamics::Payload w = row<4>(truth ? pairs.w_true : pairs.w, j);
    const StepContext c = pair_context(pairs, j);
    const Vec3 r_p = truth ? Vec3(row<3>(pairs.r_p_true, j)) : c.r_p_B;
    Mat12 B;
    srb_step(physics.srb, physics.payload, w, r_p, row<12>(pairs.x0, j), row<12>(pairs.u, j), row<12>(pairs.r_c, j),
             pairs.T[j], &B);
    B_ref_.push_back(B);
  }
  srb_rollout_ = rollout_error(nullptr);
}

double PairSelectionMetrics::rollout_error(const PinnModel* model) const {
  if (starts_.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::optional<PinnWorkspace> ws;
  if (model) ws.emplace(*model);
  double sum = 0.0;
  std::int64_t count = 0;
  for (std::size_t j0 : starts_) {
    const dynamics::Payload w = row<4>(pairs_.w, j0);
    const StepContext c0 = pair_context(pairs_, j0);
    State x = row<12>(pairs_.x0, j0);
    for (int k = 0; k < steps_; ++k) {
      const std::size_t j = j0 + static_cast<std::size_t>(k);
      StepContext c = pair_context(pairs_, j);
      c.r_p_B = c0.r_p_B;
      const Input u = row<12>(pairs_.u, j);
      const FootVecs r_c = row<12>(pairs_.r_c, j);
      x = model ? model->predict(*ws, x, u, r_c, pairs_.T[j], w, c)
                : srb_step(physics_.srb, physics_.payload, w, c.r_p_B, x, u, r_c, pairs_.T[j], nullptr);
      State e = x - row<12>(pairs_.xT, j);
      e.segment<3>(sx::theta) = wrap_angles(e.segment<3>(sx::theta));
      for (int i = 0; i < kNumOutputs; ++i) sum += (e(i) / scale_[i]) * (e(i) / scale_[i]);
      ++count;
    }
  }
  return sum / static_cast<double>(count);
}

SelectionMetrics PairSelectionMetrics::evaluate(const PinnModel& model) const {
  SelectionMetrics m;
  m.rollout_ratio = rollout_error(&model) / srb_rollout_;
  PinnWorkspace ws(model);
  ForceResponseAccumulator acc;
  PinnJacobians J;
  for (std::size_t i = 0; i < force_idx_.size(); ++i) {
    const std::size_t j = force_idx_[i];
    const StepContext c = pair_context(pairs_, j);
    model.predict_jacobians(ws, row<12>(pairs_.x0, j), row<12>(pairs_.u, j), row<12>(pairs_.r_c, j), pairs_.T[j],
                            row<4>(pairs_.w, j), J, c);
    acc.add(J.B, B_ref_[i], c.stance);
  }
  m.force = acc.result();
  return m;
}

void EvalSettings::validate() const {
  if (step_samples < 1) throw InputError("", "step_samples", "expected an integer >= 1, got " + std::to_string(step_samples));
  if (rollout_steps < 1)
    throw InputError("", "rollout_steps", "expected an integer >= 1, got " + std::to_string(rollout_steps));
  if (stride < 1) throw InputError("", "stride", "expected an integer >= 1, got " + std::to_string(stride));
}

namespace {

// The five predictors of evaluate_predictors (kPredictorNames' order) over one step of T.
class Predictors {
 public:
  Predictors(const PinnModel& pinn, const PinnModel& data_only, const dynamics::SrbParams& srb,
             const dynamics::PayloadPhysics& payload, double T)
      : pinn_(pinn), data_only_(data_only), srb_(srb), payload_(payload), T_(T), ws_pinn_(pinn), ws_data_(data_only) {}

  // The instance's payload CoMs: identified (r̂_p) and true.
  void set_payload_coms(const Vec3& r_p_est, const Vec3& r_p_true) {
    r_p_est_ = r_p_est;
    r_p_true_ = r_p_true;
  }

  // x⁺ of predictor i from x over one step (B != nullptr: and ∂x⁺/∂u).
  State step(int i, const State& x, const Input& u, const FootVecs& r_c, const dynamics::Payload& w_est,
             const dynamics::Payload& w_true, const StepContext& ctx, Mat12* B) {
    PinnJacobians J;
    switch (i) {
      case 0:
        if (!B) return pinn_.predict(ws_pinn_, x, u, r_c, T_, w_est, ctx);
        {
          const State xn = pinn_.predict_jacobians(ws_pinn_, x, u, r_c, T_, w_est, J, ctx);
          *B = J.B;
          return xn;
        }
      case 1:
        if (!B) return data_only_.predict(ws_data_, x, u, r_c, T_, w_est, ctx);
        {
          const State xn = data_only_.predict_jacobians(ws_data_, x, u, r_c, T_, w_est, J, ctx);
          *B = J.B;
          return xn;
        }
      case 2: return srb_step(srb_, {}, dynamics::Payload::Zero(), Vec3::Zero(), x, u, r_c, T_, B);
      case 3: return srb_step(srb_, payload_, w_est, r_p_est_, x, u, r_c, T_, B);
      default: return srb_step(srb_, payload_, w_true, r_p_true_, x, u, r_c, T_, B);
    }
  }

 private:
  const PinnModel& pinn_;
  const PinnModel& data_only_;
  const dynamics::SrbParams& srb_;
  const dynamics::PayloadPhysics& payload_;
  const double T_;
  PinnWorkspace ws_pinn_, ws_data_;
  Vec3 r_p_est_ = Vec3::Zero(), r_p_true_ = Vec3::Zero();
};

// The squared errors of every predictor: one step, the rollout (and per rollout step), B.
struct ErrorSums {
  std::array<SqSums, kNumPredictors> one, roll;
  std::array<std::vector<SqSums>, kNumPredictors> by_step;
  std::array<ForceResponseAccumulator, kNumPredictors> force;

  explicit ErrorSums(int rollout_steps) {
    for (auto& v : by_step) v.assign(rollout_steps, SqSums{});
  }

  EvalResult result(double T, int R) const {
    EvalResult res;
    res.T_s = T;
    res.one_step_count = one[0].n;
    res.rollout_count = roll[0].n / R;
    for (int i = 0; i < kNumPredictors; ++i) {
      res.one_step[i] = one[i].rmse();
      res.rollout[i] = roll[i].rmse();
      for (int j = 0; j < R; ++j) res.rollout_by_step[i].push_back(by_step[i][j].rmse());
      res.force_response[i] = force[i].result();
    }
    return res;
  }
};

// Adds the one-step, force-response and rollout errors of every start of instance r (every
// st.stride samples, windows clear of pushes unless asked otherwise).
void add_instance(const InstanceRecord& r, const EvalSettings& st, Predictors& predictors, ErrorSums& sums) {
  const int k = st.step_samples, R = st.rollout_steps;
  const std::size_t n = r.samples();
  predictors.set_payload_coms(r.offset_est_m, r.payload_com_offset_m);
  const auto context = [&](std::size_t q) {
    StepContext c;
    for (int leg = 0; leg < kNumLegs; ++leg) c.stance[leg] = r.stance[kNumLegs * q + leg] != 0;
    c.r_p_B = r.offset_est_m;
    return c;
  };
  for (std::size_t s = 0; s + k < n; s += st.stride) {
    if (st.exclude_pushes && overlaps_push(r, s, s + k)) continue;
    const State x0 = row<12>(r.x, s), x1 = row<12>(r.x, s + k);
    const Input u = held_force(r, st, s);
    const FootVecs r_c = row<12>(r.r_c, s);
    const dynamics::Payload w_est = row<4>(r.w_est, s), w_true = row<4>(r.w_true, s);
    const StepContext c0 = context(s);
    std::array<Mat12, kNumPredictors> B;
    for (int i = 0; i < kNumPredictors; ++i) sums.one[i].add(predictors.step(i, x0, u, r_c, w_est, w_true, c0, &B[i]), x1);
    for (int i = 0; i < kNumPredictors; ++i) sums.force[i].add(B[i], B[kNumPredictors - 1], c0.stance);

    const std::size_t end = s + static_cast<std::size_t>(k) * R;
    if (end >= n || (st.exclude_pushes && overlaps_push(r, s, end))) continue;
    for (int i = 0; i < kNumPredictors; ++i) {
      State x = x0;
      for (int j = 0; j < R; ++j) {
        const std::size_t q = s + static_cast<std::size_t>(j) * k;
        x = predictors.step(i, x, held_force(r, st, q), row<12>(r.r_c, q), w_est, w_true, context(q), nullptr);
        const State truth = row<12>(r.x, q + k);
        sums.roll[i].add(x, truth);
        sums.by_step[i][j].add(x, truth);
      }
    }
  }
}

}  // namespace

EvalResult evaluate_predictors(const DatasetReader& reader, const std::vector<std::int64_t>& instances,
                               const PinnModel& pinn, const PinnModel& data_only, const dynamics::SrbParams& srb,
                               const EvalSettings& st, const dynamics::PayloadPhysics& payload) {
  st.validate();
  payload.validate(reader.path() + ": payload");
  srb.validate(reader.path() + ": srb");
  const double T = st.step_samples / reader.header().sample_rate_hz;
  Predictors predictors(pinn, data_only, srb, payload, T);
  ErrorSums sums(st.rollout_steps);
  for (std::int64_t index : instances) add_instance(reader.read_index(index), st, predictors, sums);
  if (sums.one[0].n == 0)
    throw InputError(reader.path(), "", "expected prediction windows clear of pushes in the evaluated instances, got none");
  return sums.result(T, st.rollout_steps);
}

PairResidual pair_model_residual(const TrainingPairs& p, const dynamics::SrbModel& model,
                                 const dynamics::PayloadPhysics& payload) {
  PairResidual r;
  r.pairs = p.size();
  const bool composite = payload.model == dynamics::PayloadModel::composite;
  if (composite && p.r_p.size() != 3 * p.size())
    throw InputError("pairs", "r_p", "expected the payload CoM of every pair for the composite model, got " +
                                         std::to_string(p.r_p.size()) + " values");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const State x0 = Eigen::Map<const State>(&p.x0[12 * i]);
    const State xT = Eigen::Map<const State>(&p.xT[12 * i]);
    const Input u = Eigen::Map<const Input>(&p.u[12 * i]);
    const FootVecs r_c = Eigen::Map<const FootVecs>(&p.r_c[12 * i]);
    State xp;
    if (composite) {
      const double m_p = std::max(0.0, p.w[4 * i]);
      const dynamics::SrbModel body(dynamics::composite_srb_params(model.params(), m_p, Eigen::Map<const Vec3>(&p.r_p[3 * i]),
                                                                   m_p * payload.inertia_per_kg));
      xp = dynamics::rk4_step(body, x0, u, r_c, dynamics::Payload::Zero(), p.T[i]);
    } else {
      xp = dynamics::rk4_step(model, x0, u, r_c, Eigen::Map<const Vec4>(&p.w[4 * i]), p.T[i]);
    }
    for (int b = 0; b < 4; ++b) {
      r.rms_error[b] += (xp - xT).segment<3>(3 * b).squaredNorm();
      r.rms_change[b] += (xT - x0).segment<3>(3 * b).squaredNorm();
    }
  }
  if (r.pairs > 0) {
    r.rms_error = (r.rms_error / static_cast<double>(r.pairs)).cwiseSqrt();
    r.rms_change = (r.rms_change / static_cast<double>(r.pairs)).cwiseSqrt();
  }
  return r;
}


}  // namespace pinnpc::pinn
