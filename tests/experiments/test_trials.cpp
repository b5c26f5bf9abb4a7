// The trials config, its draws and plan (src/experiments/campaigns/trials.{hpp,cpp}, docs/trials.md).
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "experiments/campaigns/trials.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

const std::string kConfig =
    "robot: models/kirin/kirin.xml\n"
    "trials: 50\n"
    "seed: 3\n"
    "controllers: [acql, {name: opi-pinnpc, predictor: srb-rk4}]\n"
    "duration: 13.0\n"
    "payload: {mass: [25, 225], com_offset_xy: [-0.06, 0.06]}\n"
    "reference: {speed: [0.0, 0.3], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}\n"
    "pushes: {count: [0, 2], force: [0, 150], duration: [0.1, 0.2]}\n"
    "payload_change: {probability: 0.3, mass: [0, 150]}\n"
    "noise: true\n"
    "estimator: kf\n"
    "terrain: {type: rough, height: 0.03}\n";

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return pos == std::string::npos ? s : s.replace(pos, from.size(), to);
}

TrialsConfig config(const std::string& text = kConfig) {
  return parse_trials_config(ConfigNode::from_string(text, "t.yaml"), text);
}

}  // namespace

TEST(Trials, DrawsStayWithinTheRangesAndDependOnSeedAndIndexOnly) {
  const TrialsConfig c = config();
  ASSERT_EQ(c.controllers.size(), 2u);
  EXPECT_EQ(c.controllers[1].value_yaml, "{name: opi-pinnpc, predictor: srb-rk4}");
  EXPECT_EQ(c.controllers[1].label, "c1-opi-pinnpc");
  EXPECT_DOUBLE_EQ(c.event_window.lo, 4.0);
  EXPECT_DOUBLE_EQ(c.event_window.hi, 12.0);
  int changes = 0, pushes = 0;
  double mass_min = 1e9, mass_max = -1e9;
  for (int t = 0; t < c.trials; ++t) {
    const TrialDraw d = draw_trial(c, t);
    EXPECT_GE(d.mass, 25.0);
    EXPECT_LE(d.mass, 225.0);
    EXPECT_LE(std::abs(d.com_x), 0.06);
    EXPECT_LE(std::abs(d.com_y), 0.06);
    EXPECT_GE(d.speed, 0.0);
    EXPECT_LE(d.speed, 0.3);
    EXPECT_LE(std::abs(d.yaw), 3.14);
    EXPECT_DOUBLE_EQ(d.height, 0.38);
    EXPECT_DOUBLE_EQ(d.pitch, -0.05);
    EXPECT_LE(d.pushes.size(), 2u);
    for (const TrialPush& p : d.pushes) {
      EXPECT_GE(p.time, 4.0);
      EXPECT_LE(p.time, 12.0);
      EXPECT_LE(std::hypot(p.fx, p.fy), 150.01);
      EXPECT_GE(p.duration, 0.1);
      EXPECT_LE(p.duration, 0.2);
    }
    pushes += static_cast<int>(d.pushes.size());
    if (d.change) {
      ++changes;
      EXPECT_GE(d.change_time, 4.0);
      EXPECT_LE(d.change_mass, 150.0);
    }
    mass_min = std::min(mass_min, d.mass);
    mass_max = std::max(mass_max, d.mass);
    const TrialDraw again = draw_trial(c, t);
    EXPECT_EQ(again.mass, d.mass);
    EXPECT_EQ(again.seed, d.seed);
    EXPECT_EQ(again.pushes.size(), d.pushes.size());
  }
  // 50 trials: about 30 % with a change, about one push each, masses over the range.
  EXPECT_GT(changes, 5);
  EXPECT_LT(changes, 28);
  EXPECT_GT(pushes, 25);
  EXPECT_LT(pushes, 75);
  EXPECT_LT(mass_min, 60.0);
  EXPECT_GT(mass_max, 190.0);
  // Another index, another draw; another number of trials or controllers: the same draw.
  EXPECT_NE(draw_trial(c, 0).mass, draw_trial(c, 1).mass);
  const TrialsConfig fewer = config(replace_once(replace_once(kConfig, "trials: 50", "trials: 7"),
                                             "controllers: [acql, {name: opi-pinnpc, predictor: srb-rk4}]",
                                             "controllers: [cmpc]"));
  EXPECT_EQ(draw_trial(fewer, 4).mass, draw_trial(c, 4).mass);
  EXPECT_EQ(draw_trial(fewer, 4).yaw, draw_trial(c, 4).yaw);
  // Another seed, another campaign.
  const TrialsConfig other = config(replace_once(kConfig, "seed: 3", "seed: 4"));
  EXPECT_NE(draw_trial(other, 4).mass, draw_trial(c, 4).mass);
}

