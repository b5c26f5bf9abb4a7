// pinnpc identify — the payload identification phase of a scenario alone (docs/ident.md):
// metrics.json (the identification block) and identification.csv (estimate vs truth).
#include <cstdio>

#include "apps/commands.hpp"
#include "common/file_util.hpp"
#include "experiments/scenario/identify.hpp"
#include "experiments/scenario/scenario.hpp"

namespace pinnpc::cli {

void add_identify_commands(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "identify", "Run the payload identification phase of a scenario; write metrics.json and identification.csv to --out");
  auto scenario = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  sub->add_option("--scenario", *scenario, "scenario file (see docs/scenarios.md)")->required();
  sub->add_option("--out", *out, "output directory")->required();
  set_command(sub, [=] {
    const experiments::Scenario sc = experiments::load_scenario(*scenario);
    OutputCheck()
        .input("--scenario", *scenario)
        .input("robot", sc.robot)
        .dir("--out", *out, {"metrics.json", "identification.csv"})
        .check();
    experiments::IdentifyOptions o;
    o.out_dir = *out;
    const experiments::IdentifyResult r = experiments::run_identification(sc, o);
    const nlohmann::json& id = r.metrics["identification"];
    const nlohmann::json& off = id["offset_est_m"];
    std::printf("identify: %s: mass %.3f kg (true %.3f), offset (%.4f, %.4f) m, converged %s, %.2f s simulated\n",
                sc.file.c_str(), id["mass_est_kg"].get<double>(), id["mass_true_kg"].get<double>(),
                off[0].get<double>(), off[1].get<double>(),
                id["converged_s"].is_null() ? "no" : (std::to_string(id["converged_s"].get<double>()) + " s").c_str(),
                r.sim_time);
    std::printf("identify: wrote %s/metrics.json and %s/identification.csv\n", out->c_str(), out->c_str());
    return 0;
  });
}

}  // namespace pinnpc::cli
