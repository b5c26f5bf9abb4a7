// The named case sets (experiments/campaigns/case_sets.hpp, configs/cases/*.yaml): what the
// binary embeds is the shipped files, and a campaign's `cases: {set: NAME, trot_start: S}` runs
// the same scenarios as the cases written out by hand.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "common/yaml_util.hpp"
#include "experiments/campaigns/campaign.hpp"
#include "experiments/campaigns/case_sets.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kHead =
    "title: test\n"
    "method: opi\n"
    "baseline: acql\n"
    "controllers:\n"
    "  acql: acql\n"
    "  opi: {name: opi-pinnpc, predictor: srb-rk4}\n"
    "scenario:\n"
    "  robot: models/kirin/kirin.xml\n"
    "  duration: 13.5\n"
    "  identification: {enabled: true, max_time: 3.0}\n"
    "  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}\n";

const std::string kTail = "sets:\n  paper: [h01_m25_fast]\nheadline: h01_m25_fast\n";

// A campaign of kHead, then `cases`, then kTail.
Campaign parse_cases(const std::string& text) {
  const std::string all = text + kTail;
  return parse_campaign(ConfigNode::from_string(all, "c.yaml"), all);
}

std::string cases_error_of(const std::string& text) {
  try {
    parse_cases(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CaseSets, TheBinaryEmbedsTheShippedFiles) {
  EXPECT_EQ(case_set_names(), (std::vector<std::string>{"hard", "standard", "tuning"}));
  for (const std::string& name : case_set_names())
    EXPECT_EQ(case_set_text(name), read(std::string(PINNPC_SOURCE_DIR) + "/configs/cases/" + name + ".yaml")) << name;
  EXPECT_EQ(case_set("standard").size(), 16u);
  EXPECT_EQ(case_set("hard").size(), 10u);
  EXPECT_EQ(case_set("tuning").size(), 8u);
  const TrotCase& h07 = find_case("hard", "h07_m75_yaw1.5_2push");
  EXPECT_DOUBLE_EQ(h07.mass_kg, 75.0);
  EXPECT_EQ(h07.offset_B_m, Eigen::Vector2d(0.0, -0.04));
  EXPECT_DOUBLE_EQ(h07.speed_mps, 0.3);
  EXPECT_DOUBLE_EQ(h07.yaw_rad, 1.5);
  ASSERT_EQ(h07.pushes.size(), 2u);
  EXPECT_DOUBLE_EQ(h07.pushes[1].after_trot_start_s, 7.0);
  EXPECT_EQ(h07.pushes[1].force_W_N, Eigen::Vector2d(0.0, -120.0));
  EXPECT_DOUBLE_EQ(h07.pushes[0].duration_s, 0.15);
  EXPECT_THROW(find_case("hard", "nope"), std::out_of_range);
  EXPECT_THROW(case_set("nope"), InputError);
}

TEST(CaseSets, ACampaignSetRunsTheScenariosOfTheCasesWrittenOut) {
  // three hard cases as a campaign writes them by hand (pushes at 3.5 s + their time after the trot start)
  const Campaign written = parse_cases(
      kHead +
      "cases:\n"
      "  - {name: h01_m25_fast, mass: 25.0, scenario: {reference: {speed: 0.3, height: 0.38, pitch: -0.05, yaw: 2.95}}}\n"
      "  - {name: h04_m60_yaw-1.5_fast, mass: 60.0, com_offset: [-0.04, 0.04, 0.0], scenario: {reference: {speed: 0.3, "
      "height: 0.38, pitch: -0.05, yaw: -1.5}}}\n"
      "  - {name: h07_m75_yaw1.5_2push, mass: 75.0, com_offset: [0.0, -0.04, 0.0], scenario: {reference: {speed: 0.3, "
      "height: 0.38, pitch: -0.05, yaw: 1.5}, events: [{time: 6.5, type: push, force: [60, 0, 0.0], duration: 0.15}, "
      "{time: 10.5, type: push, force: [0, -120, 0.0], duration: 0.2}]}}\n");
  const Campaign from_set = parse_cases(kHead + "cases: {set: hard, trot_start: 3.5}\n");
  ASSERT_EQ(from_set.cases.size(), 10u);
  const auto plan_w = plan_campaign(written, "");
  const auto plan_s = plan_campaign(from_set, "");
  int compared = 0;
  for (const CampaignJob& w : plan_w) {
    for (const CampaignJob& s : plan_s) {
      if (s.name != w.name) continue;
      const Scenario a = parse_scenario(ConfigNode::from_string(w.scenario_yaml, "w.yaml"));
      const Scenario b = parse_scenario(ConfigNode::from_string(s.scenario_yaml, "s.yaml"));
      EXPECT_EQ(a.payload.mass_kg, b.payload.mass_kg) << w.name;
      EXPECT_EQ(a.payload.com_offset_B, b.payload.com_offset_B) << w.name;
      EXPECT_EQ(a.reference.speed, b.reference.speed) << w.name;
      EXPECT_EQ(a.reference.yaw, b.reference.yaw) << w.name;
      EXPECT_EQ(a.reference.height, b.reference.height) << w.name;
      EXPECT_EQ(a.reference.pitch, b.reference.pitch) << w.name;
      EXPECT_EQ(a.duration, b.duration) << w.name;
      ASSERT_EQ(a.pushes.size(), b.pushes.size()) << w.name;
      for (std::size_t i = 0; i < a.pushes.size(); ++i) {
        EXPECT_EQ(a.pushes[i].time, b.pushes[i].time) << w.name;
        EXPECT_EQ(a.pushes[i].duration, b.pushes[i].duration) << w.name;
        EXPECT_EQ(a.pushes[i].force_W, b.pushes[i].force_W) << w.name;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 7);  // 2 controllers × 3 cases, and the identify run of the headline
  // another trot start moves the pushes only
  const Campaign later = parse_cases(kHead + "cases: {set: hard, trot_start: 4.0}\n");
  const Scenario h07 = parse_scenario(ConfigNode::from_string(plan_campaign(later, "")[6].scenario_yaml, "s.yaml"));
  ASSERT_EQ(h07.pushes.size(), 2u);
  EXPECT_DOUBLE_EQ(h07.pushes[0].time, 7.0);
  EXPECT_EQ(cases_error_of(kHead + "cases: {set: nope}\n"),
            "c.yaml: cases.set: expected a case set of configs/cases (hard, standard, tuning), got 'nope'");
  EXPECT_EQ(cases_error_of(kHead + "cases: {set: hard, trot_start: -1}\n").rfind("c.yaml: cases.trot_start: ", 0), 0u);
  EXPECT_EQ(cases_error_of(kHead + "cases: {set: hard, colour: red}\n").rfind("c.yaml: cases.colour: ", 0), 0u)
      << cases_error_of(kHead + "cases: {set: hard, colour: red}\n");
}
