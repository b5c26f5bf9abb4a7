// `pinnpc adopt` stages 3-5: the trotting payload bound, the dataset and its labels, the PINN.
#include <algorithm>
#include <cmath>
#include <future>
#include <sstream>
#include <stdexcept>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/text.hpp"
#include "experiments/adopt/stages.hpp"
#include "experiments/scenario/controller_registry.hpp"
#include "experiments/campaigns/runs.hpp"
#include "experiments/campaigns/process.hpp"
#include "pinn/dataset.hpp"
#include "sim/robot_map.hpp"

namespace pinnpc::experiments::adoption {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const Variant& variant_named(const std::string& name) {
  for (const Variant& v : variants())
    if (v.name == name) return v;
  throw std::logic_error("adopt: no variant " + name);
}

// The payloads the bound stage tries: multiples of the robot's mass up to `cap`, and `cap`.
std::vector<double> bound_payloads(double robot_mass, double cap) {
  std::vector<double> p;
  for (double f : {0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0})
    if (f * robot_mass < cap - 1e-9) p.push_back(std::round(f * robot_mass * 1e3) / 1e3);
  p.push_back(std::round(cap * 1e3) / 1e3);
  return p;
}

// The standing bound of the survey (kg), or the robot's scenario bound when the survey has none.
double standing_cap(const Context& ctx) {
  double cap = ctx.robot.payload_mass_max;
  const fs::path survey = ctx.out / "survey.json";
  if (fs::exists(survey)) {
    const json s = read_json_file(survey);
    if (s.contains("payload_stand_max_kg") && s["payload_stand_max_kg"].is_number())
      cap = std::min(cap, s["payload_stand_max_kg"].get<double>());
  }
  return cap;
}

void run_child(const std::string& what, const std::vector<std::string>& cmd, const fs::path& product,
               const fs::path& log) {
  if (fs::exists(product)) return;
  const ProcessResult r = run_process(cmd, log);
  if (!r.ok() || !fs::exists(product))
    throw std::runtime_error("adopt: " + what + " failed (exit code " + std::to_string(r.exit_code) + "): " +
                             last_line(log) + " (log: " + log.string() + ")");
}

// The data recipe of configs/datagen/trot.yaml on this robot, every dimensional value scaled
// as the controllers' are (docs/robots.md): payloads [0.1, 0.8] × the trotting bound, offsets
// × h / 0.38, heights ± 0.02 × h / 0.38 around standing, pushes and the dither × m / 50.
std::string datagen_yaml(const Context& ctx, double trot_max) {
  const double h = ctx.robot.stand_height, km = ctx.robot.mass_total / 50.0, kl = h / 0.38;
  const double lo = std::max(0.0, 0.1 * trot_max), hi = std::max(lo + 1e-3, 0.8 * trot_max);
  std::ostringstream y;
  y << "# written by pinnpc adopt (docs/adopt.md): configs/datagen/trot.yaml's recipe scaled to the robot\n"
    << "robot: '" << ctx.mjcf << "'\n"
    << "seed: 1\n"
    << "instances: " << (ctx.options.quick ? 24 : 100) << "\n"
    << "duration: " << (ctx.options.quick ? 5.0 : 10.0) << "\n"
    << "sample_rate: 100.0\n"
    << "payload: {mass: [" << format_general(lo, 10) << ", " << format_general(hi, 10) << "], com_offset_xy: [" << format_general(-0.05 * kl, 10) << ", "
    << format_general(0.05 * kl, 10) << "], com_offset_z: 0.0}\n"
    << "identification: {method: opi, max_time: 3.0}\n"
    << "controller: {name: " << controller_name(ControllerId::cmpc) << ", mass_model: estimate, defaults: tuned}\n"
    << "gait: {type: trot, period: 0.4, duty: 0.5}\n"
    << "excitation:\n"
    << "  yaw: [-3.141592653589793, 3.141592653589793]\n"
    << "  speed: [0.0, 0.3]\n"
    << "  speed_interval: [2.0, 4.0]\n"
    << "  height: [" << format_general(h - 0.02 * kl, 10) << ", " << format_general(h + 0.02 * kl, 10) << "]\n"
    << "  pitch: [-0.10, 0.0]\n"
    << "  pushes: 2\n"
    << "  push_force: [" << format_general(40.0 * km, 10) << ", " << format_general(120.0 * km, 10) << "]\n"
    << "  push_duration: [0.1, 0.2]\n"
    << "  push_margin: 1.0\n"
    << "  force_dither: {amplitude: " << format_general(40.0 * km, 10) << ", bandwidth: 10.0}\n"
    << "replacement: {max_attempts: 10}\n"
    << "fall: {height_fraction: 0.5, tilt: 0.8}\n";
  return y.str();
}

// configs/pinn/trot.yaml's recipe with the robot's payload box (quick: 60 epochs).
// The PINN candidates: configs/pinn/trot.yaml's recipe (the network sees the feet's forces
// beside the state) and the same without force inputs (its force response is the rigid body's
// by construction, docs/pinn.md "No force inputs"). Which one a robot gets is decided in closed
// loop on the tuning cases (stage_train).
struct Candidate {
  const char* name;        // file stem under DIR/data
  bool force_inputs;
};
constexpr Candidate kCandidates[] = {{"model", true}, {"model-noforce", false}};

std::string train_yaml(const Context& ctx, const Candidate& cand) {
  const Vec3 b = ctx.robot.payload_box;
  std::ostringstream y;
  y << "# written by pinnpc adopt (docs/adopt.md): configs/pinn/trot.yaml's recipe with the robot's payload box"
    << (cand.force_inputs ? "" : ", without force inputs") << "\n"
    << "network: {hidden_layers: 4, hidden_width: 96, activation: relu, form: residual, inputs: {contact: false"
    << (cand.force_inputs ? "" : ", forces: false") << "}}\n"
    << "selection: {criterion: combined, every: 5, rollout_steps: 10, rollout_starts: 500, force_points: 500}\n"
    << "loss: {physics_weight: 0.0, collocation_fraction: 0.25, t_max: 0.03, collocation_jitter_forces: 0.1}\n"
    << "adam: {epochs: " << (ctx.options.quick ? 60 : 400) << ", lr: 1.0e-3, lr_final: 1.0e-4, batch_size: 512}\n"
    << "lbfgs: {iterations: 40, round: 20, history: 50}\n"
    << "data:\n  windows: [3]\n  stride: 3\n  input: commanded\n  hold: mean\n  exclude_pushes: true\n"
    << "  split: {validation: 0.1, test: 0.1, seed: 1}\n"
    << "physics: {gyroscopic: false, com_offset: true, payload_model: composite, payload_box: [" << format_general(b.x(), 10) << ", "
    << format_general(b.y(), 10) << ", " << format_general(b.z(), 10) << "]}\n"
    << "baseline: false\nseed: 1\nthreads: 1\nlog_every: 50\n";
  return y.str();
}

// The dataset's payload labels against the truth. Refused when the mean error exceeds 2 % of
// the mean payload or one instance's error exceeds 5 % of its payload + 1 % of the robot's mass
// (OPI's accuracy without noise is ≤ 2 % per instance, docs/ident.md).
json label_check(const std::string& dataset, double robot_mass) {
  const pinn::DatasetReader rd(dataset);
  double sum_err = 0.0, sum_mass = 0.0, max_abs = 0.0, max_off = 0.0;
  int bad = 0;
  for (const pinn::InstanceSummary& s : rd.summaries()) {
    const double e = s.mass_est_kg - s.payload_mass_kg;
    sum_err += e;
    sum_mass += s.payload_mass_kg;
    max_abs = std::max(max_abs, std::abs(e));
    max_off = std::max(max_off, (s.offset_est_m - s.payload_com_offset_m).head<2>().norm());
    if (std::abs(e) > 0.05 * s.payload_mass_kg + 0.01 * robot_mass) ++bad;
  }
  const double n = static_cast<double>(rd.size());
  const double mean_err = sum_err / n, mean_mass = sum_mass / n;
  const bool biased = std::abs(mean_err) > 0.02 * mean_mass + 1e-3 || bad > 0;
  return {{"instances", rd.size()},        {"mean_payload_kg", mean_mass}, {"mean_error_kg", mean_err},
          {"max_abs_error_kg", max_abs},   {"instances_out_of_bound", bad}, {"max_offset_error_m", max_off},
          {"mean_error_bound_kg", 0.02 * mean_mass}, {"refused", biased}};
}

}  // namespace

