// `pinnpc adopt`'s parts (experiments/adopt/cases.hpp, adopt_tune.hpp): the coordinate search's
// sequence of points against docs/tuning.md's protocol on a known cost, the cases' scaling and
// disjointness, and the scenarios they generate parsed by the scenario parser.
#include <gtest/gtest.h>

#include "control/gain_multipliers.hpp"

#include <cmath>
#include <set>

#include "common/yaml_util.hpp"
#include "experiments/adopt/cases.hpp"
#include "experiments/adopt/tune.hpp"
#include "experiments/scenario/scenario.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;
using namespace pinnpc::experiments::adoption;

namespace {

// A cost with its minimum at a = 4, b = 0.5 on the log scale.
double bowl(const GainPoint& p) {
  const double a = std::log2(p.at("a")) - 2.0, b = std::log2(p.at("b")) + 1.0;
  return a * a + b * b;
}

// Every point the search proposes, in order, each reported with its cost under `cost`.
template <class Cost>
std::vector<GainPoint> run_search(CoordinateSearch& s, Cost cost) {
  std::vector<GainPoint> seen;
  while (const auto p = s.next()) {
    seen.push_back(*p);
    s.report(cost(*p));
  }
  return seen;
}

}  // namespace

TEST(AdoptTune, CoordinateSearchFollowsTheProtocol) {
  CoordinateSearch s({"a", "b"}, 8);
  const std::vector<GainPoint> seen = run_search(s, bowl);
  ASSERT_EQ(seen.size(), 8u);
  // defaults; a ×2 (better, next parameter); b ×2 (worse); b ÷2 (better); pass ends with moves:
  // a ×2 from (2, 0.5) = 4 (better); b ×2 → 1 (worse); b ÷2 → 0.25 (worse); pass with a move, f stays 2;
  // a ×2 → 8 (worse).
  const std::vector<std::pair<double, double>> expect = {{1, 1}, {2, 1}, {2, 2}, {2, 0.5}, {4, 0.5}, {4, 1}, {4, 0.25}, {8, 0.5}};
  for (std::size_t i = 0; i < expect.size(); ++i) {
    EXPECT_DOUBLE_EQ(seen[i].at("a"), expect[i].first) << "evaluation " << i + 1;
    EXPECT_DOUBLE_EQ(seen[i].at("b"), expect[i].second) << "evaluation " << i + 1;
  }
  EXPECT_DOUBLE_EQ(s.best().at("a"), 4.0);
  EXPECT_DOUBLE_EQ(s.best().at("b"), 0.5);
  EXPECT_DOUBLE_EQ(s.best_cost(), 0.0);
  EXPECT_DOUBLE_EQ(s.default_cost(), 5.0);
  EXPECT_EQ(CoordinateSearch::shown(s.best()).size(), 2u);
  EXPECT_TRUE(CoordinateSearch::shown(seen[0]).empty());
}

// The search stays within what a scenario's `gains:` accepts ([1e-3, 1e3]): on go-class's cmpc
// (a map start q_pose 279) the doublings walked to 1117 and every tuning run was refused. A cost
// that keeps falling with a: the search reaches the bound and evaluates nothing beyond it, a
// start beyond it is clamped onto it.
TEST(AdoptTune, CoordinateSearchStaysWithinTheScenariosGainRange) {
  const auto falling = [](const GainPoint& p) { return 1.0 / p.at("a") + std::abs(std::log(p.at("b"))); };
  CoordinateSearch s({"a", "b"}, 12, {{{"a", 279.0}}});
  const std::vector<GainPoint> seen = run_search(s, falling);
  ASSERT_EQ(seen.size(), 12u);
  double a_max = 0.0;
  for (const GainPoint& p : seen) {
    EXPECT_LE(p.at("a"), control::kGainMultiplierMax * (1.0 + 1e-12));
    EXPECT_GE(p.at("b"), control::kGainMultiplierMin);
    a_max = std::max(a_max, p.at("a"));
  }
  EXPECT_GT(a_max, 500.0);  // it did walk up to the bound (279 × 2 = 558; × 2 again would be 1116)
  CoordinateSearch c({"a"}, 2, {{{"a", 5000.0}}});
  c.report(1.0);
  ASSERT_TRUE(c.next().has_value());
  EXPECT_DOUBLE_EQ(c.next()->at("a"), control::kGainMultiplierMax);
}

