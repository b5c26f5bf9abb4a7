#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "locomotion/gait_scheduler.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

namespace {
constexpr int LF = 0, RF = 1, LH = 2, RH = 3;

// Independent model of the duty-0.5 trot: half-periods alternate between the pair LF+RH
// (even half-periods after the start) and the pair RF+LH standing.
bool expected_trot_stance(int leg, double t, double t_start, double period) {
  if (t < t_start) return true;
  const long half = static_cast<long>(std::floor((t - t_start) / (0.5 * period)));
  const bool pair_a = (leg == LF || leg == RH);
  return (half % 2 == 0) == pair_a;
}

GaitSettings trot(double period, double duty, double t_start) {
  GaitSettings s;
  s.type = GaitType::trot;
  s.period = period;
  s.duty = duty;
  s.t_start = t_start;
  return s;
}
}  // namespace

TEST(GaitScheduler, TrotContactSequenceMatchesDiagonalPairs) {
  const GaitScheduler g(trot(0.4, 0.5, 1.0));
  int switches = 0;
  bool prev = true;
  for (double t = 0.0005; t < 4.0; t += 0.001) {
    for (int leg = 0; leg < kNumLegs; ++leg)
      ASSERT_EQ(g.stance(leg, t), expected_trot_stance(leg, t, 1.0, 0.4)) << "leg " << leg << " t " << t;
    EXPECT_EQ(g.stance(LF, t), g.stance(RH, t));
    EXPECT_EQ(g.stance(RF, t), g.stance(LH, t));
    if (t >= 1.0) {
      EXPECT_NE(g.stance(LF, t), g.stance(RF, t));
    }
    if (g.stance(LF, t) != prev) ++switches;
    prev = g.stance(LF, t);
  }
  // LF lifts off at 1.2 and then switches every 0.2 s: at 1.2, 1.4, …, 3.8, 14 times.
  EXPECT_EQ(switches, 14);
  EXPECT_DOUBLE_EQ(g.stance_duration(), 0.2);
  EXPECT_DOUBLE_EQ(g.swing_duration(), 0.2);
}

TEST(GaitScheduler, PhasesAndRemainingTimes) {
  const GaitScheduler g(trot(0.4, 0.5, 1.0));
  const LegPhase lf = g.leg_phase(LF, 1.05), rf = g.leg_phase(RF, 1.05);
  EXPECT_TRUE(lf.stance);
  EXPECT_NEAR(lf.cycle, 0.125, 1e-12);
  EXPECT_NEAR(lf.phase, 0.25, 1e-12);
  EXPECT_NEAR(lf.remaining, 0.15, 1e-12);
  EXPECT_FALSE(rf.stance);
  EXPECT_NEAR(rf.cycle, 0.625, 1e-12);
  EXPECT_NEAR(rf.phase, 0.25, 1e-12);
  EXPECT_NEAR(rf.remaining, 0.15, 1e-12);
  // Late in the second cycle: LF in swing at 3/4 of it.
  const LegPhase lf2 = g.leg_phase(LF, 1.0 + 0.4 + 0.2 + 0.15);
  EXPECT_FALSE(lf2.stance);
  EXPECT_NEAR(lf2.phase, 0.75, 1e-9);
  EXPECT_NEAR(lf2.remaining, 0.05, 1e-9);
  // Phase grows linearly within a swing: dφ/dt = 1 / T_swing.
  const double t1 = 1.23, t2 = 1.31;
  EXPECT_NEAR(g.leg_phase(LF, t2).phase - g.leg_phase(LF, t1).phase, (t2 - t1) / 0.2, 1e-12);
}

TEST(GaitScheduler, AllStanceBeforeStartAndFirstSwitches) {
  const GaitScheduler g(trot(0.4, 0.5, 1.0));
  for (double t : {-1.0, 0.0, 0.5, 0.9999}) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegPhase lp = g.leg_phase(leg, t);
      EXPECT_TRUE(lp.stance);
      EXPECT_EQ(lp.phase, 0.0);
      EXPECT_EQ(lp.cycle, 0.0);
    }
  }
  EXPECT_FALSE(g.running(0.99));
  EXPECT_TRUE(g.running(1.0));
  // At t = 0.5: RF and LH lift off at the start (0.5 s away), LF and RH half a period later.
  EXPECT_NEAR(g.leg_phase(RF, 0.5).remaining, 0.5, 1e-12);
  EXPECT_NEAR(g.leg_phase(LH, 0.5).remaining, 0.5, 1e-12);
  EXPECT_NEAR(g.leg_phase(LF, 0.5).remaining, 0.7, 1e-12);
  EXPECT_NEAR(g.leg_phase(RH, 0.5).remaining, 0.7, 1e-12);
  // At the start itself, RF begins its swing at phase 0.
  const LegPhase rf = g.leg_phase(RF, 1.0);
  EXPECT_FALSE(rf.stance);
  EXPECT_EQ(rf.phase, 0.0);
  EXPECT_TRUE(g.stance(LF, 1.0));
}