void stage_bound(Context& ctx) {
  const fs::path result = ctx.out / "bound.json";
  if (fs::exists(result)) return;
  const double cap = standing_cap(ctx);
  const std::vector<double> payloads = bound_payloads(ctx.robot.mass_total, cap);
  ctx.stage(3, "OPI + cMPC trotting 0.3 m/s with " + std::to_string(payloads.size()) + " payloads up to " +
                   format_general(cap, 4) + " kg");
  const Variant& v = variant_named(variant_name(VariantId::opi_cmpc));
  TrotCase c;
  c.name = "bound";
  c.speed_mps = 0.3;
  std::vector<CampaignJob> jobs;
  for (double p : payloads) {
    CaseRun run;
    run.robot = ctx.mjcf;
    run.trot_s = ctx.trot_s(8.0);
    run.payload_override_kg = p;
    jobs.push_back(sim_job("m" + format_general(p, 10), scenario_yaml(v, c, run)));
  }
  run_batch(ctx, ctx.out / "bound", jobs, "bound");
  // A payload is carried when the trot does not fall and its motors are at their effort limit in
  // at most kSaturationShare of the stance samples (metrics.json motor_saturation.share; pinnpc
  // sim warns above the same 5 %); the bound is the largest payload below the first one that is not.
  constexpr double kSaturationShare = 0.05;
  json rows = json::array();
  double trot_max = -1.0;
  bool monotone = true;
  for (std::size_t i = 0; i < payloads.size(); ++i) {
    const fs::path run = run_dir(ctx.out / "bound", jobs[i]);
    const RunFigures f = run_figures(run);
    const json m = read_json_file(run / "metrics.json");
    const double share = m.contains("motor_saturation") ? m["motor_saturation"].value("share", 0.0) : 0.0;
    const bool carried = !f.fell && share <= kSaturationShare;
    rows.push_back({{"payload_kg", payloads[i]}, {"fell", f.fell}, {"rmse_position_m", f.rmse_position_m},
                    {"rmse_orientation_rad", f.rmse_orientation_rad}, {"saturation_share", share}, {"carried", carried}});
    if (carried && monotone) trot_max = payloads[i];
    if (!carried) monotone = false;
  }
  json j = {{"controller", variant_name(VariantId::opi_cmpc)},   {"speed_mps", 0.3},  {"payload_cap_kg", cap},
            {"saturation_share_max", kSaturationShare},
            {"runs", rows},               {"can_trot", trot_max >= 0.0},
            {"payload_trot_max_kg", std::max(trot_max, 0.0)}, {"can_carry", trot_max > 0.0}};
  write_json_file(result, j);
  if (trot_max < 0.0)
    throw std::runtime_error("adopt: bound: with no payload the robot falls or its motors saturate (over 5 % of stance "
                             "samples) trotting under OPI + cMPC; nothing to tune (" + result.string() + ")");
  if (trot_max <= 0.0)
    ctx.say("bound: the robot trots with no payload but falls with " + format_general(payloads[1], 4) +
            " kg: it cannot carry a payload under its motor limits; its cases run without one");
  else
    ctx.say("bound: trots with up to " + format_general(trot_max, 4) + " kg");
}

