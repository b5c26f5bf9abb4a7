// Seeds of `pinnpc reproduce` (docs/reproduce.md "Seeds"): the seeded plan, the t and bootstrap
// intervals against values computed by hand, and the `seeds` block of metrics.json.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "experiments/campaigns/campaign.hpp"
#include "experiments/campaigns/statistics.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;
namespace fs = std::filesystem;

namespace {

const std::string kSeededCampaign =
    "title: test\n"
    "method: opi\n"
    "baseline: acql\n"
    "controllers:\n"
    "  acql: acql\n"
    "  opi: {name: opi-pinnpc, predictor: pinn}\n"
    "scenario:\n"
    "  robot: models/kirin/kirin.xml\n"
    "  duration: 5.0\n"
    "  seed: 7\n"
    "cases:\n"
    "  - {name: m25, mass: 25.0}\n"
    "  - {name: m50, mass: 50.0}\n"
    "sets:\n"
    "  paper: [m25, m50]\n"
    "headline: m25\n"
    "video: {controller: opi, case: m25, file: opi-25kg.mp4}\n";

Campaign parse_seeded(const std::string& text) { return parse_campaign(ConfigNode::from_string(text, "c.yaml"), text); }

}  // namespace

TEST(CampaignSeeds, SeedKRunsUnderSeedKFolderWithItsModelAndTheScenarioSeedAdvanced) {
  const Campaign c = parse_seeded(kSeededCampaign);
  const std::string m1 = "models/pinn/kirin-default.h5";
  EXPECT_EQ(seed_model_file(m1, 1), m1);
  EXPECT_EQ(seed_model_file(m1, 3), "models/pinn/kirin-default-seed3.h5");
  // Other shipped models stand in for seeds 2 and 3 (a plan's scenarios name existing files).
  const std::string m3 = "models/pinn/kirin-residual-100kg.h5";
  const auto plan = plan_campaign(c, {m1, "models/pinn/kirin-default-contact.h5", m3});
  ASSERT_EQ(plan.size(), 3u * 2u * 2u + 1u);  // seeds × controllers × cases, one identify run
  // Seed 1's runs are those of a campaign without seeds (same names, same scenarios).
  const auto one = plan_campaign(c, m1);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(plan[i].name, one[i].name);
    EXPECT_EQ(plan[i].scenario_yaml, one[i].scenario_yaml);
    EXPECT_EQ(plan[i].seed, 1);
  }
  EXPECT_EQ(plan[4].name, "seed2/acql/m25");
  EXPECT_EQ(plan[4].seed, 2);
  EXPECT_EQ(plan[11].name, "seed3/opi/m50");
  EXPECT_EQ(plan[12].name, "identify/m25");
  EXPECT_NE(plan[4].scenario_yaml.find("\nseed: 8\n"), std::string::npos) << plan[4].scenario_yaml;
  EXPECT_NE(plan[11].scenario_yaml.find("\nseed: 9\n"), std::string::npos);
  EXPECT_NE(plan[11].scenario_yaml.find(fs::absolute(m3).lexically_normal().string()), std::string::npos);
  int videos = 0;
  for (const auto& j : plan) videos += j.video ? 1 : 0;
  EXPECT_EQ(videos, 1);  // seed 1's only
  // Without a `seed` key the scenario default (1) is advanced.
  std::string text = kSeededCampaign;
  text.erase(text.find("  seed: 7\n"), 10);
  const auto unseeded = plan_campaign(parse_seeded(text), {m1, m1});
  EXPECT_EQ(unseeded[0].scenario_yaml.find("seed:"), std::string::npos);
  EXPECT_NE(unseeded[4].scenario_yaml.find("\nseed: 2\n"), std::string::npos);
  // A label that would collide with a seed folder is refused.
  std::string bad = kSeededCampaign;
  bad.replace(bad.find("  acql: acql\n"), 13, "  seed2: acql\n");
  EXPECT_THROW(parse_seeded(bad), InputError);
}