// A start (the map's previous tuned gains) is evaluated after the defaults, from the budget, and
// the search walks from the better of the two; a start equal to the defaults, or one already
// given, costs nothing; names outside the search are dropped.
TEST(AdoptTune, CoordinateSearchWalksFromTheBetterStart) {
  CoordinateSearch s({"a", "b"}, 7, {{{"a", 4.0}, {"b", 0.5}, {"c", 3.0}}, {{"a", 1.0}}, {{"a", 4.0}, {"b", 0.5}}});
  const std::vector<GainPoint> seen = run_search(s, bowl);
  ASSERT_EQ(seen.size(), 7u);
  // defaults; the start (4, 0.5), the optimum; a ×2, a ÷2, b ×2, b ÷2 from it (all worse); the
  // pass without a move halves the step: a ×√2.
  const std::vector<std::pair<double, double>> expect = {{1, 1}, {4, 0.5}, {8, 0.5}, {2, 0.5}, {4, 1}, {4, 0.25},
                                                         {4 * std::sqrt(2.0), 0.5}};
  for (std::size_t i = 0; i < expect.size(); ++i) {
    EXPECT_NEAR(seen[i].at("a"), expect[i].first, 1e-12) << "evaluation " << i + 1;
    EXPECT_NEAR(seen[i].at("b"), expect[i].second, 1e-12) << "evaluation " << i + 1;
    EXPECT_EQ(seen[i].count("c"), 0u);
  }
  EXPECT_DOUBLE_EQ(s.best_cost(), 0.0);
  EXPECT_DOUBLE_EQ(s.default_cost(), 5.0);
  // a worse start is evaluated and left: the search walks from the defaults as without it
  CoordinateSearch w({"a", "b"}, 3, {{{"a", 0.25}}});
  const std::vector<GainPoint> w_seen = run_search(w, bowl);
  ASSERT_EQ(w_seen.size(), 3u);
  EXPECT_DOUBLE_EQ(w_seen[1].at("a"), 0.25);
  EXPECT_DOUBLE_EQ(w_seen[2].at("a"), 2.0);
  EXPECT_DOUBLE_EQ(w_seen[2].at("b"), 1.0);
  EXPECT_THROW(CoordinateSearch({"a"}, 3, {{{"a", 0.0}}}), std::invalid_argument);
}

TEST(AdoptTune, StepHalvesOnTheLogScaleAfterAPassWithoutAMove) {
  CoordinateSearch s({"a"}, 5);
  std::vector<double> a;
  while (const auto p = s.next()) {
    a.push_back(p->at("a"));
    s.report(std::abs(std::log2(p->at("a"))));  // the defaults are the optimum
  }
  ASSERT_EQ(a.size(), 5u);
  EXPECT_DOUBLE_EQ(a[1], 2.0);
  EXPECT_DOUBLE_EQ(a[2], 0.5);
  EXPECT_NEAR(a[3], std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(a[4], 1.0 / std::sqrt(2.0), 1e-12);
}

TEST(AdoptTune, CostIsMeanOfMmPlusMradAndAFallCosts200) {
  EXPECT_DOUBLE_EQ(tuning_cost({{false, 0.002, 0.003}, {true, 0.0, 0.0}}), (5.0 + 200.0) / 2.0);
}

TEST(AdoptCases, KirinScaleGivesKirinsCasesAndEveryRobotsAreDisjoint) {
  const CaseScale kirin;  // 50 kg, 0.38 m, bound 150 kg → masses × 0.8
  const auto t = tuning_cases(kirin), e = evaluation_cases(kirin);
  ASSERT_EQ(t.size(), 8u);
  ASSERT_EQ(e.size(), 13u);
  EXPECT_DOUBLE_EQ(t[0].mass_kg, 32.0);
  EXPECT_DOUBLE_EQ(e[5].mass_kg, 120.0);
  CaseScale small{12.5, 0.3, 20.0};
  const auto ts = tuning_cases(small), es = evaluation_cases(small);
  EXPECT_NEAR(ts[3].mass_kg, 130.0 * 0.8 * 20.0 / 150.0, 1e-3);
  EXPECT_NEAR(ts[5].pushes[0].force_W_N.y(), -100.0 * 12.5 / 50.0, 0.01);
  EXPECT_NEAR(es[1].offset_B_m.x(), 0.05 * 0.3 / 0.38, 1e-4);
  // no evaluation case repeats a tuning case's (mass, offset, speed, heading)
  std::set<std::tuple<double, double, double, double, double>> tuning;
  for (const TrotCase& c : ts) tuning.insert({c.mass_kg, c.offset_B_m.x(), c.offset_B_m.y(), c.speed_mps, c.yaw_rad});
  for (const TrotCase& c : es)
    EXPECT_EQ(tuning.count({c.mass_kg, c.offset_B_m.x(), c.offset_B_m.y(), c.speed_mps, c.yaw_rad}), 0u) << c.name;
}

TEST(AdoptCases, ScenariosParseWithTheCasesPayloadGainsAndPushes) {
  const std::string robot = std::string(PINNPC_SOURCE_DIR) + "/models/revolute/revolute.xml";
  const CaseScale scale{12.453, 0.30, 18.0};
  const TrotCase c = evaluation_cases(scale)[8];  // one push
  for (const Variant& v : variants()) {
    CaseRun run;
    run.robot = robot;
    run.gains = {{v.gains[0], 2.0}};
    const Scenario sc = parse_scenario(ConfigNode::from_string(scenario_yaml(v, c, run), "adopt.yaml"));
    EXPECT_NEAR(sc.payload.mass_kg, c.mass_kg, 1e-9) << v.name;
    EXPECT_NEAR(sc.duration, v.trot_start_s + 10.0, 1e-9) << v.name;
    ASSERT_EQ(sc.pushes.size(), 1u) << v.name;
    EXPECT_NEAR(sc.pushes[0].time, v.trot_start_s + c.pushes[0].after_trot_start_s, 1e-9);
    EXPECT_EQ(sc.estimator, "kf");
    EXPECT_NEAR(sc.reference.ramp_time, 0.5, 1e-12);
  }
  EXPECT_EQ(point_key({{"kd", 4.0}, {"kp", 0.5}}), "kd4_kp0.5");
  EXPECT_EQ(point_key({}), "defaults");
}