void stage_data(Context& ctx) {
  const fs::path dir = ctx.out / "data", labels = dir / "labels.json";
  if (fs::exists(labels)) return;
  const double trot_max = ctx.case_scale().payload_trot_max_kg;
  ctx.stage(4, "datagen (robot-scaled recipe, payloads to " + format_general(0.8 * trot_max, 4) + " kg)");
  ensure_dir(dir);
  write_file_atomic(dir / "datagen.yaml", datagen_yaml(ctx, trot_max));
  run_child("datagen",
            {ctx.options.pinnpc, "datagen", "--config", (dir / "datagen.yaml").string(), "--out",
             (dir / "dataset.h5").string(), "--threads", std::to_string(ctx.options.jobs), "--no-progress"},
            dir / "dataset.h5", dir / "datagen.log");
  const json check = label_check((dir / "dataset.h5").string(), ctx.robot.mass_total);
  if (check["refused"].get<bool>()) {
    write_json_file(dir / "labels-refused.json", check);
    throw std::runtime_error("adopt: data: the dataset's payload labels are biased: mean error " +
                             format_general(check["mean_error_kg"].get<double>(), 3) + " kg over " +
                             std::to_string(check["instances"].get<int>()) + " instances (bound " +
                             format_general(check["mean_error_bound_kg"].get<double>(), 3) + " kg), max |error| " +
                             format_general(check["max_abs_error_kg"].get<double>(), 3) + " kg; refused (" +
                             (dir / "labels-refused.json").string() + ")");
  }
  write_json_file(labels, check);
  ctx.say("data: labels mean error " + format_general(check["mean_error_kg"].get<double>(), 3) + " kg, max |error| " +
          format_general(check["max_abs_error_kg"].get<double>(), 3) + " kg");
}

