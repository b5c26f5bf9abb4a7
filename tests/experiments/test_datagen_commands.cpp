// Datagen's command randomization (experiments/datagen/datagen.hpp, docs/data.md "Excitation"):
// in-episode speed commands (excitation.speed_interval) drawn from their own stream, followed
// by the trot's reference; headings over the full circle.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/yaml_util.hpp"
#include "experiments/datagen/datagen.hpp"
#include "locomotion/gait_scheduler.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

const std::string kQuick = std::string(PINNPC_SOURCE_DIR) + "/configs/datagen/quick.yaml";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(DatagenCommands, SpeedChangesHaveTheirOwnStreamAndTheConfiguredSpacing) {
  DatagenConfig off = load_datagen_config(kQuick), on = off;
  on.duration = 10.0;
  off.duration = 10.0;
  on.excitation.speed_interval_s = {1.5, 3.0};
  for (int i = 0; i < 50; ++i) {
    const InstanceDraw a = draw_instance(off, i, 0), b = draw_instance(on, i, 0);
    EXPECT_TRUE(a.speed_changes.empty());
    // The other draws are those without changes.
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.yaw0, b.yaw0);
    EXPECT_EQ(a.speed, b.speed);
    EXPECT_EQ(a.pitch, b.pitch);
    EXPECT_EQ(a.pushes.back().force_W, b.pushes.back().force_W);
    ASSERT_GE(b.speed_changes.size(), 3u);  // 10 s / at most 3 s
    ASSERT_LE(b.speed_changes.size(), 6u);  // 10 s / at least 1.5 s
    double t = 0.0;
    for (const locomotion::SpeedChange& c : b.speed_changes) {
      EXPECT_GE(c.time - t, 1.5);
      EXPECT_LE(c.time - t, 3.0);
      EXPECT_LT(c.time, on.duration);
      EXPECT_GE(c.speed, 0.0);
      EXPECT_LE(c.speed, 0.3);
      t = c.time;
    }
    EXPECT_GT(on.duration - t, 0.0);
    EXPECT_EQ(draw_instance(on, i, 0).speed_changes.back().speed, b.speed_changes.back().speed);
  }
  // Written into the canonical configuration only when on.
  EXPECT_EQ(off.to_yaml().find("speed_interval"), std::string::npos);
  EXPECT_NE(on.to_yaml().find("speed_interval: [1.5, 3]"), std::string::npos);
}

TEST(DatagenCommands, TheTrotFollowsTheSpeedCommands) {
  DatagenConfig c = load_datagen_config(kQuick);
  c.duration = 3.0;
  c.identification.method = pinnpc::control::PayloadKnowledge::oracle;
  c.excitation.push_margin_s = 0.5;
  c.excitation.speed_interval_s = {1.0, 1.0};
  c.excitation.yaw_rad = {-M_PI, M_PI};
  const InstanceDraw d = draw_instance(c, 3, 0);
  ASSERT_EQ(d.speed_changes.size(), 2u);
  sim::Simulator simulator(c.robot_path);
  const InstanceOutcome o = simulate_instance(c, d, simulator);
  ASSERT_FALSE(o.fell);
  const pinn::InstanceRecord& r = o.record;
  // The reference speed of each sample is the command in effect (the reference starts within
  // a control tick of the record; ramp_time 0: steps), along the initial heading.
  for (std::size_t k = 0; k < r.samples(); ++k) {
    const double t = r.t[k] - r.record_start_s;
    if (std::abs(t - 1.0) < 0.02 || std::abs(t - 2.0) < 0.02) continue;
    const double want = t < 1.0 ? d.speed : t < 2.0 ? d.speed_changes[0].speed : d.speed_changes[1].speed;
    const double vx = r.x_ref[12 * k + 6], vy = r.x_ref[12 * k + 7];
    EXPECT_NEAR(vx * std::cos(d.yaw0) + vy * std::sin(d.yaw0), want, 1e-12) << "sample " << k;
    EXPECT_NEAR(-vx * std::sin(d.yaw0) + vy * std::cos(d.yaw0), 0.0, 1e-12);
  }
  // The robot follows: its mean forward speed over each last half second is near the command.
  for (int seg = 0; seg < 3; ++seg) {
    double v = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < r.samples(); ++k) {
      const double t = r.t[k] - r.record_start_s;
      if (t > seg + 0.5 && t < seg + 1.0) {
        v += r.x[12 * k + 6] * std::cos(d.yaw0) + r.x[12 * k + 7] * std::sin(d.yaw0);
        ++count;
      }
    }
    const double want = seg == 0 ? d.speed : d.speed_changes[static_cast<std::size_t>(seg - 1)].speed;
    EXPECT_NEAR(v / count, want, 0.1) << "segment " << seg;
  }
}

