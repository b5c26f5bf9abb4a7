// Closed-loop pace, bound and walk of OPI + cMPC ({name: cmpc, mass_model: identified}) through
// the scenario runner: configs/scenarios/cmpc-<gait>-30kg.yaml (Kirin, 30 kg at the torso
// origin, 0.2 m/s, each gait's default period and duty) shortened to 4 s of gait after the OPI
// phase (0.7 s) and the 0.5 s stand. Each asserts no fall, the planned contact pattern of the
// gait in log.csv (what the legs and the MPC's horizon were given), and RMSE bounds set from
// the measured values (docs/gaits.md) with a margin of about 1.5×. Then acql and opi-pinnpc
// (the shipped PINN) in the same scenarios, 3 s of each gait: no fall and RMSE bounds ≈ 1.5×
// their measured values (regression guards; acql's bound is poor, docs/gaits.md).
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/scenario/runner.hpp"
#include "experiments/scenario/scenario.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

constexpr int LF = 0, RF = 1, LH = 2, RH = 3;

struct GaitRun {
  nlohmann::json metrics;
  // Planned stance flags (LF, RF, LH, RH) of the log rows in the tracked phase (1 kHz).
  std::vector<std::array<bool, 4>> stance;
};

// opi-pinnpc (pinn) at its round-3 tuned point, on which docs/gaits.md's tables and these tests'
// bounds were measured: the round-7 defaults (docs/tuning.md "Round 7") times these multipliers
// (powers of two: exactly the round-3 gains), round 3's step weight and its PID on the reference.
void round3_gains(ControllerConfig& c) {
  c.gains.q_pose = 0.125;
  c.gains.q_twist = 8.0;
  c.gains.r = 0.5;
  c.gains.kp = 0.0625;
  c.gains.kd = 4.0;
  c.gains.ki = 0.125;
  c.gains.qp_force = 4.0;
  c.gains.qp_moment = 0.03125;
  c.gains.qp_reg = 0.25;
  c.step_weight = 5e-5;
  c.pid_target = "reference";
}

// acql at its round-4 point (docs/acql.md), on which the gait bounds below were measured: the
// round-6 defaults times the inverse of rounds 5 and 6's multipliers. Rounds 5 and 6 tuned acql
// on trots only; at its round-5 defaults the bound tracks 57.7 mm / 6.6 mrad (9.7 / 3.8 here) and
// the pace 20.3 / 0.8 (16.1 / 1.1): docs/gaits.md.
void acql_round4_gains(ControllerConfig& c) {
  c.gains.kp = 1.0 / 1.4142135623730951;
  c.gains.kd = 1.0 / 1.4142135623730951;
  c.gains.qp_force = 2.0 / 2.0;
  c.gains.qp_moment = 1.0 / (1.4142135623730951 * 4.0);
  c.gains.qp_reg = 1.0 / 0.5;
}

GaitRun run_gait(const std::string& gait, double gait_seconds, const std::string& controller = "cmpc",
                 const std::string& model = "") {
  Scenario sc = load_scenario("configs/scenarios/cmpc-" + gait + "-30kg.yaml");
  EXPECT_EQ(sc.gait.type, gait);
  EXPECT_EQ(sc.controller.mass_model, ControllerConfig::MassModel::Identified);
  sc.controller.name = controller;  // acql and opi-pinnpc identify the payload by default too
  if (!model.empty()) sc.controller.model = model;
  if (controller == "opi-pinnpc") round3_gains(sc.controller);
  if (controller == "acql") acql_round4_gains(sc.controller);
  sc.duration = 0.7 + 0.5 + gait_seconds;  // the OPI phase converges at 0.7 s with 30 kg
  // acql's default, the paper's update law: its identification stand of max_time, then the gait
  if (controller == "acql") sc.duration = sc.identification.max_time + gait_seconds;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("pinnpc_test_gait_" + gait + "_" + std::to_string(::getpid()));
  RunOptions opt;
  opt.out_dir = dir.string();
  opt.log_rate_hz = 1000.0;
  GaitRun r;
  r.metrics = run_scenario(sc, opt).metrics;

  std::ifstream in(dir / "log.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) head.push_back(c);
  }
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < head.size(); ++i)
      if (head[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  };
  const int tracking = col("tracking");
  const int st[4] = {col("stance_LF"), col("stance_RF"), col("stance_LH"), col("stance_RH")};
  while (std::getline(in, line)) {
    std::vector<std::string> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    if (std::stod(v[tracking]) < 0.5) continue;
    std::array<bool, 4> s{};
    for (int leg = 0; leg < 4; ++leg) s[leg] = std::stod(v[st[leg]]) > 0.5;
    r.stance.push_back(s);
  }
  std::filesystem::remove_all(dir);
  return r;
}