TEST(Trials, PlanIsTrialMajorAndItsScenariosHoldTheDraw) {
  const TrialsConfig c = config();
  const std::vector<CampaignJob> plan = plan_trials(c);  // parses every scenario (logic_error otherwise)
  ASSERT_EQ(plan.size(), 100u);
  EXPECT_EQ(plan[0].name, "c0-acql/t0000");
  EXPECT_EQ(plan[1].name, "c1-opi-pinnpc/t0000");
  EXPECT_EQ(plan[99].name, "c1-opi-pinnpc/t0049");
  for (int t = 0; t < c.trials; ++t) {
    const TrialDraw d = draw_trial(c, t);
    const Scenario s = parse_scenario(ConfigNode::from_string(plan[2 * t].scenario_yaml, "s.yaml"));
    EXPECT_NEAR(s.payload.mass_kg, d.mass, 1e-9);
    EXPECT_NEAR(s.reference.yaw, d.yaw, 1e-9);
    EXPECT_EQ(s.seed, d.seed);
    EXPECT_EQ(s.terrain.type, "rough");
    EXPECT_EQ(s.terrain.seed, d.seed);  // a new ground per trial
    EXPECT_EQ(s.estimator, "kf");
    EXPECT_DOUBLE_EQ(s.noise.joint_torque, 0.02);
    EXPECT_EQ(s.pushes.size(), d.pushes.size());
    EXPECT_EQ(s.payload_events.size(), d.change ? 1u : 0u);
    EXPECT_EQ(s.identification.continuous, d.change);  // a change is only followed with continuous identification
    // Every controller of a trial runs the same draw.
    EXPECT_EQ(plan[2 * t].scenario_yaml.substr(plan[2 * t].scenario_yaml.find("duration:")),
              plan[2 * t + 1].scenario_yaml.substr(plan[2 * t + 1].scenario_yaml.find("duration:")));
  }
}

// A run that stays up but leaves its reference by more than lost_tracking_m counts as lost
// tracking: 0.1 m on Kirin (0.38 m standing), scaled by the standing height on another robot.
TEST(Trials, LostTrackingThresholdScalesWithTheRobotAndIsValidated) {
  EXPECT_DOUBLE_EQ(config().lost_tracking_m, 0.1);
  EXPECT_DOUBLE_EQ(config(kConfig + "lost_tracking: 0.05\n").lost_tracking_m, 0.05);
  EXPECT_THROW(config(kConfig + "lost_tracking: 0\n"), InputError);
  const TrialsConfig r = config("robot: models/revolute/revolute.xml\ntrials: 2\ncontrollers: [acql]\nduration: 13.0\n");
  EXPECT_NEAR(r.lost_tracking_m, 0.1 * r.height.lo / 0.38, 1e-12);  // the height range defaults to its standing height
  EXPECT_LT(r.lost_tracking_m, 0.1);
}

