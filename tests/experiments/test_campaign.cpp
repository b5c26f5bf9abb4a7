// Campaign files, plan and shards, the convergence time, the log reader and the claims of
// `pinnpc reproduce` (src/experiments/campaign*.{hpp,cpp}, docs/reproduce.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <unistd.h>

#include "experiments/campaigns/campaign.hpp"
#include "experiments/campaigns/runs.hpp"
#include "experiments/campaigns/summary.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;
namespace fs = std::filesystem;

namespace {

const std::string kCampaign =
    "title: test\n"
    "method: opi\n"
    "baseline: acql\n"
    "controllers:\n"
    "  acql: acql\n"
    "  cmpc: {name: cmpc, mass_model: nominal}\n"
    "  opi: {name: opi-pinnpc, predictor: pinn}\n"
    "scenario:\n"
    "  robot: models/kirin/kirin.xml\n"
    "  duration: 5.0\n"
    "  identification: {enabled: true, max_time: 3.0}\n"
    "  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}\n"
    "cases:\n"
    "  - {name: m25, mass: 25.0}\n"
    "  - {name: m50_x+0.05, mass: 50.0, com_offset: [0.05, 0.0, 0.0]}\n"
    "sets:\n"
    "  paper: [m25, m50_x+0.05]\n"
    "headline: m25\n"
    "video: {controller: opi, case: m25, file: opi-25kg.mp4}\n";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return pos == std::string::npos ? s : s.replace(pos, from.size(), to);
}

Campaign parse(const std::string& text) { return parse_campaign(ConfigNode::from_string(text, "c.yaml"), text); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kModel = "models/pinn/kirin-default.h5";

}  // namespace

TEST(Campaign, ParsesAndPlansControllersTimesCasesThenTheIdentifyRun) {
  const Campaign c = parse(kCampaign);
  ASSERT_EQ(c.controllers.size(), 3u);
  EXPECT_EQ(c.controllers[1].label, "cmpc");
  EXPECT_EQ(c.controllers[1].value_yaml, "{name: cmpc, mass_model: nominal}");
  EXPECT_EQ(c.compare, (std::vector<std::string>{"opi", "acql"}));  // default: method, baseline
  EXPECT_EQ(c.table_set, (std::vector<std::string>{"m25", "m50_x+0.05"}));  // default: every case
  EXPECT_EQ(c.identification_case, "m25");                                  // default: the headline
  EXPECT_EQ(c.figures, kCampaignFigures);
  EXPECT_DOUBLE_EQ(c.convergence.position_m, 0.005);
  const auto plan = plan_campaign(c, kModel);
  ASSERT_EQ(plan.size(), 3u * 2u + 1u);
  EXPECT_EQ(plan[0].name, "acql/m25");
  EXPECT_EQ(plan[1].name, "acql/m50_x+0.05");
  EXPECT_EQ(plan[5].name, "opi/m50_x+0.05");
  EXPECT_EQ(plan[6].name, "identify/m25");
  EXPECT_EQ(plan[6].kind, JobKind::identify);
  for (const auto& j : plan) EXPECT_EQ(j.video, j.name == "opi/m25") << j.name;
}

TEST(Campaign, RunScenarioIsTheSharedKeysWithTheControllerAndThePayloadAsWritten) {
  const Campaign c = parse(kCampaign);
  const auto plan = plan_campaign(c, kModel);
  const std::string robot = fs::absolute("models/kirin/kirin.xml").lexically_normal().string();
  const std::string model = fs::absolute(kModel).lexically_normal().string();
  EXPECT_EQ(plan[1].scenario_yaml,
            "# pinnpc reproduce: run acql/m50_x+0.05 (docs/reproduce.md)\n"
            "robot: " + robot + "\n"
            "controller: acql\n"
            "duration: 5.0\n"
            "identification: {enabled: true, max_time: 3.0}\n"
            "reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}\n"
            "payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}\n");
  // The PINN model is made absolute (the campaign's model when the value names none).
  EXPECT_NE(plan[4].scenario_yaml.find("controller: {name: opi-pinnpc, predictor: pinn, model: " + model + "}\n"),
            std::string::npos)
      << plan[4].scenario_yaml;
  const Scenario s = parse_scenario(ConfigNode::from_string(plan[5].scenario_yaml, "s.yaml"));
  EXPECT_EQ(s.controller.name, "opi-pinnpc");
  EXPECT_EQ(s.controller.model, model);
  EXPECT_DOUBLE_EQ(s.payload.mass_kg, 50.0);
  EXPECT_DOUBLE_EQ(s.payload.com_offset_B.x(), 0.05);
  EXPECT_DOUBLE_EQ(s.duration, 5.0);
}

