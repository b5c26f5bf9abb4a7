#include "experiments/datagen/check.hpp"

#include <filesystem>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "dynamics/srb_model.hpp"
#include "pinn/dataset.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;

nlohmann::json check_dataset(const std::string& dataset, const std::string& out_dir, const std::vector<int>& windows,
                             bool gyroscopic, const std::string& robot_mjcf, const dynamics::PayloadPhysics& payload) {
  payload.validate("payload");
  OutputCheck().input("dataset", dataset).input("--robot", robot_mjcf).dir("--out", out_dir, {"metrics.json"}).check();
  const pinn::DatasetReader rd(dataset);
  const std::string robot = robot_mjcf.empty() ? rd.header().robot : robot_mjcf;
  if (!fs::exists(robot))
    throw InputError(dataset, "robot", "expected the robot model '" + robot + "' to exist (run from the repo root or pass --robot)");
  const sim::Simulator simulator(robot);
  dynamics::SrbParams params = dynamics::srb_params_from_robot(simulator.description());
  params.gyroscopic = gyroscopic;
  const dynamics::SrbModel model(params, robot);
  std::vector<std::int64_t> all;
  for (const pinn::InstanceSummary& s : rd.summaries()) all.push_back(s.index);
  const auto blocks = [](const Vec4& v) {
    return nlohmann::json{{"p_m", v[0]}, {"theta_rad", v[1]}, {"v_mps", v[2]}, {"omega_radps", v[3]}};
  };
  nlohmann::json results = nlohmann::json::array();
  for (int k : windows) {
    for (const pinn::PairInput input : {pinn::PairInput::commanded, pinn::PairInput::measured}) {
      for (const pinn::PairHold hold : {pinn::PairHold::mean, pinn::PairHold::start}) {
        pinn::PairSettings ps;
        ps.window_samples = {k};
        ps.input = input;
        ps.hold = hold;
        ps.validate();
        const pinn::PairResidual r = pinn::pair_model_residual(pinn::read_pairs(rd, all, ps), model, payload);
        results.push_back({{"T_s", k / rd.header().sample_rate_hz},
                           {"input", pinn::to_string(input)},
                           {"hold", pinn::to_string(hold)},
                           {"pairs", r.pairs},
                           {"rms_error", blocks(r.rms_error)},
                           {"rms_change", blocks(r.rms_change)}});
      }
    }
  }
  nlohmann::json j;
  j["dataset"] = dataset;
  j["instances"] = rd.size();
  j["model"] = gyroscopic ? "srb_rk4_gyroscopic" : "srb_rk4";
  j["payload_model"] = dynamics::to_string(payload.model);
  j["exclude_pushes"] = pinn::PairSettings{}.exclude_pushes;
  j["results"] = results;
  ensure_dir(out_dir);
  write_file_atomic(fs::path(out_dir) / "metrics.json", j.dump(2) + "\n");
  return j;
}

}  // namespace pinnpc::experiments