TEST(GaitScheduler, StartTimeCanBeMoved) {
  GaitScheduler g(trot(0.4, 0.5, 0.0));
  EXPECT_FALSE(g.stance(RF, 0.1));
  g.set_start_time(2.0);
  EXPECT_EQ(g.start_time(), 2.0);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_TRUE(g.stance(leg, 1.9));
  EXPECT_FALSE(g.stance(RF, 2.05));
  EXPECT_FALSE(g.stance(LH, 2.05));
  EXPECT_TRUE(g.stance(LF, 2.05));
  EXPECT_TRUE(g.stance(RH, 2.05));
}

TEST(GaitScheduler, DutyAboveHalfHasFourLegStancePhases) {
  const GaitScheduler g(trot(0.5, 0.6, 0.0));
  EXPECT_DOUBLE_EQ(g.stance_duration(), 0.3);
  EXPECT_NEAR(g.swing_duration(), 0.2, 1e-15);
  int all = 0, n = 0, lf_stance = 0;
  for (double t = 0.00025; t < 5.0; t += 0.0005, ++n) {
    bool every = true;
    for (int leg = 0; leg < kNumLegs; ++leg) every = every && g.stance(leg, t);
    all += every;
    lf_stance += g.stance(LF, t);
  }
  // Double support twice per cycle, each (duty − 0.5) of the cycle: 20 % of the time.
  EXPECT_NEAR(static_cast<double>(all) / n, 0.2, 1e-3);
  EXPECT_NEAR(static_cast<double>(lf_stance) / n, 0.6, 1e-3);
}

TEST(GaitScheduler, StandIsAlwaysStance) {
  GaitSettings s;
  s.type = GaitType::stand;
  const GaitScheduler g(s);
  for (double t : {-1.0, 0.0, 0.3, 10.0}) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegPhase lp = g.leg_phase(leg, t);
      EXPECT_TRUE(lp.stance);
      EXPECT_TRUE(std::isinf(lp.remaining));
    }
  }
  EXPECT_FALSE(g.running(10.0));
  EXPECT_TRUE(std::isinf(g.stance_duration()));
  EXPECT_EQ(g.swing_duration(), 0.0);
  ContactSchedule cs;
  g.contact_schedule(1.0, 0.03, 10, cs);
  for (int k = 0; k < 10; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_TRUE(cs(k, leg));
}

TEST(GaitScheduler, HorizonTableAtASwitch) {
  // LF leaves stance at t = 0.2. From t0 = 0.191 with dt = 0.03, step 0 is [0.191, 0.221).
  GaitSettings s = trot(0.4, 0.5, 0.0);
  ContactSchedule start, mid;
  GaitScheduler(s).contact_schedule(0.191, 0.03, 10, start);
  s.sampling = HorizonSampling::step_midpoint;
  GaitScheduler(s).contact_schedule(0.191, 0.03, 10, mid);
  ASSERT_EQ(start.N, 10);
  EXPECT_DOUBLE_EQ(start.t0, 0.191);
  EXPECT_DOUBLE_EQ(start.dt, 0.03);
  // Step starts 0.191 + 0.03 k: LF stance at k = 0 (0.191), swing for k = 1..6 (0.221..0.371),
  // stance again from k = 7 (0.401). Midpoints 0.206 + 0.03 k: swing for k = 0..6.
  const bool lf_start[10] = {true, false, false, false, false, false, false, true, true, true};
  const bool lf_mid[10] = {false, false, false, false, false, false, false, true, true, true};
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(start(k, LF), lf_start[k]) << k;
    EXPECT_EQ(mid(k, LF), lf_mid[k]) << k;
    EXPECT_EQ(start(k, RH), lf_start[k]);
    EXPECT_EQ(start(k, RF), !lf_start[k]);
    EXPECT_EQ(mid(k, LH), !lf_mid[k]);
  }
}

