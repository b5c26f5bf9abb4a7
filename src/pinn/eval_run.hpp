#pragma once
// A model's evaluation (`pinnpc eval-model`, docs/outputs.md): the one-step and open-loop
// rollout errors of the PINN, its data-only network and the SRB models on instances of the
// model's dataset split, written as DIR/metrics.json, summary.csv and rollout_steps.csv.
// Library pinnpc_trainer, without torch.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pinn/evaluation.hpp"
#include "pinn/pinn_model.hpp"

namespace pinnpc::pinn {

struct ModelEvalOptions {
  std::string model;               // the PINN's model file (the one loaded)
  std::string baseline;            // the data-only model file (must exist)
  std::string data;                // the dataset (.h5)
  std::string out;                 // the output directory (created; checked by the caller)
  std::string instances = "test";  // which instances of the model's split: test | validation | train | all
  double step = 0.03;              // s, the prediction step: a multiple of the sample period, ≤ the model's t_max
  int rollout_steps = 10;          // steps of the open-loop rollout
  int stride = 1;                  // samples between successive starts
  // kg, [min, max]: only the chosen instances whose payload (the simulator's truth) lies in it
  // (out-of-range evaluation); the default takes every payload.
  std::array<double, 2> payload_mass_kg{0.0, std::numeric_limits<double>::infinity()};
};

struct ModelEvalReport {
  EvalResult result;
  std::vector<std::int64_t> instances;  // the dataset instances evaluated
  std::string rollout_key;              // "rollout<N>", the rollout's key and metric name
  bool non_finite = false;              // some error was not finite: null in metrics.json, empty in the CSVs
};

// Evaluates `pinn` (loaded from o.model) as above and writes the three files atomically.
// Throws InputError for a missing baseline, an unknown or empty instance set, or a step that
// is not a multiple of the sample period or exceeds the model's t_max.
ModelEvalReport evaluate_model(const PinnModel& pinn, const ModelEvalOptions& o);

}  // namespace pinnpc::pinn