void expect_tracks(const nlohmann::json& j, double pos_bound, double ori_bound, const char* gait,
                   int samples = 4000, double mass_rel = 0.02) {
  EXPECT_FALSE(j["fell"].get<bool>()) << gait;
  EXPECT_EQ(j["tracked_samples"].get<int>(), samples) << gait;
  const double pos = j["rmse_position_m"].get<double>(), ori = j["rmse_orientation_rad"].get<double>();
  std::printf("%s: rmse position %.4f m, orientation %.4f rad, mass estimate %.2f kg\n", gait, pos, ori,
              j["identification"]["mass_est_kg"].get<double>());
  EXPECT_LE(pos, pos_bound) << gait;
  EXPECT_LE(ori, ori_bound) << gait;
  EXPECT_NEAR(j["identification"]["mass_est_kg"].get<double>(), 30.0, mass_rel * 30.0) << gait;
}

}  // namespace

TEST(CmpcGaits, PaceWithThirtyKilograms) {
  const GaitRun r = run_gait("pace", 4.0);
  // measured: 0.0047 m, 0.0022 rad (4 s of pace)
  expect_tracks(r.metrics, 0.007, 0.0035, "pace");
  ASSERT_GT(r.stance.size(), 3900u);
  int left_swing = 0, right_swing = 0;
  for (const auto& s : r.stance) {
    ASSERT_EQ(s[LF], s[LH]);  // lateral pairs
    ASSERT_EQ(s[RF], s[RH]);
    ASSERT_TRUE(s[LF] || s[RF]);  // never both sides in swing (duty 0.6)
    left_swing += !s[LF];
    right_swing += !s[RF];
  }
  // each side swings (1 − duty) = 40 % of the time
  EXPECT_NEAR(left_swing / static_cast<double>(r.stance.size()), 0.4, 0.01);
  EXPECT_NEAR(right_swing / static_cast<double>(r.stance.size()), 0.4, 0.01);
}

TEST(CmpcGaits, BoundWithThirtyKilograms) {
  const GaitRun r = run_gait("bound", 4.0);
  // measured: 0.0058 m, 0.0059 rad (4 s of bound)
  expect_tracks(r.metrics, 0.009, 0.009, "bound");
  ASSERT_GT(r.stance.size(), 3900u);
  int front_swing = 0, rear_swing = 0;
  for (const auto& s : r.stance) {
    ASSERT_EQ(s[LF], s[RF]);  // front and rear pairs
    ASSERT_EQ(s[LH], s[RH]);
    ASSERT_TRUE(s[LF] || s[LH]);
    front_swing += !s[LF];
    rear_swing += !s[LH];
  }
  EXPECT_NEAR(front_swing / static_cast<double>(r.stance.size()), 0.3, 0.01);  // 1 − duty 0.7
  EXPECT_NEAR(rear_swing / static_cast<double>(r.stance.size()), 0.3, 0.01);
}

TEST(CmpcGaits, WalkWithThirtyKilograms) {
  const GaitRun r = run_gait("walk", 4.0);
  // measured: 0.0011 m, 0.0021 rad (4 s of walk)
  expect_tracks(r.metrics, 0.002, 0.0035, "walk");
  ASSERT_GT(r.stance.size(), 3900u);
  int changes = 0, prev = -1;
  for (const auto& s : r.stance) {
    int swinging = 0, leg_in_swing = -1;
    for (int leg = 0; leg < 4; ++leg)
      if (!s[leg]) ++swinging, leg_in_swing = leg;
    ASSERT_EQ(swinging, 1);  // duty 0.75: always exactly one leg in swing
    if (leg_in_swing != prev) {
      // the order LH → LF → RH → RF → LH
      if (prev >= 0) {
        const int next = prev == LH ? LF : prev == LF ? RH : prev == RH ? RF : LH;
        EXPECT_EQ(leg_in_swing, next);
      }
      prev = leg_in_swing;
      ++changes;
    }
  }
  EXPECT_EQ(changes, 20);  // 4 s of a 0.8 s walk: five cycles of four swings
}