TEST(Campaign, ShippedCampaignsParse) {
  const Campaign paper = load_campaign("configs/reproduce/paper.yaml");
  EXPECT_EQ(paper.method, "opi-pinnpc");
  EXPECT_EQ(paper.baseline, "acql");
  EXPECT_EQ(paper.cases.size(), 16u);
  EXPECT_EQ(paper.paper_set, (std::vector<std::string>{"m25", "m50", "m75", "m100"}));
  EXPECT_EQ(plan_campaign(paper, kModel).size(), paper.controllers.size() * 16u + 1u);
  EXPECT_FALSE(paper.retrain_datagen.empty());
  const Campaign quick = load_campaign("configs/reproduce/quick.yaml");
  EXPECT_EQ(plan_campaign(quick, kModel).size(), quick.controllers.size() + 1u);
  ASSERT_TRUE(quick.video.has_value());
  EXPECT_EQ(quick.video->file, "opi-pinnpc-50kg.mp4");
  // Every shipped campaign parses and plans (each case's scenario keys through the scenario parser).
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator("configs/reproduce")) {
    if (entry.path().extension() != ".yaml") continue;
    const Campaign c = load_campaign(entry.path().string());
    EXPECT_GE(plan_campaign(c, kModel).size(), c.controllers.size() * c.cases.size()) << entry.path();
    ++files;
  }
  EXPECT_GE(files, 11);
  EXPECT_EQ(load_campaign("configs/reproduce/hard.yaml").cases.size(), 10u);
  EXPECT_EQ(load_campaign("configs/reproduce/tuning.yaml").cases.size(), 8u);
}

TEST(Campaign, BadKeysNameTheFileAndTheField) {
  EXPECT_EQ(error_of(kCampaign + "colour: red\n"), "c.yaml: colour: unknown key");
  EXPECT_EQ(error_of(replace(kCampaign, "predictor: pinn", "predictor: lstm")),
            "c.yaml: controllers.opi.predictor: expected pinn or srb-rk4, got 'lstm'");
  EXPECT_EQ(error_of(replace(kCampaign, "  acql: acql\n", "  acql: pid9000\n")),
            "c.yaml: controllers.acql: expected one of stand | cmpc | acql | opi-pinnpc | l1-mpc, got 'pid9000'");
  EXPECT_EQ(error_of(replace(kCampaign, "duration: 5.0", "duration: -1")),
            "c.yaml: scenario.duration: expected a number in [0.001, 3600], got -1");
  EXPECT_EQ(error_of(replace(kCampaign, "speed: 0.2,", "speed: 0.2, sped: 1,")),
            "c.yaml: scenario.reference.sped: unknown key");
  EXPECT_EQ(error_of(replace(kCampaign, "  duration: 5.0\n", "  duration: 5.0\n  controller: acql\n")),
            "c.yaml: scenario.controller: expected no controller here (they come from `controllers`)");
  EXPECT_EQ(error_of(replace(kCampaign, "mass: 50.0", "mass: 300")),
            "c.yaml: cases[1].mass: expected a number in [0, 225], got 300");
  EXPECT_EQ(error_of(replace(kCampaign, "mass: 50.0", "mass: 50.0, colour: red")),
            "c.yaml: cases[1].colour: unknown key");
  EXPECT_EQ(error_of(replace(kCampaign, "name: m50_x+0.05", "name: m25")),
            "c.yaml: cases[1].name: expected each case name once, got 'm25' twice");
  EXPECT_EQ(error_of(replace(kCampaign, "name: m50_x+0.05", "name: ../x")),
            "c.yaml: cases[1].name: expected a name of letters, digits, _ + - and . (not first), got '../x'");
  EXPECT_EQ(error_of(replace(kCampaign, "paper: [m25, m50_x+0.05]", "paper: [m25, m75]")),
            "c.yaml: sets.paper[1]: expected a case of `cases` (m25, m50_x+0.05), got 'm75'");
  EXPECT_EQ(error_of(replace(kCampaign, "method: opi", "method: l1")),
            "c.yaml: method: expected a label of `controllers` (acql, cmpc, opi), got 'l1'");
  EXPECT_EQ(error_of(replace(kCampaign, "headline: m25", "headline: m99")),
            "c.yaml: headline: expected a case of `cases` (m25, m50_x+0.05), got 'm99'");
  EXPECT_EQ(error_of(kCampaign + "figures: [pos_error, ori_eror]\n"),
            "c.yaml: figures[1]: expected one of pos_error, ori_error, error_norm, rmse_vs_payload, identification, "
            "losses, got 'ori_eror'");
  EXPECT_EQ(error_of(replace(kCampaign, "opi-25kg.mp4", "opi.avi")),
            "c.yaml: video.file: expected a file name ending in .mp4 (no folder), got 'opi.avi'");
  EXPECT_EQ(error_of(replace(kCampaign, "  cmpc: {", "  identify: {")),
            "c.yaml: controllers.identify: expected a label other than 'identify' (the folder of the identify run)");
  EXPECT_EQ(error_of(replace(kCampaign, "  cmpc: {", "  c/mpc: {")),
            "c.yaml: controllers.c/mpc: expected a name of letters, digits, _ + -, got 'c/mpc'");
  EXPECT_EQ(error_of(replace(kCampaign, "title: test\n", "")), "c.yaml: title: required key is missing");
  EXPECT_EQ(error_of(kCampaign + "convergence: {window_s: 0}\n"),
            "c.yaml: convergence.window_s: expected a number in [0.01, 10], got 0");
  EXPECT_EQ(error_of(kCampaign + "retrain: {datagen: configs/datagen/none.yaml, train: configs/pinn/default.yaml}\n"),
            "c.yaml: retrain.datagen: file not found: configs/datagen/none.yaml");
}