namespace {

// --seeds N: the chosen recipe trained again with training seeds 2…N (its config with `--seed K`),
// installed beside seed 1's as <stem>.pinn-seedK.h5 (seed_model_file). A seed this adoption has
// trained (its model in DIR/data) is not trained again; every seed's model is installed from
// DIR/data, so that a file beside the MJCF left by an earlier adoption (another dataset, another
// seed 1) is replaced, never evaluated as this adoption's; a seed trained again drops its
// evaluation runs and evaluation.json (the runs name the file, not its content). Each training runs on one thread,
// --jobs of them side by side.
void train_seeds(Context& ctx) {
  if (ctx.options.seeds < 2) return;
  const fs::path dir = ctx.out / "data";
  const json trained = read_json_file(ctx.out / "train.json");
  const fs::path chosen = trained["model"].get<std::string>();
  const fs::path config = fs::path(chosen).replace_extension(".yaml");
  const std::string installed = trained["installed"].get<std::string>();
  const auto install = [&](int k) {
    write_atomic_with(seed_model_file(installed, k), [&](const fs::path& tmp) {
      fs::copy_file(seed_model_file(chosen.string(), k), tmp, fs::copy_options::overwrite_existing);
    });
  };
  std::vector<int> todo;
  for (int k = 2; k <= ctx.options.seeds; ++k)
    if (!fs::exists(seed_model_file(chosen.string(), k))) todo.push_back(k);
    else install(k);
  if (todo.empty()) return;
  ctx.say("train: seeds " + std::to_string(todo.front()) + "-" + std::to_string(todo.back()) + " of the chosen recipe (" +
          chosen.filename().string() + ")");
  // A seed trained now makes its earlier evaluation (with another file under the same name) stale:
  // its runs and the evaluation that holds them go, so the evaluate stage runs them again.
  for (int k : todo) fs::remove_all(ctx.out / "eval" / "runs" / ("seed" + std::to_string(k)));
  fs::remove(ctx.out / "evaluation.json");
  const auto train = [&](int k) {
    const fs::path model = seed_model_file(chosen.string(), k);
    const fs::path log = dir / (model.stem().string() + ".train.log");
    run_child("train (seed " + std::to_string(k) + ")",
              {ctx.options.pinnpc, "train", "--config", config.string(), "--data", (dir / "dataset.h5").string(), "--out",
               model.string(), "--seed", std::to_string(k)},
              model, log);
    install(k);
  };
  std::vector<std::future<void>> running;
  for (int k : todo) {
    if (static_cast<int>(running.size()) >= std::max(1, ctx.options.jobs)) {
      running.front().get();
      running.erase(running.begin());
    }
    running.push_back(std::async(std::launch::async, train, k));
  }
  for (auto& f : running) f.get();
}

}  // namespace