// The default recipe (multi-gait data, the planned stance flags among the inputs; docs/gaits.md
// "One model for every gait") on the gaits other than the trot, every one of its five training
// seeds (models/pinn/kirin-default.h5 and its -seedK siblings; docs/reproduce.md "Seeds").
// Measured (3 s of gait, pos m / ori rad), seeds 1-5: pace 0.0046 / 0.0018, 0.0046 / 0.0019,
// 0.0046 / 0.0018, 0.0046 / 0.0018, 0.0047 / 0.0018; bound 0.0037 / 0.0021, 0.0037 / 0.0024,
// 0.0037 / 0.0020, 0.0037 / 0.0022, 0.0037 / 0.0024; walk 0.0006 / 0.0009, 0.0009 / 0.0010,
// 0.0007 / 0.0010, 0.0008 / 0.0009, 0.0007 / 0.0009. Bounds: 1.3x the worst seed. (The trot-only
// recipe's seeds, the default until session 26: pace up to 0.0055 / 0.0122, bound 0.0051 /
// 0.0098, walk 0.0016 / 0.0038.)
TEST(GaitsOtherControllers, OpiPinnpcRunsEveryGaitWithEverySeedOfTheDefaultRecipe) {
  for (const char* model : {"models/pinn/kirin-default.h5", "models/pinn/kirin-default-seed2.h5",
                            "models/pinn/kirin-default-seed3.h5", "models/pinn/kirin-default-seed4.h5",
                            "models/pinn/kirin-default-seed5.h5"}) {
    const std::string m = model;
    expect_tracks(run_gait("pace", 3.0, "opi-pinnpc", m).metrics, 0.0061, 0.0025, ("pace " + m).c_str(), 3000);
    expect_tracks(run_gait("bound", 3.0, "opi-pinnpc", m).metrics, 0.0048, 0.0031, ("bound " + m).c_str(), 3000);
    expect_tracks(run_gait("walk", 3.0, "opi-pinnpc", m).metrics, 0.0012, 0.0013, ("walk " + m).c_str(), 3000);
  }
}

TEST(GaitsOtherControllers, AcqlRunsEveryGait) {
  // acql's default, the paper's update law (issue 24 item 5), 3 s of gait after its 3 s
  // identification stand (at its round-4 gains): measured pace 0.0161 m / 0.0011 rad, bound 0.0097 / 0.0038, walk
  // 0.0081 / 0.0005; bounds 1.5× those. Its mass estimate is the law's running one, which books
  // the gait's unmodelled forces as payload: 25.7 kg in the pace (−14 %), 20.7 kg in the bound
  // (−31 %), 29.9 kg in the walk — hence 20 %, 40 % and 2 % (the OPI phase's frozen standing
  // estimate is within 2 % in every gait). Before (the OPI phase, the PID-only tuning, the
  // composite payload model): pace 0.0258 / 0.0346, bound 0.0307 / 0.1075, walk 0.0073 / 0.0094.
  expect_tracks(run_gait("pace", 3.0, "acql").metrics, 0.024, 0.0017, "acql pace", 3000, 0.2);
  expect_tracks(run_gait("bound", 3.0, "acql").metrics, 0.0144, 0.0057, "acql bound", 3000, 0.4);
  expect_tracks(run_gait("walk", 3.0, "acql").metrics, 0.0122, 0.00075, "acql walk", 3000);
}

// The default, multi-gait model (docs/gaits.md "One model for every gait": trained on trots, paces,
// bounds and walks, the planned stance flags as inputs) against the trot-trained model
// (models/pinn/kirin-trot.h5, the default until session 26) in the same runs (kf, 3 s of gait):
// measured pace 0.0046 m / 0.0018 rad (trot model 0.0055 / 0.0123), bound 0.0037 / 0.0021
// (0.0047 / 0.0073), walk 0.0006 / 0.0009 (0.0017 / 0.0032). Asserted: no fall, bounds ≈ 1.5× the
// measured values, and the orientation at most half the trot model's in each gait.
TEST(GaitsOtherControllers, TheMultiGaitModelTracksEveryGaitBetterThanTheTrotModel) {
  struct Bound {
    const char* gait;
    double pos_m, ori_rad;
  };
  for (const Bound b : {Bound{"pace", 0.0069, 0.0027}, Bound{"bound", 0.0056, 0.0032}, Bound{"walk", 0.0009, 0.00135}}) {
    const std::string gait = b.gait;
    const nlohmann::json mg = run_gait(gait, 3.0, "opi-pinnpc").metrics;
    const nlohmann::json def = run_gait(gait, 3.0, "opi-pinnpc", "models/pinn/kirin-trot.h5").metrics;
    std::printf("%s: multigait default %.4f m / %.4f rad, trot model %.4f / %.4f\n", gait.c_str(), mg["rmse_position_m"].get<double>(),
                mg["rmse_orientation_rad"].get<double>(), def["rmse_position_m"].get<double>(),
                def["rmse_orientation_rad"].get<double>());
    EXPECT_FALSE(mg["fell"].get<bool>()) << gait;
    EXPECT_LE(mg["rmse_position_m"].get<double>(), b.pos_m) << gait;
    EXPECT_LE(mg["rmse_orientation_rad"].get<double>(), b.ori_rad) << gait;
    EXPECT_LT(mg["rmse_orientation_rad"].get<double>(), 0.5 * def["rmse_orientation_rad"].get<double>()) << gait;
  }
}