TEST(Campaign, ShardsTakeEveryNthRunAndTogetherThePlan) {
  const auto plan = plan_campaign(parse(kCampaign), kModel);
  std::multiset<std::string> all;
  for (int i = 0; i < 3; ++i) {
    const auto shard = shard_jobs(plan, i, 3);
    for (std::size_t k = 0; k < shard.size(); ++k) {
      EXPECT_EQ(shard[k].name, plan[static_cast<std::size_t>(i) + 3 * k].name);
      all.insert(shard[k].name);
    }
  }
  EXPECT_EQ(all.size(), plan.size());
  for (const auto& j : plan) EXPECT_EQ(all.count(j.name), 1u) << j.name;
  EXPECT_EQ(shard_jobs(plan, 0, 1).size(), plan.size());
}

TEST(ConvergenceTime, APayloadChangeAndTheEstimatesSettlingAfterIt) {
  // 100 Hz over 6 s: 50 kg until 3.00 s, then 100 kg; the estimate follows with a lag and settles
  // within 5 % (5 kg) of 100 kg at 3.42 s, after an overshoot to 106 kg at 3.30 s.
  TrackedErrors e;
  for (int i = 0; i < 600; ++i) {
    const double t = 0.01 * i;
    e.t.push_back(t);
    e.position_m.push_back(0.001);
    e.orientation_rad.push_back(0.001);
    e.mass_true_kg.push_back(t < 3.0 - 1e-9 ? 50.0 : 100.0);
    double est = 50.0;
    if (t >= 3.0 - 1e-9) est = t < 3.3 - 1e-9 ? 50.0 + 56.0 * (t - 3.0) / 0.3 : (t < 3.42 - 1e-9 ? 106.0 : 100.5);
    e.mass_est_kg.push_back(est);
  }
  ASSERT_TRUE(payload_change_time(e).has_value());
  EXPECT_NEAR(*payload_change_time(e), 3.0, 1e-9);
  const auto settled = estimate_settling_time(e, 3.0);
  ASSERT_TRUE(settled.has_value());
  EXPECT_NEAR(*settled, 0.42, 1e-9);
  // counted from the trot start, the settling is the same instant: 3.42 s
  EXPECT_NEAR(*estimate_settling_time(e, 0.0), 3.42, 1e-9);
  // a constant payload: no change; an estimate outside at the end: none
  TrackedErrors flat = e;
  std::fill(flat.mass_true_kg.begin(), flat.mass_true_kg.end(), 50.0);
  EXPECT_FALSE(payload_change_time(flat).has_value());
  TrackedErrors off = e;
  off.mass_est_kg.back() = 80.0;
  EXPECT_FALSE(estimate_settling_time(off, 3.0).has_value());
  // a log without the payload's columns: no change
  TrackedErrors none;
  none.t = e.t;
  EXPECT_FALSE(payload_change_time(none).has_value());
}

TEST(ConvergenceTime, IsWhenEveryLaterWindowRmsIsInsideTheBand) {
  // 100 Hz: 30 mm for the first 0.5 s, then 1 mm; 0.4 s windows, band 5 mm. The window starting
  // at t has RMS sqrt((n30·900 + n1)/40) with n30 samples of the first part in it: ≤ 5 mm for
  // n30 ≤ 1, i.e. from t = 0.49 s on.
  std::vector<double> t, e;
  for (int i = 0; i < 300; ++i) {
    t.push_back(0.01 * i);
    e.push_back(i < 50 ? 0.030 : 0.001);
  }
  const auto tc = convergence_time(t, e, 0.005, 0.4);
  ASSERT_TRUE(tc.has_value());
  EXPECT_NEAR(*tc, 0.49, 1e-9);
  // Always inside: 0. Never inside, or outside at the end: none.
  EXPECT_EQ(convergence_time(t, std::vector<double>(300, 0.001), 0.005, 0.4), std::optional<double>(0.0));
  EXPECT_FALSE(convergence_time(t, std::vector<double>(300, 0.010), 0.005, 0.4).has_value());
  std::vector<double> late = e;
  for (int i = 280; i < 300; ++i) late[static_cast<std::size_t>(i)] = 0.02;
  EXPECT_FALSE(convergence_time(t, late, 0.005, 0.4).has_value());
  // A later excursion moves the time to after it: one 40 mm spike at 2.00 s (sqrt(1600/40) >
  // 5): every window containing it is outside, the first without it starts at 2.01 s.
  std::vector<double> spike = e;
  spike[200] = 0.040;
  EXPECT_NEAR(*convergence_time(t, spike, 0.005, 0.4), 2.01, 1e-9);
  // Too short a signal for one complete window: none.
  EXPECT_FALSE(convergence_time({0.0, 0.1, 0.2}, {0.0, 0.0, 0.0}, 0.005, 0.4).has_value());
  // Times are relative to the first sample.
  std::vector<double> shifted = t;
  for (double& v : shifted) v += 7.0;
  EXPECT_NEAR(*convergence_time(shifted, e, 0.005, 0.4), 0.49, 1e-9);
}

