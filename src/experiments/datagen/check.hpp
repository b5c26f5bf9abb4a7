#pragma once
// `pinnpc data check`: how well the SRB model explains a dataset's training pairs (docs/data.md);
// the residual itself is pinn::pair_model_residual (src/pinn/evaluation.hpp).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dynamics/srb_params.hpp"
#include "pinn/evaluation.hpp"

namespace pinnpc::experiments {

// `pinnpc data check`: the SRB model's residual on the pairs of every instance of `dataset`
// for each input source (commanded, measured), hold (mean, start) and window length; writes
// OUT/metrics.json. `robot_mjcf` gives the nominal robot parameters (empty: the dataset's
// robot, resolved from the working directory); `payload` how the identified payload enters
// the model (paper: ω̂; composite: the composite body of m̂_p and r̂_p). Throws InputError
// for bad input.
nlohmann::json check_dataset(const std::string& dataset, const std::string& out_dir, const std::vector<int>& windows,
                             bool gyroscopic, const std::string& robot_mjcf = "",
                             const dynamics::PayloadPhysics& payload = {});

}  // namespace pinnpc::experiments