// seeded_models: a controller naming its own PINN runs its sibling STEM-seedK.h5 for seed K
// (kirin-paper-onpolicy-seed2.h5 ships); one not listed runs its named file for every seed; the
// list takes only labels of controllers that name a model.
TEST(CampaignSeeds, SeededModelsRunTheirOwnModelsSiblings) {
  std::string text = kSeededCampaign;
  const std::string own = "models/pinn/kirin-paper-onpolicy.h5", fixed = "models/pinn/kirin-multigait.h5";
  text.replace(text.find("  opi: {name: opi-pinnpc, predictor: pinn}\n"), 42,
               "  opi: {name: opi-pinnpc, predictor: pinn}\n  paper: {name: opi-pinnpc, model: " + own +
                   "}\n  mg: {name: opi-pinnpc, model: " + fixed + "}\nseeded_models: [paper]\n");
  const Campaign c = parse_seeded(text);
  ASSERT_EQ(c.seeded_models, std::vector<std::string>{"paper"});
  const std::string m1 = "models/pinn/kirin-default.h5";
  const auto plan = plan_campaign(c, {m1, "models/pinn/kirin-default-seed2.h5"});
  const auto scenario_of = [&](const std::string& name) {
    for (const auto& j : plan)
      if (j.name == name) return j.scenario_yaml;
    ADD_FAILURE() << name;
    return std::string();
  };
  const auto abs = [](const std::string& f) { return fs::absolute(f).lexically_normal().string(); };
  EXPECT_NE(scenario_of("paper/m25").find(abs(own)), std::string::npos);
  EXPECT_NE(scenario_of("seed2/paper/m25").find(abs("models/pinn/kirin-paper-onpolicy-seed2.h5")), std::string::npos);
  EXPECT_NE(scenario_of("seed2/mg/m25").find(abs(fixed)), std::string::npos);
  EXPECT_NE(scenario_of("seed2/opi/m25").find(abs("models/pinn/kirin-default-seed2.h5")), std::string::npos);
  for (const auto& [bad, why] : std::vector<std::pair<std::string, std::string>>{
           {"seeded_models: [opi]", "expected controllers that name their PINN (model:), got 'opi'"},
           {"seeded_models: [acql]", "expected controllers that name their PINN (model:), got 'acql'"},
           {"seeded_models: [nope]", "expected labels of `controllers`, got 'nope'"}}) {
    std::string t = text;
    t.replace(t.find("seeded_models: [paper]"), 22, bad);
    try {
      parse_seeded(t);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_EQ(e.field(), "seeded_models");
    }
  }
}

TEST(CampaignSeeds, StudentTIntervalMatchesHandComputedValues) {
  EXPECT_NEAR(student_t_975(4), 2.7764, 1e-4);
  EXPECT_NEAR(student_t_975(40), 2.0211, 1e-3);  // exact 2.02108
  EXPECT_NEAR(student_t_975(120), 1.9799, 1e-3);  // exact 1.97993
  // x = 1..5: mean 3, s = sqrt(2.5), half width 2.7764 * sqrt(2.5 / 5).
  const auto i = t_interval({1, 2, 3, 4, 5});
  ASSERT_TRUE(i.has_value());
  EXPECT_DOUBLE_EQ(i->mean, 3.0);
  EXPECT_NEAR(i->hi - 3.0, 2.7764 * std::sqrt(0.5), 1e-4);
  EXPECT_NEAR(3.0 - i->lo, 2.7764 * std::sqrt(0.5), 1e-4);
  EXPECT_FALSE(t_interval({1.0}).has_value());
  EXPECT_FALSE(t_interval({1.0, NAN}).has_value());
}