TEST(GaitScheduler, HorizonTableAroundSwitchesMatchesPointQueries) {
  for (const HorizonSampling sampling : {HorizonSampling::step_start, HorizonSampling::step_midpoint}) {
    GaitSettings s = trot(0.4, 0.5, 0.5);
    s.sampling = sampling;
    const GaitScheduler g(s);
    const double shift = sampling == HorizonSampling::step_midpoint ? 0.5 : 0.0;
    ContactSchedule cs;
    for (double t0 = 0.4; t0 < 1.4; t0 += 0.0037) {
      g.contact_schedule(t0, 0.03, 10, cs);
      for (int k = 0; k < cs.N; ++k)
        for (int leg = 0; leg < kNumLegs; ++leg)
          ASSERT_EQ(cs(k, leg), expected_trot_stance(leg, t0 + (k + shift) * 0.03, 0.5, 0.4))
              << "t0 " << t0 << " k " << k << " leg " << leg;
      if (sampling == HorizonSampling::step_start) {
        for (int leg = 0; leg < kNumLegs; ++leg) ASSERT_EQ(cs(0, leg), g.stance(leg, t0));
      }
    }
  }
}

TEST(GaitScheduler, HorizonLengthIsClamped) {
  const GaitScheduler g(trot(0.4, 0.5, 0.0));
  ContactSchedule cs;
  g.contact_schedule(0.0, 0.01, kMaxHorizon + 20, cs);
  EXPECT_EQ(cs.N, kMaxHorizon);
  g.contact_schedule(0.0, 0.01, -3, cs);
  EXPECT_EQ(cs.N, 0);
}

TEST(GaitScheduler, ValidateNamesTheField) {
  GaitSettings s;
  s.duty = 1.0;
  try {
    s.validate();
    FAIL() << "duty 1.0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "GaitSettings: duty: expected a fraction in (0, 1), got 1");
  }
  s = GaitSettings{};
  s.period = -0.4;
  EXPECT_THROW(GaitScheduler{s}, InputError);
}

