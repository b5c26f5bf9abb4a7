#include <algorithm>
#include <cmath>

#include "pinn/trainer_internal.hpp"

namespace pinnpc::pinn::training {

void adam_phase(const TrainInputs& in, ti::PinnNet& net, Selector& selector) {
  const TrainerSettings& settings = in.settings;
  const double lambda = in.lambda;
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(settings.adam_lr));
  const std::int64_t B = settings.batch_size;
  for (int e = 0; e < settings.adam_epochs; ++e) {
    const double frac = settings.adam_epochs > 1 ? double(e) / (settings.adam_epochs - 1) : 0.0;
    const double lr = settings.adam_lr * std::pow(settings.adam_lr_final / settings.adam_lr, frac);
    static_cast<torch::optim::AdamOptions&>(adam.param_groups()[0].options()).lr(lr);
    const auto perm = torch::randperm(in.n, torch::TensorOptions().dtype(torch::kLong));
    double sum_d = 0.0, sum_p = 0.0;
    std::int64_t n_d = 0, n_p = 0;
    for (std::int64_t i = 0; i < in.n; i += B) {
      const auto idx = perm.index({Slice(i, std::min(i + B, in.n))});
      const auto phi_b = in.phi.index_select(0, idx);
      const std::int64_t nb = idx.size(0);
      const CollocationPoints pc = collocation_points(in, phi_b, idx);
      const std::int64_t nc = pc.n;
      adam.zero_grad();
      const auto ld =
          data_sq_sum(net, phi_b, in.delta.index_select(0, idx), in.sc, rows_of(in.srb_delta, idx)) / double(12 * nb);
      torch::Tensor lp;
      if (lambda > 0.0) {
        lp = physics_sq_sum(net, in.physics, pc.phi, pc.bodies, in.sc, pc.srb) / double(12 * nc);
        (ld + lambda * lp).backward();
      } else {
        ld.backward();
        torch::NoGradGuard ng;
        lp = physics_sq_sum(net, in.physics, pc.phi, pc.bodies, in.sc, pc.srb) / double(12 * nc);
      }
      adam.step();
      sum_d += ld.item<double>() * nb;
      sum_p += lp.item<double>() * nc;
      n_d += nb;
      n_p += nc;
    }
    HistoryRow row;
    row.phase = 0;
    row.lr = lr;
    row.train_data = sum_d / n_d;
    row.train_physics = sum_p / n_p;
    selector.record(row, e + 1 == settings.adam_epochs,
                    (e + 1) % settings.selection_every == 0 || e + 1 == settings.adam_epochs);
  }
}

}  // namespace pinnpc::pinn::training