TEST(CampaignSeeds, BootstrapOfAConstantDifferenceIsThatDifferenceAndOfNoiseCoversItsMean) {
  // a − b = 0.5 in every seed and case: every resample gives 0.5.
  const std::vector<std::vector<double>> b = {{1, 2}, {3, 4}, {5, 6}, {7, 8}, {9, 10}};
  std::vector<std::vector<double>> a = b;
  for (auto& row : a)
    for (double& x : row) x += 0.5;
  const auto d = bootstrap_interval(a, b, mean_difference);
  ASSERT_TRUE(d.has_value());
  EXPECT_DOUBLE_EQ(d->mean, 0.5);
  EXPECT_NEAR(d->lo, 0.5, 1e-12);
  EXPECT_NEAR(d->hi, 0.5, 1e-12);
  // Seed differences −1, 0, 1, 2, 3 (one case): the interval lies inside [−1, 3] and holds the mean 1.
  const std::vector<std::vector<double>> base = {{0}, {0}, {0}, {0}, {0}};
  const std::vector<std::vector<double>> moved = {{-1}, {0}, {1}, {2}, {3}};
  const auto e = bootstrap_interval(moved, base, mean_difference);
  ASSERT_TRUE(e.has_value());
  EXPECT_DOUBLE_EQ(e->mean, 1.0);
  EXPECT_GE(e->lo, -1.0);
  EXPECT_LT(e->lo, 1.0);
  EXPECT_GT(e->hi, 1.0);
  EXPECT_LE(e->hi, 3.0);
  // The same draws for the same seed: deterministic.
  const auto again = bootstrap_interval(moved, base, mean_difference);
  EXPECT_EQ(again->lo, e->lo);
  EXPECT_EQ(again->hi, e->hi);
  // Ratio of means: a = 2 b everywhere.
  std::vector<std::vector<double>> twice = b;
  for (auto& row : twice)
    for (double& x : row) x *= 2.0;
  const auto r = bootstrap_interval(twice, b, ratio_of_means);
  EXPECT_DOUBLE_EQ(r->mean, 2.0);
  EXPECT_NEAR(r->lo, 2.0, 1e-12);
  EXPECT_FALSE(bootstrap_interval({{1}}, {{2}}, mean_difference).has_value());  // one seed
}

TEST(CampaignSeeds, StatisticsBlockHasEverySeedsMeansAndTheMethodsLeadOnlyWhereTheIntervalsExcludeZero) {
  const Campaign c = parse_seeded(kSeededCampaign);
  std::vector<nlohmann::json> runs;
  // opi is 1 mm below acql in position in every seed (a lead); in orientation ±, no lead.
  for (int s = 1; s <= 5; ++s)
    for (const char* cs : {"m25", "m50"})
      for (const char* k : {"acql", "opi"}) {
        const bool opi = std::string(k) == "opi";
        const double p = 0.004 + 0.0002 * s - (opi ? 0.001 : 0.0);
        const double o = 0.008 + (opi ? (s % 2 ? 0.001 : -0.001) : 0.0);
        nlohmann::json run = {{"kind", "sim"}, {"controller", k}, {"case", cs}, {"seed", s}, {"fell", s == 3 && !opi},
                              {"rmse_position_m", p}, {"rmse_orientation_rad", o}};
        // opi loses tracking on m50 in seed 4; a run without the key (written before it existed) counts as not
        if (opi) run["lost_tracking"] = s == 4 && std::string(cs) == "m50";
        runs.push_back(run);
      }
  const nlohmann::json st = seed_statistics(c, runs, 5);
  EXPECT_EQ(st["count"], 5);
  const auto& set = st["sets"]["paper"];
  EXPECT_NEAR(set["controllers"]["acql"]["position"]["mean"].get<double>(), 0.0046, 1e-12);
  EXPECT_EQ(set["controllers"]["acql"]["position"]["per_seed"].size(), 5u);
  EXPECT_EQ(set["controllers"]["acql"]["falls"], 2);
  EXPECT_EQ(set["controllers"]["acql"]["lost_tracking"], 0);
  EXPECT_EQ(set["controllers"]["opi"]["lost_tracking"], 1);
  EXPECT_EQ(set["controllers"]["opi"]["falls"], 0);
  const auto& p = set["method_vs"]["acql"]["position"];
  EXPECT_NEAR(p["difference"].get<double>(), -0.001, 1e-12);
  EXPECT_EQ(p["lead"], "method");
  EXPECT_NEAR(p["ratio"].get<double>(), 0.0036 / 0.0046, 1e-12);
  const auto& o = set["method_vs"]["acql"]["orientation"];
  EXPECT_EQ(o["lead"], "none");
  EXPECT_LT(o["difference_bootstrap_ci95"][0].get<double>(), 0.0);
  EXPECT_GT(o["difference_bootstrap_ci95"][1].get<double>(), 0.0);
  EXPECT_FALSE(set["method_vs"].contains("opi"));
  EXPECT_EQ(st["by_case"]["m50"]["method_vs"]["acql"]["position"]["lead"], "method");
  runs.pop_back();
  EXPECT_THROW(seed_statistics(c, runs, 5), std::logic_error);
}