void stage_train(Context& ctx) {
  const fs::path dir = ctx.out / "data", result = ctx.out / "train.json";
  if (fs::exists(result)) {
    train_seeds(ctx);
    return;
  }
  ctx.stage(5, "train the PINN candidates (" + std::string(ctx.options.quick ? "60" : "400") +
                   " epochs each), choose one on the tuning cases");
  json candidates = json::array();
  std::vector<std::string> models;
  // each training runs on one thread: with --jobs ≥ 2 the candidates train side by side
  const auto train = [&](const Candidate& c) {
    const fs::path config = dir / (std::string(c.name) + ".yaml"), model = dir / (std::string(c.name) + ".h5");
    write_file_atomic(config, train_yaml(ctx, c));
    run_child("train " + std::string(c.name),
              {ctx.options.pinnpc, "train", "--config", config.string(), "--data", (dir / "dataset.h5").string(), "--out",
               model.string()},
              model, dir / (std::string(c.name) + ".train.log"));
  };
  std::vector<std::future<void>> running;
  for (const Candidate& c : kCandidates) {
    if (static_cast<int>(running.size()) >= std::max(1, ctx.options.jobs)) {
      running.front().get();
      running.erase(running.begin());
    }
    running.push_back(std::async(std::launch::async, train, std::cref(c)));
  }
  for (auto& f : running) f.get();  // rethrows a training's failure
  for (const Candidate& c : kCandidates) {
    const fs::path model = dir / (std::string(c.name) + ".h5");
    json j = {{"model", model.string()}, {"force_inputs", c.force_inputs}};
    const fs::path metrics = dir / (std::string(c.name) + ".metrics.json");
    if (fs::exists(metrics)) j["training"] = read_json_file(metrics);
    candidates.push_back(j);
    models.push_back(model.string());
  }
  // The closed loop decides (the tuning cases only: the evaluation cases never choose anything)
  const std::vector<double> costs = pinn_candidate_costs(ctx, models);
  std::size_t best = 0;
  for (std::size_t k = 0; k < costs.size(); ++k) {
    candidates[k]["tuning_cost"] = costs[k];
    if (costs[k] < costs[best]) best = k;
  }
  // Installed beside the MJCF (an older one kept as .bak), named by the map.
  fs::path installed = fs::path(ctx.mjcf);
  installed.replace_extension(".pinn.h5");
  if (fs::exists(installed)) fs::rename(installed, backup_path(installed));
  write_atomic_with(installed, [&](const fs::path& tmp) {
    fs::copy_file(models[best], tmp, fs::copy_options::overwrite_existing);
  });
  ctx.update_map([&](sim::RobotMap& m) { m.pinn = installed.string(); });
  json j = {{"model", models[best]}, {"installed", installed.string()}, {"chosen", best}, {"candidates", candidates}};
  if (candidates[best].contains("training")) j["training"] = candidates[best]["training"];
  write_json_file(result, j);
  std::string said;
  for (std::size_t k = 0; k < costs.size(); ++k)
    said += std::string(k ? ", " : "") + kCandidates[k].name + " " + format_general(costs[k], 4);
  ctx.say("train: tuning cost " + said + "; installed " + std::string(kCandidates[best].name) + " as " +
          installed.string());
  train_seeds(ctx);
}

}  // namespace pinnpc::experiments::adoption