TEST(DatagenCommands, BadSpeedIntervalNamesTheFileAndKey) {
  const std::string dir = std::filesystem::path(kQuick).parent_path().string();
  std::ifstream f(kQuick);
  const std::string base((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto parse = [&](const std::string& value) {
    std::string text = base;
    const std::string margin = "push_margin: 0.5";
    text.replace(text.find(margin), margin.size(), margin + "\n  speed_interval: " + value);
    return error_of([&] { parse_datagen_config(ConfigNode::from_string(text, dir + "/bad.yaml")); });
  };
  EXPECT_EQ(parse("[2, 4]"), "(no error)");
  EXPECT_EQ(parse("0"), "(no error)");
  EXPECT_EQ(parse("[0, 4]"), dir + "/bad.yaml: excitation.speed_interval: expected 0 (one speed per instance) or a "
                                   "range with lo >= 0.1 s, got [0, 4]");
  EXPECT_EQ(parse("[4, 2]"), dir + "/bad.yaml: excitation.speed_interval: expected [lo, hi] with lo <= hi, got [4, 2]");
}

// Several gaits (`gaits:`): each instance draws one, uniformly, from its own stream — the other
// draws are a one-gait configuration's, and a replacement attempt keeps the instance's gait.
TEST(DatagenCommands, GaitsAreDrawnPerInstanceFromTheirOwnStream) {
  const DatagenConfig one = load_datagen_config(kQuick);
  DatagenConfig four = one;
  four.gaits.clear();
  for (const char* g : {"trot", "pace", "bound", "walk"}) {
    GaitConfig c;
    c.type = g;
    four.gaits.push_back(c);
  }
  std::array<int, 4> count{};
  for (int i = 0; i < 400; ++i) {
    const InstanceDraw a = draw_instance(one, i, 0), b = draw_instance(four, i, 0);
    EXPECT_EQ(a.gait, 0);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.speed, b.speed);
    EXPECT_EQ(a.payload.mass_kg, b.payload.mass_kg);
    EXPECT_EQ(a.pushes.back().force_W, b.pushes.back().force_W);
    ASSERT_GE(b.gait, 0);
    ASSERT_LT(b.gait, 4);
    EXPECT_EQ(draw_instance(four, i, 3).gait, b.gait);  // a replacement keeps the gait
    ++count[static_cast<std::size_t>(b.gait)];
  }
  for (int k = 0; k < 4; ++k) {  // binomial(400, 1/4): mean 100, σ 8.7
    EXPECT_GT(count[k], 65) << k;
    EXPECT_LT(count[k], 135) << k;
  }
  // The canonical text: one gait as before, several as a list.
  EXPECT_NE(one.to_yaml().find("gait: {type: trot, period: 0.4, duty: 0.5}\n"), std::string::npos);
  EXPECT_NE(four.to_yaml().find("gaits: [{type: trot, "), std::string::npos);
  EXPECT_NE(four.to_yaml().find("{type: walk, "), std::string::npos);
}

TEST(DatagenCommands, GaitsParseWithEachGaitsDefaultsAndBadOnesNameTheKey) {
  const std::string dir = std::filesystem::path(kQuick).parent_path().string();
  std::ifstream f(kQuick);
  const std::string base((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string line = "gait: {type: trot, period: 0.4, duty: 0.5}";
  const auto with = [&](const std::string& gaits, bool keep_gait) {
    std::string text = base;
    text.replace(text.find(line), line.size(), (keep_gait ? line + "\n" : std::string()) + gaits);
    return text;
  };
  const DatagenConfig c = parse_datagen_config(
      ConfigNode::from_string(with("gaits: [{type: pace}, {type: bound, period: 0.3}]", false), dir + "/g.yaml"));
  ASSERT_EQ(c.gaits.size(), 2u);
  const locomotion::GaitSettings pace = locomotion::default_gait_settings(locomotion::GaitType::pace);
  EXPECT_EQ(c.gaits[0].type, "pace");
  EXPECT_EQ(c.gaits[0].period, pace.period);
  EXPECT_EQ(c.gaits[0].duty, pace.duty);
  EXPECT_EQ(c.gaits[1].period, 0.3);
  const auto error = [&](const std::string& gaits, bool keep_gait) {
    return error_of([&] { parse_datagen_config(ConfigNode::from_string(with(gaits, keep_gait), dir + "/bad.yaml")); });
  };
  EXPECT_EQ(error("gaits: [{type: pace}]", true), dir + "/bad.yaml: gaits: expected either gait or gaits, got both");
  EXPECT_EQ(error("gaits: []", false), dir + "/bad.yaml: gaits: expected a list of gait mappings {type, period, duty}");
  const std::string hop = error("gaits: [{type: trot}, {type: hop}]", false);
  EXPECT_NE(hop.find(dir + "/bad.yaml: "), std::string::npos) << hop;
  EXPECT_NE(hop.find("type: expected stand, trot, pace, bound or walk, got 'hop'"), std::string::npos) << hop;
}

// A pace and a bound recorded: the instance says its gait, and the planned stance in its record
// is that gait's (pace: the legs of a side together; bound: the front pair and the hind pair).
TEST(DatagenCommands, ADrawnGaitIsTheOneRecorded) {
  DatagenConfig c = load_datagen_config(kQuick);
  c.duration = 2.0;
  c.identification.method = pinnpc::control::PayloadKnowledge::oracle;
  c.excitation.push_margin_s = 0.5;
  c.gaits.clear();
  for (const char* g : {"pace", "bound"}) {
    GaitConfig gc;
    gc.type = g;
    const locomotion::GaitSettings d = locomotion::default_gait_settings(*locomotion::gait_type_from_string(g));
    gc.period = d.period, gc.duty = d.duty;
    c.gaits.push_back(gc);
  }
  std::array<bool, 2> seen{};
  for (int i = 0; i < 8 && !(seen[0] && seen[1]); ++i) {
    const InstanceDraw d = draw_instance(c, i, 0);
    if (seen[static_cast<std::size_t>(d.gait)]) continue;
    seen[static_cast<std::size_t>(d.gait)] = true;
    sim::Simulator simulator(c.robot_path);
    const InstanceOutcome o = simulate_instance(c, d, simulator);
    ASSERT_FALSE(o.fell) << i;
    const pinn::InstanceRecord& r = o.record;
    EXPECT_EQ(r.gait, c.gaits[static_cast<std::size_t>(d.gait)].type);
    // legs LF, RF, LH, RH: pace pairs LF–LH and RF–RH, bound LF–RF and LH–RH
    const bool pace = r.gait == "pace";
    long same = 0, switches = 0;
    for (std::size_t k = 0; k < r.samples(); ++k) {
      const std::int64_t* s = &r.stance[4 * k];
      same += pace ? (s[0] == s[2] && s[1] == s[3]) : (s[0] == s[1] && s[2] == s[3]);
      if (k > 0) switches += s[0] != r.stance[4 * (k - 1)];
    }
    EXPECT_EQ(same, static_cast<long>(r.samples())) << r.gait;
    EXPECT_GE(switches, 4) << r.gait;  // it steps
  }
  EXPECT_TRUE(seen[0] && seen[1]);
}

// identification.max_time is read by one parser for a datagen config and a scenario: the same
// bounds, the same message.
TEST(DatagenCommands, IdentificationMaxTimeHasTheScenariosBounds) {
  const std::string dir = std::filesystem::path(kQuick).parent_path().string();
  std::ifstream f(kQuick);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string key = "max_time: 3.0";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "max_time: 0.05");
  EXPECT_EQ(error_of([&] { parse_datagen_config(ConfigNode::from_string(text, dir + "/bad.yaml")); }),
            dir + "/bad.yaml: identification.max_time: expected a number in [0.1, 60], got 0.05");
  const std::string scenario = "robot: models/kirin/kirin.xml\ncontroller: acql\nduration: 5\n"
                               "identification: {enabled: true, max_time: 0.05}\n";
  EXPECT_EQ(error_of([&] { parse_scenario(ConfigNode::from_string(scenario, "s.yaml")); }),
            "s.yaml: identification.max_time: expected a number in [0.1, 60], got 0.05");
  EXPECT_EQ(DatagenConfig{}.identification.max_time, IdentificationConfig{}.max_time);
  EXPECT_EQ(IdentificationConfig{}.max_time, ident::IdentificationSettings{}.max_time);
}