TEST(GaitScheduler, SettingsFromScenarioConfig) {
  const GaitSettings s = gait_settings_from_config(
      ConfigNode::from_string("gait: {type: trot, period: 0.5, duty: 0.6}", "scn.yaml").child("gait"));
  EXPECT_EQ(s.type, GaitType::trot);
  EXPECT_DOUBLE_EQ(s.period, 0.5);
  EXPECT_DOUBLE_EQ(s.duty, 0.6);
  EXPECT_EQ(gait_settings_from_config(ConfigNode::from_string("gait: {type: stand}", "scn.yaml").child("gait")).type,
            GaitType::stand);

  auto error = [](const std::string& yaml) {
    try {
      gait_settings_from_config(ConfigNode::from_string(yaml, "scn.yaml").child("gait"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("gait: {type: gallop}"),
            "scn.yaml: gait.type: expected stand, trot, pace, bound or walk, got 'gallop'");
  EXPECT_EQ(error("gait: {type: walk, duty: 0.7}"),
            "scn.yaml: gait.duty: expected a fraction in [0.75, 1) for walk, got 0.7");
  EXPECT_EQ(error("gait: {type: trot, duty: 1.5}"), "scn.yaml: gait.duty: expected a fraction in (0, 1), got 1.5");
  EXPECT_EQ(error("gait: {type: trot, period: 0}"), "scn.yaml: gait.period: expected a period > 0 s, got 0");
  EXPECT_NE(error("gait: {type: trot, dutty: 0.5}").find("dutty"), std::string::npos);
}

// ---- pace, bound, walk ----------------------------------------------------------------------

namespace {

GaitSettings gait(GaitType type, double period, double duty, double t_start) {
  GaitSettings s = default_gait_settings(type);
  s.period = period;
  s.duty = duty;
  s.t_start = t_start;
  return s;
}

// Independent model of a two-beat gait: pair A stands during [0, duty T) of each cycle, pair B
// during [T/2, T/2 + duty T) (mod T), after t_start; every leg stands before.
bool expected_pair_stance(bool pair_a, double t, double t_start, double period, double duty) {
  if (t < t_start) return true;
  double c = std::fmod((t - t_start) / period + (pair_a ? 0.0 : 0.5), 1.0);
  return c < duty;
}

// The walk's lift-off order LH, LF, RH, RF, a quarter period apart; with duty 0.75 each leg
// swings during the quarter after its lift-off: LH first at t_start.
int expected_walk_swing_leg(double t, double t_start, double period) {
  const int quarter = static_cast<int>(std::floor((t - t_start) / (0.25 * period))) % 4;
  constexpr int order[4] = {LH, LF, RH, RF};
  return order[quarter];
}

}  // namespace

TEST(GaitScheduler, NamesAndDefaultsPerGait) {
  for (GaitType t : {GaitType::stand, GaitType::trot, GaitType::pace, GaitType::bound, GaitType::walk}) {
    ASSERT_TRUE(gait_type_from_string(to_string(t)).has_value()) << to_string(t);
    EXPECT_EQ(*gait_type_from_string(to_string(t)), t);
    const GaitSettings d = default_gait_settings(t);
    EXPECT_EQ(d.type, t);
    EXPECT_NO_THROW(d.validate());
    EXPECT_GE(d.duty, min_duty(t));
  }
  EXPECT_FALSE(gait_type_from_string("gallop").has_value());
  EXPECT_FALSE(gait_type_from_string("Trot").has_value());
  // The trot's defaults are GaitSettings{}'s (the shared trotting defaults).
  EXPECT_DOUBLE_EQ(default_gait_settings(GaitType::trot).period, GaitSettings{}.period);
  EXPECT_DOUBLE_EQ(default_gait_settings(GaitType::trot).duty, GaitSettings{}.duty);
  EXPECT_DOUBLE_EQ(default_gait_settings(GaitType::pace).period, 0.25);
  EXPECT_DOUBLE_EQ(default_gait_settings(GaitType::pace).duty, 0.6);
  EXPECT_DOUBLE_EQ(default_gait_settings(GaitType::bound).period, 0.25);
  EXPECT_DOUBLE_EQ(default_gait_settings(GaitType::bound).duty, 0.7);
  EXPECT_DOUBLE_EQ(default_gait_settings(GaitType::walk).period, 0.8);
  EXPECT_DOUBLE_EQ(default_gait_settings(GaitType::walk).duty, 0.75);
  EXPECT_DOUBLE_EQ(min_duty(GaitType::walk), 0.75);
  EXPECT_DOUBLE_EQ(min_duty(GaitType::pace), 0.0);
}

TEST(GaitScheduler, PaceMovesLateralPairsTogether) {
  for (double duty : {0.5, 0.6}) {
    const GaitScheduler g(gait(GaitType::pace, 0.25, duty, 1.0));
    for (double t = 0.0005; t < 3.0; t += 0.001) {
      // left pair LF+LH is pair A, the right pair RF+RH pair B
      ASSERT_EQ(g.stance(LF, t), expected_pair_stance(true, t, 1.0, 0.25, duty)) << t;
      ASSERT_EQ(g.stance(LH, t), expected_pair_stance(true, t, 1.0, 0.25, duty)) << t;
      ASSERT_EQ(g.stance(RF, t), expected_pair_stance(false, t, 1.0, 0.25, duty)) << t;
      ASSERT_EQ(g.stance(RH, t), expected_pair_stance(false, t, 1.0, 0.25, duty)) << t;
      if (t >= 1.0 && duty == 0.5) ASSERT_NE(g.stance(LF, t), g.stance(RF, t)) << t;
    }
  }
  // The right pair lifts off first, (duty − 0.5) T after the start.
  const GaitScheduler g(gait(GaitType::pace, 0.25, 0.6, 1.0));
  EXPECT_NEAR(g.leg_phase(RF, 1.0).remaining, 0.025, 1e-12);
  EXPECT_NEAR(g.leg_phase(RH, 1.0).remaining, 0.025, 1e-12);
  EXPECT_NEAR(g.leg_phase(LF, 1.0).remaining, 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(g.stance_duration(), 0.15);
  EXPECT_NEAR(g.swing_duration(), 0.1, 1e-15);
}

TEST(GaitScheduler, BoundMovesFrontAndRearPairsTogether) {
  for (double duty : {0.5, 0.7}) {
    const GaitScheduler g(gait(GaitType::bound, 0.25, duty, 0.5));
    int rear_only = 0, front_only = 0, all = 0, n = 0;
    for (double t = 0.50025; t < 3.0; t += 0.0005, ++n) {
      ASSERT_EQ(g.stance(LF, t), expected_pair_stance(true, t, 0.5, 0.25, duty)) << t;
      ASSERT_EQ(g.stance(RF, t), expected_pair_stance(true, t, 0.5, 0.25, duty)) << t;
      ASSERT_EQ(g.stance(LH, t), expected_pair_stance(false, t, 0.5, 0.25, duty)) << t;
      ASSERT_EQ(g.stance(RH, t), expected_pair_stance(false, t, 0.5, 0.25, duty)) << t;
      const bool f = g.stance(LF, t), h = g.stance(LH, t);
      rear_only += !f && h;
      front_only += f && !h;
      all += f && h;
    }
    // Each pair alone for (1 − duty) of the cycle, all four for 2 duty − 1.
    EXPECT_NEAR(static_cast<double>(front_only) / n, 1.0 - duty, 2e-3);
    EXPECT_NEAR(static_cast<double>(rear_only) / n, 1.0 - duty, 2e-3);
    EXPECT_NEAR(static_cast<double>(all) / n, 2.0 * duty - 1.0, 2e-3);
  }
  // With duty 0.5 the rear pair lifts off at the start.
  const GaitScheduler g(gait(GaitType::bound, 0.25, 0.5, 0.5));
  EXPECT_FALSE(g.stance(LH, 0.5));
  EXPECT_FALSE(g.stance(RH, 0.5));
  EXPECT_TRUE(g.stance(LF, 0.5));
}

TEST(GaitScheduler, WalkSwingsOneLegAtATimeInTheOrderLhLfRhRf) {
  const GaitScheduler g(gait(GaitType::walk, 0.8, 0.75, 1.0));
  for (double t = 1.0005; t < 5.0; t += 0.001) {
    int swinging = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) swinging += !g.stance(leg, t);
    ASSERT_EQ(swinging, 1) << t;
    ASSERT_FALSE(g.stance(expected_walk_swing_leg(t, 1.0, 0.8), t)) << t;
  }
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_TRUE(g.stance(leg, 0.9995));
  EXPECT_DOUBLE_EQ(g.stance_duration(), 0.6);
  EXPECT_NEAR(g.swing_duration(), 0.2, 1e-15);
  // Above 0.75 the swings no longer abut: four-leg support between them, never two in swing.
  const GaitScheduler slow(gait(GaitType::walk, 1.0, 0.8, 0.0));
  int none = 0, n = 0;
  for (double t = 0.00025; t < 4.0; t += 0.0005, ++n) {
    int swinging = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) swinging += !slow.stance(leg, t);
    ASSERT_LE(swinging, 1) << t;
    none += swinging == 0;
  }
  EXPECT_NEAR(static_cast<double>(none) / n, 1.0 - 4 * 0.2, 2e-3);
  // Below 0.75 two legs would swing at once: rejected.
  GaitSettings bad = gait(GaitType::walk, 0.8, 0.7, 0.0);
  try {
    bad.validate();
    FAIL() << "walk duty 0.7 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "GaitSettings: duty: expected a fraction in [0.75, 1) for walk, got 0.7");
  }
  EXPECT_THROW(GaitScheduler{bad}, InputError);
}

TEST(GaitScheduler, HorizonTablesOfTheNewGaitsMatchPointQueries) {
  // The MPC's planned contacts over its horizon come from the same schedule for every gait.
  for (GaitType type : {GaitType::pace, GaitType::bound, GaitType::walk}) {
    GaitSettings s = default_gait_settings(type);
    s.t_start = 0.5;
    s.sampling = HorizonSampling::step_midpoint;
    const GaitScheduler g(s);
    ContactSchedule cs;
    int swing_steps = 0;
    for (double t0 = 0.3; t0 < 2.0; t0 += 0.0071) {
      g.contact_schedule(t0, 0.03, 10, cs);
      for (int k = 0; k < cs.N; ++k)
        for (int leg = 0; leg < kNumLegs; ++leg) {
          ASSERT_EQ(cs(k, leg), g.stance(leg, t0 + (k + 0.5) * 0.03)) << to_string(type) << " " << t0;
          swing_steps += !cs(k, leg);
        }
    }
    EXPECT_GT(swing_steps, 0) << to_string(type);
  }
}

TEST(GaitScheduler, SettingsFromConfigTakeEachGaitsDefaults) {
  auto read = [](const std::string& yaml) {
    return gait_settings_from_config(ConfigNode::from_string(yaml, "scn.yaml").child("gait"));
  };
  const GaitSettings pace = read("gait: {type: pace}");
  EXPECT_EQ(pace.type, GaitType::pace);
  EXPECT_DOUBLE_EQ(pace.period, 0.25);
  EXPECT_DOUBLE_EQ(pace.duty, 0.6);
  const GaitSettings walk = read("gait: {type: walk, period: 1.2}");
  EXPECT_EQ(walk.type, GaitType::walk);
  EXPECT_DOUBLE_EQ(walk.period, 1.2);
  EXPECT_DOUBLE_EQ(walk.duty, 0.75);
  const GaitSettings bound = read("gait: {type: bound, duty: 0.55}");
  EXPECT_DOUBLE_EQ(bound.period, 0.25);
  EXPECT_DOUBLE_EQ(bound.duty, 0.55);
}
