#include <algorithm>

#include "pinn/trainer_internal.hpp"

namespace pinnpc::pinn::training {

std::int64_t lbfgs_phase(const TrainInputs& in, ti::PinnNet& net, Selector& selector) {
  const TrainerSettings& settings = in.settings;
  const double lambda = in.lambda;
  std::int64_t lbfgs_done = 0;
  auto idx = torch::randperm(in.n, torch::TensorOptions().dtype(torch::kLong));
  if (settings.lbfgs_max_pairs > 0 && settings.lbfgs_max_pairs < in.n) idx = idx.index({Slice(0, settings.lbfgs_max_pairs)});
  const auto phi_l = in.phi.index_select(0, idx);
  const auto delta_l = in.delta.index_select(0, idx);
  const auto srb_delta_l = rows_of(in.srb_delta, idx);
  const std::int64_t nl = phi_l.size(0);
  const CollocationPoints pc = collocation_points(in, phi_l, idx);
  const std::int64_t ncl = pc.n;
  if (settings.adam_epochs > 0) restore_params(net, selector.best());
  torch::optim::LBFGS lbfgs(net->parameters(), torch::optim::LBFGSOptions(1.0)
                                                   .max_iter(settings.lbfgs_round)
                                                   .history_size(settings.lbfgs_history)
                                                   .tolerance_grad(1e-12)
                                                   .tolerance_change(1e-15)
                                                   .line_search_fn("strong_wolfe"));
  double last_d = 0.0, last_p = 0.0;
  auto closure = [&]() -> torch::Tensor {
    lbfgs.zero_grad();
    constexpr std::int64_t kChunk = 16384;
    double d = 0.0, p = 0.0;
    for (std::int64_t i = 0; i < nl; i += kChunk) {
      const auto s = Slice(i, std::min(i + kChunk, nl));
      const auto ld =
          data_sq_sum(net, phi_l.index({s}), delta_l.index({s}), in.sc, rows_of(srb_delta_l, s)) / double(12 * nl);
      ld.backward();
      d += ld.item<double>();
    }
    for (std::int64_t i = 0; i < ncl; i += kChunk) {
      const auto s = Slice(i, std::min(i + kChunk, ncl));
      const auto rows = torch::arange(i, std::min(i + kChunk, ncl), torch::TensorOptions().dtype(torch::kLong));
      auto lp = physics_sq_sum(net, in.physics, pc.phi.index({s}), select(pc.bodies, rows), in.sc, rows_of(pc.srb, s)) /
                double(12 * ncl);
      if (lambda > 0.0) {
        (lambda * lp).backward();
      } else {
        lp = lp.detach();
      }
      p += lp.item<double>();
    }
    last_d = d;
    last_p = p;
    return torch::tensor(d + lambda * p, torch::TensorOptions().dtype(torch::kDouble));
  };
  const int rounds = (settings.lbfgs_iterations + settings.lbfgs_round - 1) / settings.lbfgs_round;
  for (int r = 0; r < rounds; ++r) {
    const int iters = std::min(settings.lbfgs_round, settings.lbfgs_iterations - r * settings.lbfgs_round);
    static_cast<torch::optim::LBFGSOptions&>(lbfgs.param_groups()[0].options()).max_iter(iters).max_eval(iters * 5 / 4 + 1);
    const std::int64_t before = lbfgs_done;
    lbfgs.step(closure);
    for (const auto& kv : lbfgs.state())
      lbfgs_done = static_cast<const torch::optim::LBFGSParamState&>(*kv.second).n_iter();
    closure();  // losses at the weights the round ended with
    HistoryRow row;
    row.phase = 1;
    row.train_data = last_d;
    row.train_physics = last_p;
    const bool stalled = lbfgs_done == before;
    selector.record(row, true, true);
    if (stalled) break;  // converged to the tolerances: further rounds would not move
  }
  return lbfgs_done;
}

}  // namespace pinnpc::pinn::training