// The realism draws (docs/robustness.md "Trials") come after every other one: a config that adds
// them draws the same payloads, references, pushes and changes (its ideal twin), and each drawn
// value is in its range and in the run's scenario.
TEST(Trials, RealismDrawsLeaveTheOtherDrawsAndReachTheScenario) {
  const std::string realistic = replace_once(
      kConfig, "payload: {mass: [25, 225], com_offset_xy: [-0.06, 0.06]}\n",
      "payload: {mass: [25, 225], com_offset_xy: [-0.06, 0.06], com_offset_z: [0.05, 0.25], box_scale: [0.5, 1.5],\n"
      "          motion: {probability: 0.5, fraction: [0.2, 0.6], range: [0.02, 0.08]}}\n"
      "profile: realistic\n"
      "ground_friction: [0.4, 1.2]\n"
      "actuators: {lag: 0.005}\n"
      "mismatch: {torso_mass: [-0.1, 0.1], leg_length: [-0.005, 0.005], motor_strength: [-0.1, 0.1]}\n");
  const TrialsConfig ideal = config(), real = config(realistic);
  EXPECT_FALSE(ideal.realism());
  EXPECT_TRUE(real.realism());
  int moving = 0, sloshing = 0;
  for (int t = 0; t < 50; ++t) {
    const TrialDraw a = draw_trial(ideal, t), b = draw_trial(real, t);
    EXPECT_EQ(a.mass, b.mass);
    EXPECT_EQ(a.com_x, b.com_x);
    EXPECT_EQ(a.yaw, b.yaw);
    EXPECT_EQ(a.pushes.size(), b.pushes.size());
    EXPECT_EQ(a.change_mass, b.change_mass);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.com_z, 0.0);
    EXPECT_EQ(a.friction, 0.0);
    EXPECT_EQ(a.motion, "none");
    EXPECT_GE(b.com_z, 0.05);
    EXPECT_LE(b.com_z, 0.25);
    EXPECT_GE(b.friction, 0.4);
    EXPECT_LE(b.friction, 1.2);
    EXPECT_GE(b.box(0), 0.5 * 0.4 - 1e-4);
    EXPECT_LE(b.box(2), 1.5 * 0.2 + 1e-4);
    for (const double v : b.mm_motor_strength) EXPECT_LE(std::abs(v), 0.1);
    EXPECT_EQ(b.mm_leg_mass, 0.0);  // a range not given: 0
    moving += b.motion != "none";
    sloshing += b.motion == "slosh";
    // The scenario carries every drawn value.
    const CampaignController& k = real.controllers[1];
    const Scenario s = parse_scenario(ConfigNode::from_string(trial_scenario(real, b, k), "s.yaml"));
    EXPECT_EQ(s.profile, "realistic");
    EXPECT_EQ(s.payload.com_offset_B.z(), b.com_z);
    EXPECT_EQ(s.terrain.friction, b.friction);
    EXPECT_EQ(s.actuators.lag_s, 0.005);
    EXPECT_EQ(s.actuators.command_delay_ticks, 1);  // the profile's, the given key kept
    EXPECT_EQ(s.mismatch.torso_mass, b.mm_torso_mass);
    EXPECT_EQ(s.mismatch.leg_length_m, b.mm_leg_length);
    EXPECT_EQ(s.mismatch.motor_strength(11), b.mm_motor_strength[11]);
    EXPECT_EQ(s.payload.motion.type == sim::PayloadMotion::Type::none, b.motion == "none");
    if (b.motion != "none") EXPECT_EQ(s.payload.motion.fraction, b.motion_fraction);
    EXPECT_EQ(s.noise.imu_gyro, 0.0055);  // noise: true over the profile's
    EXPECT_GT(s.noise.imu_gyro_bias, 0.0);  // the profile's bias kept
  }
  EXPECT_GT(moving, 10);
  EXPECT_LT(moving, 40);
  EXPECT_GT(sloshing, 0);
  EXPECT_LT(sloshing, moving);
}
