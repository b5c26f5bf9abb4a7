#include "pinn/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "dynamics/rk4.hpp"

namespace pinnpc::pinn {

namespace {

struct SqSums {
  double p = 0.0, th = 0.0, v = 0.0;
  std::int64_t n = 0;
  void add(const State& pred, const State& truth) {
    p += (pred.segment<3>(sx::p) - truth.segment<3>(sx::p)).squaredNorm();
    th += wrap_angles(pred.segment<3>(sx::theta) - truth.segment<3>(sx::theta)).squaredNorm();
    v += (pred.segment<3>(sx::v) - truth.segment<3>(sx::v)).squaredNorm();
    ++n;
  }
  StateErrors rmse() const {
    if (n == 0) return {};
    return {std::sqrt(p / n), std::sqrt(th / n), std::sqrt(v / n)};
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

bool overlaps_push(const InstanceRecord& r, std::size_t a, std::size_t b) {
  return std::any_of(r.pushes.begin(), r.pushes.end(), [&](const PushRecord& p) {
    return r.t[a] < p.time_s + p.duration_s && p.time_s < r.t[b];
  });
}

}  // namespace

void EvalSettings::validate() const {
  if (step_samples < 1) throw InputError("", "step_samples", "expected an integer >= 1, got " + std::to_string(step_samples));
  if (rollout_steps < 1)
    throw InputError("", "rollout_steps", "expected an integer >= 1, got " + std::to_string(rollout_steps));
  if (stride < 1) throw InputError("", "stride", "expected an integer >= 1, got " + std::to_string(stride));
}

EvalResult evaluate_predictors(const DatasetReader& reader, const std::vector<std::int64_t>& instances,
                               const PinnModel& pinn, const PinnModel& data_only, const dynamics::SrbParams& srb,
                               const EvalSettings& st, const dynamics::PayloadPhysics& payload) {
  st.validate();
  payload.validate(reader.path() + ": payload");
  const bool composite = payload.model == dynamics::PayloadModel::composite;
  const dynamics::SrbModel model(srb, reader.path() + ": srb");
  // The composite bodies of the instance being evaluated (identified and true payload).
  std::optional<dynamics::SrbModel> body_est, body_true;
  const double T = st.step_samples / reader.header().sample_rate_hz;
  const int k = st.step_samples, R = st.rollout_steps;
  PinnWorkspace ws_pinn(pinn), ws_data(data_only);

  std::array<SqSums, kNumPredictors> one, roll;
  std::array<std::vector<SqSums>, kNumPredictors> by_step;
  for (auto& v : by_step) v.assign(R, SqSums{});

  // x⁺ of predictor i from x over one step.
  auto step = [&](int i, const State& x, const Input& u, const FootVecs& r_c, const dynamics::Payload& w_est,
                  const dynamics::Payload& w_true) -> State {
    switch (i) {
      case 0: return pinn.predict(ws_pinn, x, u, r_c, T, w_est);
      case 1: return data_only.predict(ws_data, x, u, r_c, T, w_est);
      case 2: return dynamics::rk4_step(model, x, u, r_c, dynamics::Payload::Zero(), T);
      case 3:
        return composite ? dynamics::rk4_step(*body_est, x, u, r_c, dynamics::Payload::Zero(), T)
                         : dynamics::rk4_step(model, x, u, r_c, w_est, T);
      default:
        return composite ? dynamics::rk4_step(*body_true, x, u, r_c, dynamics::Payload::Zero(), T)
                         : dynamics::rk4_step(model, x, u, r_c, w_true, T);
    }
  };

  for (std::int64_t index : instances) {
    const InstanceRecord r = reader.read_index(index);
    const std::size_t n = r.samples();
    if (composite) {
      const auto body = [&](double m_p, const Vec3& r_p) {
        return dynamics::SrbModel(
            dynamics::composite_srb_params(srb, std::max(0.0, m_p), r_p, std::max(0.0, m_p) * payload.inertia_per_kg),
            reader.path() + ": composite body");
      };
      body_est.emplace(body(r.mass_est_kg, r.offset_est_m));
      body_true.emplace(body(r.payload_mass_kg, r.payload_com_offset_m));
    }
    for (std::size_t s = 0; s + k < n; s += st.stride) {
      if (st.exclude_pushes && overlaps_push(r, s, s + k)) continue;
      const State x0 = row<12>(r.x, s), x1 = row<12>(r.x, s + k);
      const Input u = held_force(r, st, s);
      const FootVecs r_c = row<12>(r.r_c, s);
      const dynamics::Payload w_est = row<4>(r.w_est, s), w_true = row<4>(r.w_true, s);
      for (int i = 0; i < kNumPredictors; ++i) one[i].add(step(i, x0, u, r_c, w_est, w_true), x1);

      const std::size_t end = s + static_cast<std::size_t>(k) * R;
      if (end >= n || (st.exclude_pushes && overlaps_push(r, s, end))) continue;
      for (int i = 0; i < kNumPredictors; ++i) {
        State x = x0;
        for (int j = 0; j < R; ++j) {
          const std::size_t q = s + static_cast<std::size_t>(j) * k;
          x = step(i, x, held_force(r, st, q), row<12>(r.r_c, q), w_est, w_true);
          const State truth = row<12>(r.x, q + k);
          roll[i].add(x, truth);
          by_step[i][j].add(x, truth);
        }
      }
    }
  }
  if (one[0].n == 0)
    throw InputError(reader.path(), "", "expected prediction windows clear of pushes in the evaluated instances, got none");

  EvalResult res;
  res.T_s = T;
  res.one_step_count = one[0].n;
  res.rollout_count = roll[0].n / R;
  for (int i = 0; i < kNumPredictors; ++i) {
    res.one_step[i] = one[i].rmse();
    res.rollout[i] = roll[i].rmse();
    for (int j = 0; j < R; ++j) res.rollout_by_step[i].push_back(by_step[i][j].rmse());
  }
  return res;
}

}  // namespace pinnpc::pinn