TEST(TrackedErrors, NormsOfTheTrackedRowsFromTheTrotStartWithWrappedAngles) {
  const fs::path dir = fs::temp_directory_path() / ("pinnpc_test_campaign_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream f(dir / "log.csv");
  f << "t,tracking,px,py,pz,roll,pitch,yaw,vx,ref_px,ref_py,ref_pz,ref_roll,ref_pitch,ref_yaw\n"
    << "0.0,0,9,9,9,0,0,0,0,0,0,0,0,0,0\n"
    << "1.5,1,0.003,0.004,0.38,0,0,3.1,0,0,0,0.38,0,0,-3.1\n"
    << "1.6,1,0.1,0,0.38,0.01,0,0,0,0.1,0,0.38,0,0,0\n";
  f.close();
  const TrackedErrors e = read_tracked_errors(dir / "log.csv");
  EXPECT_DOUBLE_EQ(e.trot_start_s, 1.5);
  ASSERT_EQ(e.t.size(), 2u);
  EXPECT_NEAR(e.t[1], 0.1, 1e-12);
  EXPECT_NEAR(e.position_m[0], 0.005, 1e-12);
  EXPECT_NEAR(e.orientation_rad[0], 2 * M_PI - 6.2, 1e-9);  // 3.1 − (−3.1) wrapped
  EXPECT_NEAR(e.orientation_rad[1], 0.01, 1e-12);
  std::ofstream g(dir / "bad.csv");
  g << "t,tracking,px\n0,1,0\n";
  g.close();
  try {
    read_tracked_errors(dir / "bad.csv");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& err) {
    EXPECT_EQ(err.field(), "py");
  }
  fs::remove_all(dir);
}

TEST(CampaignClaims, GainsAreMeansOfThePerCaseGainsAndConvergenceIsTheHeadlines) {
  const Campaign c = parse(kCampaign);
  std::vector<nlohmann::json> runs;
  // rmse (position, orientation) per controller and case; opi halves acql in m25, a quarter in m50.
  const std::map<std::string, std::pair<double, double>> rmse = {
      {"acql/m25", {0.004, 0.008}}, {"acql/m50_x+0.05", {0.004, 0.008}}, {"opi/m25", {0.002, 0.004}},
      {"opi/m50_x+0.05", {0.001, 0.006}}, {"cmpc/m25", {0.008, 0.002}}, {"cmpc/m50_x+0.05", {0.008, 0.002}}};
  for (const auto& [name, v] : rmse) {
    const auto slash = name.find('/');
    const std::string label = name.substr(0, slash);
    nlohmann::json r = {{"name", name}, {"kind", "sim"}, {"controller", label}, {"case", name.substr(slash + 1)},
                        {"fell", false}, {"rmse_position_m", v.first}, {"rmse_orientation_rad", v.second},
                        {"rmse_xyz_m", {v.first, v.first, 0.0}}, {"rmse_rpy_rad", {v.second, 0.001, v.second}},
                        {"mpc_ms_median", label == "acql" ? nlohmann::json(nullptr) : nlohmann::json(0.5)}};
    r["convergence_s"] = {{"position", 0.1}, {"orientation", 0.2}, {"both", label == "acql" ? 0.3 : 0.05}};
    if (label == "cmpc") r["convergence_s"]["both"] = nullptr;
    r["realtime_factor"] = name == "cmpc/m25" ? 10.0 : 20.0;
    if (label == "opi") r["loop_profile_us"] = {{"mpc", name == "opi/m25" ? 30.0 : 40.0}, {"estimator", 7.0}};
    r["lost_tracking"] = name == "cmpc/m50_x+0.05";
    runs.push_back(r);
  }
  const nlohmann::json claims = campaign_claims(c, runs);
  // claims.compute: the medians over each controller's runs; null where no run has the figure
  EXPECT_DOUBLE_EQ(claims["compute"]["cmpc"]["realtime_factor"].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(claims["compute"]["acql"]["realtime_factor"].get<double>(), 20.0);
  EXPECT_TRUE(claims["compute"]["acql"]["mpc_ms_median"].is_null());
  EXPECT_DOUBLE_EQ(claims["compute"]["opi"]["loop_profile_us"]["mpc"].get<double>(), 35.0);
  EXPECT_DOUBLE_EQ(claims["compute"]["opi"]["loop_profile_us"]["estimator"].get<double>(), 7.0);
  EXPECT_TRUE(claims["compute"]["opi"]["loop_profile_us"]["simulator_step"].is_null());
  EXPECT_TRUE(claims["compute"]["cmpc"]["loop_profile_us"]["mpc"].is_null());
  EXPECT_NEAR(claims["rmse_gain_vs_acql_pct"]["position"].get<double>(), (50.0 + 75.0) / 2, 1e-9);
  EXPECT_NEAR(claims["rmse_gain_vs_acql_pct"]["orientation"].get<double>(), (50.0 + 25.0) / 2, 1e-9);
  EXPECT_NEAR(claims["rmse_gain_vs_acql_pct_by_case"]["m25"]["position"].get<double>(), 50.0, 1e-9);
  EXPECT_NEAR(claims["rmse_gain_of_method_pct"]["cmpc"]["position"].get<double>(), (75.0 + 87.5) / 2, 1e-9);
  EXPECT_FALSE(claims["rmse_gain_of_method_pct"].contains("opi"));
  EXPECT_NEAR(claims["rmse_paper"]["opi"]["position_m"].get<double>(), 0.0015, 1e-12);
  EXPECT_EQ(claims["axes_better_than_baseline"]["position"], 2);     // x, y lower; z equal
  EXPECT_EQ(claims["axes_better_than_baseline"]["orientation"], 2);  // pitch equal
  EXPECT_DOUBLE_EQ(claims["convergence_time_s"]["acql"].get<double>(), 0.3);
  EXPECT_TRUE(claims["convergence_time_s"]["cmpc"].is_null());
  EXPECT_TRUE(claims["mpc_ms_median"]["acql"].is_null());
  EXPECT_DOUBLE_EQ(claims["mpc_ms_median"]["opi"].get<double>(), 0.5);
  EXPECT_EQ(claims["falls"]["opi"], 0);
  EXPECT_EQ(claims["lost_tracking"]["opi"], 0);
  EXPECT_EQ(claims["lost_tracking"]["cmpc"], 1);
  EXPECT_TRUE(claims["identification"].is_null());  // no identify run among these
  runs.pop_back();
  EXPECT_THROW(campaign_claims(c, runs), std::logic_error);
}

namespace {

// A stand-in for the pinnpc binary: writes the outputs a run needs, fails on a scenario that
// says "fail", and counts its invocations in COUNT.
fs::path fake_pinnpc(const fs::path& dir) {
  const fs::path p = dir / "fake-pinnpc";
  std::ofstream f(p);
  f << "#!/bin/sh\n"
       "verb=$1; shift\n"
       "while [ $# -gt 0 ]; do case $1 in --out) out=$2; shift;; --scenario) sc=$2; shift;; esac; shift; done\n"
       "echo x >> '" << (dir / "COUNT").string() << "'\n"
       "if grep -q fail \"$sc\"; then echo 'error: boom' >&2; exit 3; fi\n"
       "echo '{}' > \"$out/metrics.json\"\n"
       "if [ \"$verb\" = sim ]; then echo t > \"$out/log.csv\"; else echo t > \"$out/identification.csv\"; fi\n";
  f.close();
  fs::permissions(p, fs::perms::owner_all);
  return p;
}

int count_lines(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) ++n;
  return n;
}

CampaignJob job(const std::string& name, const std::string& scenario, JobKind kind = JobKind::sim) {
  CampaignJob j;
  j.name = name;
  j.kind = kind;
  j.scenario_yaml = scenario;
  return j;
}

}  // namespace

TEST(RunJobs, RunsWhatIsMissingIntoCompleteFoldersKeepsFinishedOnesAndFailures) {
  const fs::path dir = fs::temp_directory_path() / ("pinnpc_test_runs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  RunJobsOptions o;
  o.out = dir / "out";
  o.pinnpc = fake_pinnpc(dir).string();
  o.jobs = 2;
  o.progress = false;
  std::vector<CampaignJob> jobs = {job("a/c1", "one\n"), job("a/c2", "two\n"), job("b/c1", "fail\n"),
                                   job("identify/c1", "id\n", JobKind::identify)};
  RunJobsResult r = run_jobs(jobs, o);
  EXPECT_EQ(r.ran, 4);
  EXPECT_EQ(r.kept, 0);
  ASSERT_EQ(r.failed.size(), 1u);
  EXPECT_NE(r.failed[0].find("b/c1: exit code 3: error: boom"), std::string::npos) << r.failed[0];
  EXPECT_EQ(run_state(o.out, jobs[0]), RunState::done);
  EXPECT_EQ(run_state(o.out, jobs[3]), RunState::done);
  EXPECT_EQ(run_state(o.out, jobs[2]), RunState::missing);
  EXPECT_TRUE(fs::exists(o.out / "runs/b/.c1.failed/pinnpc.log"));
  EXPECT_TRUE(fs::exists(o.out / "runs/a/c1/pinnpc.log"));
  for (const auto& e : fs::recursive_directory_iterator(o.out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  EXPECT_EQ(count_lines(dir / "COUNT"), 4);

  // A rerun keeps the finished runs and tries the failed one again.
  r = run_jobs(jobs, o);
  EXPECT_EQ(r.kept, 3);
  EXPECT_EQ(r.ran, 1);
  EXPECT_EQ(count_lines(dir / "COUNT"), 5);

  // A run whose scenario changed is stale and redone; an interrupted run's temporary folder is
  // removed; a run that succeeds removes its old failure.
  jobs[0].scenario_yaml = "one, changed\n";
  jobs[2].scenario_yaml = "now fine\n";
  fs::create_directories(o.out / "runs/b/.c1.tmp123");
  EXPECT_EQ(run_state(o.out, jobs[0]), RunState::stale);
  r = run_jobs(jobs, o);
  EXPECT_EQ(r.kept, 2);
  EXPECT_EQ(r.stale, 1);
  EXPECT_EQ(r.ran, 2);
  EXPECT_TRUE(r.failed.empty());
  EXPECT_EQ(run_state(o.out, jobs[0]), RunState::done);
  EXPECT_FALSE(fs::exists(o.out / "runs/b/.c1.failed"));
  EXPECT_FALSE(fs::exists(o.out / "runs/b/.c1.tmp123"));
  fs::remove_all(dir);
}

// Issue 25: a run with its scenario but an output missing or unreadable is incomplete (run again
// by trials and reproduce; named by reproduce merge), not "a run of another campaign".
TEST(RunJobs, RunStateNamesWhatAFinishedRunLacks) {
  const fs::path dir = fs::temp_directory_path() / ("pinnpc_test_run_state_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const CampaignJob j = job("a/c1", "one\n");
  const fs::path run = dir / "runs/a/c1";
  fs::create_directories(run);
  std::string why;
  EXPECT_EQ(run_state(dir, j, &why), RunState::missing);
  std::ofstream(run / "scenario.yaml") << "one\n";
  EXPECT_EQ(run_state(dir, j, &why), RunState::incomplete);
  EXPECT_EQ(why, "no metrics.json");
  std::ofstream(run / "metrics.json") << "";
  EXPECT_EQ(run_state(dir, j, &why), RunState::incomplete);
  EXPECT_EQ(why, "a metrics.json that is not a JSON object");
  std::ofstream(run / "metrics.json") << "{\"fell\": false}\n";
  EXPECT_EQ(run_state(dir, j, &why), RunState::incomplete);
  EXPECT_EQ(why, "no log.csv");
  std::ofstream(run / "log.csv") << "";
  EXPECT_EQ(run_state(dir, j, &why), RunState::incomplete);
  EXPECT_EQ(why, "an empty log.csv");
  std::ofstream(run / "log.csv") << "t\n";
  EXPECT_EQ(run_state(dir, j, &why), RunState::done);
  std::ofstream(run / "scenario.yaml") << "other\n";
  EXPECT_EQ(run_state(dir, j, &why), RunState::stale);
  fs::remove_all(dir);
}

TEST(Campaign, ACaseScenarioReplacesOrAddsSharedKeysAndIsCheckedAsOne) {
  const std::string text = replace(kCampaign, "  - {name: m25, mass: 25.0}\n",
                                   "  - {name: m25, mass: 25.0, scenario: {reference: {speed: 0.3, yaw: 0.5}, events: "
                                   "[{time: 4.0, type: push, force: [0, 60, 0], duration: 0.2}]}}\n");
  const Campaign c = parse(text);
  ASSERT_EQ(c.cases[0].scenario.size(), 2u);
  EXPECT_EQ(c.cases[0].payload_yaml, "{mass: 25.0}");
  const auto plan = plan_campaign(c, kModel);
  const std::string& s = plan[0].scenario_yaml;  // acql/m25
  EXPECT_NE(s.find("\nreference: {speed: 0.3, yaw: 0.5}\n"), std::string::npos) << s;
  EXPECT_EQ(s.find("speed: 0.2"), std::string::npos) << s;  // replaced, not repeated
  EXPECT_NE(s.find("\nevents: [{time: 4.0, type: push"), std::string::npos) << s;
  const Scenario sc = parse_scenario(ConfigNode::from_string(s, "s.yaml"));
  EXPECT_DOUBLE_EQ(sc.reference.speed, 0.3);
  EXPECT_EQ(sc.pushes.size(), 1u);
  EXPECT_EQ(plan[1].scenario_yaml.find("events"), std::string::npos);  // the other case keeps the shared keys
  EXPECT_EQ(error_of(replace(text, "speed: 0.3", "speed: -9")).rfind("c.yaml: cases[0].scenario.reference.speed: ", 0),
            0u)
      << error_of(replace(text, "speed: 0.3", "speed: -9"));
  EXPECT_EQ(error_of(replace(text, "scenario: {reference", "scenario: {robot: x.xml, reference")),
            "c.yaml: cases[0].scenario.robot: expected no robot in a case (one robot per campaign; the controller from "
            "`controllers`, the payload from the case's own keys)");
}

namespace {

// A table's campaign: every controller trots `trot_duration` after its own latest trot start.
const std::string kTableCampaign =
    "title: table\n"
    "report: false\n"
    "trot_duration: 6.0\n"
    "controllers:\n"
    "  acql: acql\n"
    "  cmpc: {name: cmpc, mass_model: nominal}\n"
    "  opi-cmpc: {name: cmpc, mass_model: identified}\n"
    "  cmpc-true: {name: cmpc, mass_model: true}\n"
    "  l1-mpc: l1-mpc\n"
    "scenario:\n"
    "  robot: models/kirin/kirin.xml\n"
    "  identification: {enabled: true, max_time: 3.0}\n"
    "  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}\n"
    "cases: {set: tuning}\n";

Scenario scenario_of(const std::vector<CampaignJob>& plan, const std::string& name) {
  for (const CampaignJob& j : plan)
    if (j.name == name) return parse_scenario(ConfigNode::from_string(j.scenario_yaml, name + ".yaml"));
  ADD_FAILURE() << "no run " << name;
  return {};
}

}  // namespace

TEST(Campaign, TrotStartIsTheOpiPhasesMaxTimeForAnIdentifyingControllerThenTheStand) {
  const auto start_of = [](const std::string& controller, const std::string& identification) {
    return controller_trot_start_s(parse_scenario(ConfigNode::from_string(
        "robot: models/kirin/kirin.xml\nduration: 20\ncontroller: " + controller + "\nidentification: " + identification +
            "\n",
        "s.yaml")));
  };
  EXPECT_DOUBLE_EQ(start_of("acql", "{max_time: 3.0}"), 3.5);
  EXPECT_DOUBLE_EQ(start_of("acql", "{max_time: 2.0}"), 2.5);
  EXPECT_DOUBLE_EQ(start_of("acql", "{enabled: false}"), 0.5);
  EXPECT_DOUBLE_EQ(start_of("{name: opi-pinnpc, predictor: srb-rk4}", "{max_time: 3.0}"), 3.5);
  EXPECT_DOUBLE_EQ(start_of("{name: cmpc, mass_model: identified}", "{max_time: 3.0}"), 3.5);
  EXPECT_DOUBLE_EQ(start_of("{name: cmpc, mass_model: nominal}", "{max_time: 3.0}"), 0.5);
  EXPECT_DOUBLE_EQ(start_of("{name: cmpc, mass_model: true}", "{max_time: 3.0}"), 0.5);
  EXPECT_DOUBLE_EQ(start_of("l1-mpc", "{max_time: 3.0}"), 0.5);
}

TEST(Campaign, TrotDurationGivesEachControllerItsOwnDurationAndPushTimes) {
  const Campaign c = parse(kTableCampaign);
  EXPECT_FALSE(c.report);
  ASSERT_TRUE(c.trot_duration_s.has_value());
  EXPECT_TRUE(c.figures.empty());
  ASSERT_EQ(c.cases.size(), 8u);
  const auto plan = plan_campaign(c, kModel);
  ASSERT_EQ(plan.size(), 5u * 8u);  // no identify run without a report
  // t5_m55_push90: a push 4.0 s after the trot start; t6_m115_push120: 5.0 s after it.
  for (const auto& [label, start] : std::vector<std::pair<std::string, double>>{
           {"acql", 3.5}, {"cmpc", 0.5}, {"opi-cmpc", 3.5}, {"cmpc-true", 0.5}, {"l1-mpc", 0.5}}) {
    const Scenario t1 = scenario_of(plan, label + "/t1_m40");
    EXPECT_DOUBLE_EQ(t1.duration, start + 6.0) << label;
    EXPECT_TRUE(t1.pushes.empty()) << label;
    const Scenario t5 = scenario_of(plan, label + "/t5_m55_push90");
    EXPECT_DOUBLE_EQ(t5.duration, start + 6.0) << label;
    ASSERT_EQ(t5.pushes.size(), 1u) << label;
    EXPECT_DOUBLE_EQ(t5.pushes[0].time, start + 4.0) << label;
    EXPECT_DOUBLE_EQ(t5.pushes[0].force_W.y(), 90.0) << label;
    EXPECT_DOUBLE_EQ(t5.pushes[0].duration, 0.2) << label;
    const Scenario t6 = scenario_of(plan, label + "/t6_m115_push120");
    ASSERT_EQ(t6.pushes.size(), 1u) << label;
    EXPECT_DOUBLE_EQ(t6.pushes[0].time, start + 5.0) << label;
    EXPECT_DOUBLE_EQ(t6.pushes[0].force_W.x(), -70.0) << label;
    EXPECT_DOUBLE_EQ(t6.reference.speed, 0.22) << label;
    EXPECT_DOUBLE_EQ(t6.reference.yaw, 1.2) << label;
    EXPECT_DOUBLE_EQ(t6.payload.mass_kg, 115.0) << label;
  }
  // Without trot_duration every run has the shared duration and the set's pushes at trot_start.
  const Campaign fixed = parse(replace(replace(kTableCampaign, "trot_duration: 6.0\n", ""), "  identification",
                                       "  duration: 9.5\n  identification"));
  const auto fixed_plan = plan_campaign(fixed, kModel);
  EXPECT_DOUBLE_EQ(scenario_of(fixed_plan, "cmpc/t5_m55_push90").duration, 9.5);
  EXPECT_DOUBLE_EQ(scenario_of(fixed_plan, "cmpc/t5_m55_push90").pushes[0].time, 7.5);
}

TEST(Campaign, AHandWrittenCaseWithPushesAndSharedEventsFollowsEachTrotStart) {
  const std::string text = replace(
      replace(kTableCampaign, "cases: {set: tuning}\n",
              "cases:\n  - {name: k1, mass: 40.0, pushes: [{after_trot_start: 2.0, force: [0, 60], duration: 0.1}]}\n"),
      "  identification: {enabled: true, max_time: 3.0}\n",
      "  identification: {enabled: true, max_time: 2.0}\n"
      "  events: [{time: 1.0, type: payload, mass: 30.0}]\n");
  const auto plan = plan_campaign(parse(text), kModel);
  const Scenario acql = scenario_of(plan, "acql/k1");
  EXPECT_DOUBLE_EQ(acql.duration, 8.5);  // 2.0 + 0.5 + 6.0
  ASSERT_EQ(acql.pushes.size(), 1u);
  EXPECT_DOUBLE_EQ(acql.pushes[0].time, 4.5);
  EXPECT_EQ(acql.payload_events.size(), 1u);  // the shared events kept beside the pushes
  const Scenario cmpc = scenario_of(plan, "cmpc/k1");
  EXPECT_DOUBLE_EQ(cmpc.duration, 6.5);
  EXPECT_DOUBLE_EQ(cmpc.pushes[0].time, 2.5);
}

TEST(Campaign, TableCampaignKeysNameTheFileAndTheField) {
  EXPECT_EQ(error_of(replace(kTableCampaign, "  identification", "  duration: 9.5\n  identification")),
            "c.yaml: scenario.duration: expected no duration with trot_duration (each run lasts its controller's trot "
            "start + trot_duration)");
  EXPECT_EQ(error_of(replace(kTableCampaign, "{set: tuning}", "{set: tuning, trot_start: 3.5}")),
            "c.yaml: cases.trot_start: expected no trot_start with trot_duration (each run's pushes follow its own "
            "trot start)");
  EXPECT_EQ(error_of(replace(kTableCampaign, "trot_duration: 6.0", "trot_duration: -1")),
            "c.yaml: trot_duration: expected a number in [0.001, 3000], got -1");
  EXPECT_EQ(error_of(kTableCampaign + "method: acql\n"), "c.yaml: method: expected no method with report: false (no report)");
  EXPECT_EQ(error_of(kTableCampaign + "figures: [pos_error]\n"),
            "c.yaml: figures: expected no figures with report: false (no report)");
  EXPECT_EQ(error_of(replace(kCampaign, "  - {name: m25, mass: 25.0}",
                             "  - {name: m25, mass: 25.0, pushes: [{after_trot_start: 1, force: [0, 1], duration: 0.1}]}")),
            "c.yaml: cases[0].pushes: expected pushes only with trot_duration (else push events in the case's scenario)");
  EXPECT_EQ(error_of(replace(kTableCampaign, "cases: {set: tuning}",
                             "cases: [{name: k, mass: 1, pushes: [{after_trot_start: 1, force: [0], duration: 0.1}]}]"))
                .rfind("c.yaml: cases[0].pushes[0].force: ", 0),
            0u);
  // An event past the end of a short run: the campaign's error, before any run.
  const Campaign late = parse(replace(kTableCampaign, "  identification", "  events: [{time: 8.0, type: payload, mass: 30.0}]\n  identification"));
  try {
    plan_campaign(late, kModel);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("c.yaml: trot_duration: expected runs long enough for their events, got run cmpc/", 0), 0u)
        << e.what();
  }
}

TEST(Campaign, APinnControllerNamingNoModelRunsTheRobotsOwnAsSimDoes) {
  // Kirin has no robot map: the fallback (models/pinn/kirin-default.h5).
  EXPECT_EQ(campaign_default_model(parse(kCampaign), kModel), kModel);
  const std::string text = replace(replace(kCampaign, "robot: models/kirin/kirin.xml", "robot: models/revolute/revolute.xml"),
                                   "mass: 50.0", "mass: 10.0");  // the revolute robot carries up to 25 kg
  const Campaign c = parse(text);
  const std::string own = fs::absolute("models/revolute/revolute.pinn.h5").lexically_normal().string();
  EXPECT_EQ(c.robot, fs::absolute("models/revolute/revolute.xml").lexically_normal().string());
  EXPECT_EQ(campaign_default_model(c, kModel), own);
  EXPECT_EQ(c.controllers[2].config.model, own);  // the value as parsed: the robot's PINN
  const auto plan = plan_campaign(c, campaign_default_model(c, kModel));
  ASSERT_EQ(plan[4].name, "opi/m25");
  const Scenario run = parse_scenario(ConfigNode::from_string(plan[4].scenario_yaml, "s.yaml"));
  // `pinnpc sim` of the same scenario with the controller value as the campaign file gives it.
  const std::string given = replace(plan[4].scenario_yaml, "{name: opi-pinnpc, predictor: pinn, model: " + own + "}",
                                    "{name: opi-pinnpc, predictor: pinn}");
  const Scenario sim = parse_scenario(ConfigNode::from_string(given, "s.yaml"));
  EXPECT_EQ(run.controller.model, own);
  EXPECT_EQ(sim.controller.model, own);
}
