// metrics.json's motor_saturation (docs/outputs.md): shares of stance and swing leg-samples with
// a joint at its effort limit, per joint type, the force QP's bound, the largest demand, and the
// warning of `pinnpc sim`.
#include <gtest/gtest.h>

#include "experiments/scenario/metrics.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

TEST(MotorSaturation, CountsStanceSamplesAtTheLimitPerJointType) {
  const Vec12 limit = (Vec12() << 30, 30, 60, 30, 30, 60, 30, 30, 60, 30, 30, 60).finished();
  MotorSaturation s;
  // Tick 1: LF (stance) knee at −limit (clipped), RF (stance) inside, LH (swing) HAA at the
  // limit, RH (stance) HFE at +limit. Reported demand: LF knee 1.3, the bound share 0.95.
  Vec12 tau = Vec12::Zero();
  tau[2] = -60.0;
  tau[3] = 28.0;  // 0.933 of the limit: below 0.99 × 0.95
  tau[6] = 30.0;
  tau[10] = 30.0;
  Vec12 ratio = tau.cwiseAbs().cwiseQuotient(limit);
  ratio[2] = 1.3;
  s.add(tau, limit, {true, true, false, true}, ratio, 0.95);
  // Tick 2: all four in stance, none at the limit; RF HFE at 0.945 of its limit (within 1 % of
  // the bound); no effort ratio reported (bound share 0).
  tau.setZero();
  tau[4] = 0.945 * 30.0;
  s.add(tau, limit, {true, true, true, true}, Vec12::Zero(), 0.0);
  EXPECT_EQ(s.stance_samples(), 7u);
  EXPECT_DOUBLE_EQ(s.share(), 2.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.share_by_joint()[0], 0.0);
  EXPECT_DOUBLE_EQ(s.share_by_joint()[1], 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.share_by_joint()[2], 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.swing_share(), 1.0);
  const nlohmann::json j = s.to_json();
  EXPECT_EQ(j["stance_samples"].get<int>(), 7);
  EXPECT_DOUBLE_EQ(j["share_by_joint"]["KFE"].get<double>(), 1.0 / 7.0);
  // Reported: the 3 stance samples of tick 1, of which LF (1.3) and RH (1.0) at ≥ 0.99 × 0.95.
  EXPECT_DOUBLE_EQ(j["at_effort_bound_share"].get<double>(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(j["demand_max"].get<double>(), 1.3);

  MotorSaturation none;
  none.add(Vec12::Zero(), limit, {true, true, true, true}, Vec12::Zero(), 0.0);
  EXPECT_TRUE(none.to_json()["demand_max"].is_null());
  EXPECT_DOUBLE_EQ(none.to_json()["share"].get<double>(), 0.0);
}

TEST(MotorSaturation, WarnsAboveTheThreshold) {
  nlohmann::json m = {{"motor_saturation",
                       {{"share", 0.26}, {"share_by_joint", {{"HAA", 0.0}, {"HFE", 0.02}, {"KFE", 0.25}}}}}};
  const std::string w = motor_saturation_warning(m);
  EXPECT_NE(w.find("26.0 % of stance samples"), std::string::npos) << w;
  EXPECT_NE(w.find("KFE 25.0"), std::string::npos) << w;
  EXPECT_EQ(w.find('\n'), std::string::npos);
  m["motor_saturation"]["share"] = 0.05;
  EXPECT_EQ(motor_saturation_warning(m), "");
  EXPECT_EQ(motor_saturation_warning(nlohmann::json::object()), "");
}
