// control::IdentifyThenTrot: what each payload knowledge gives at the start of the trot, and
// that the OPI phase holds the robot until the identifier is done (the closed-loop results of
// the phase are in the acql, opi-pinnpc and cmpc trot tests).
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "control/identify_then_trot.hpp"
#include "sim/simulator.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::control::IdentifyThenTrot;
using pinnpc::control::IdentifyThenTrotSettings;
using pinnpc::control::PayloadKnowledge;

namespace {
using pinnpc::test_support::kKirinModel;
}

TEST(IdentifyThenTrot, KnowledgeWithoutAPhaseTrotsAtOnce) {
  sim::Simulator s(kKirinModel);
  s.reset_standing(0.5);
  for (PayloadKnowledge k : {PayloadKnowledge::none, PayloadKnowledge::oracle, PayloadKnowledge::identified}) {
    IdentifyThenTrotSettings st;
    st.knowledge = k;
    st.identify = false;  // only matters for identified: ω̂ = 0 without the phase
    IdentifyThenTrot p(s.description(), st);
    p.set_oracle({40.0, Vec3(0.02, -0.01, 0.1)});
    p.reset(s.measure());
    EXPECT_TRUE(p.trotting());
    EXPECT_FALSE(p.identifies());
    EXPECT_DOUBLE_EQ(p.trot_start_time(), s.measure().t);
    const bool oracle = k == PayloadKnowledge::oracle;
    EXPECT_DOUBLE_EQ(p.payload().mass_kg, oracle ? 40.0 : 0.0);
    EXPECT_DOUBLE_EQ(p.payload().p_BP_B.x(), oracle ? 0.02 : 0.0);
    Vec12 tau = Vec12::Constant(7.0);
    control::ControllerTelemetry t;
    t.mass_est_kg = 3.0;
    EXPECT_EQ(p.step(s.measure(), tau, t), IdentifyThenTrot::Tick::trotting);
    EXPECT_EQ(tau, Vec12::Constant(7.0));  // the trot's torques and telemetry are the controller's
    EXPECT_DOUBLE_EQ(t.mass_est_kg, 3.0);
  }
  IdentifyThenTrot p(s.description(), IdentifyThenTrotSettings{});
  EXPECT_THROW(p.set_oracle({-1.0, Vec3::Zero()}), InputError);
}

TEST(IdentifyThenTrot, TheOpiPhaseIdentifiesThenHandsOver) {
  sim::Simulator s(kKirinModel);
  s.reset_standing(0.5);
  sim::PayloadSpec payload;
  payload.mass_kg = 60.0;
  payload.com_offset_B = Vec3(0.03, 0.0, 0.0);
  s.set_payload(payload);
  IdentifyThenTrotSettings st;  // identified, the phase on
  IdentifyThenTrot p(s.description(), st);
  p.reset(s.measure());
  EXPECT_FALSE(p.trotting());
  EXPECT_TRUE(p.identifies());
  Vec12 tau;
  control::ControllerTelemetry tel;
  int started = 0;
  double t_start = -1.0;
  for (int k = 0; k < 4000 && !p.trotting(); ++k) {
    const IdentifyThenTrot::Tick tick = p.step(s.measure(), tau, tel);
    EXPECT_FALSE(tel.tracking);
    if (tick == IdentifyThenTrot::Tick::started) {
      ++started;
      t_start = s.measure().t;
      break;
    }
    s.step(tau);
  }
  EXPECT_EQ(started, 1);
  EXPECT_TRUE(p.trotting());
  EXPECT_DOUBLE_EQ(p.trot_start_time(), t_start);
  EXPECT_LE(t_start, 0.5 + st.identification.ident.max_time + 1e-9);  // reset at 0.5 s
  EXPECT_NEAR(p.payload().mass_kg, 60.0, 0.02 * 60.0);
  EXPECT_NEAR(p.payload().p_BP_B.x(), 0.03, 0.01);
  EXPECT_DOUBLE_EQ(p.payload().mass_kg, std::max(0.0, p.identifier().payload_mass()));
  control::ControllerTelemetry t;
  p.fill_telemetry(t);
  EXPECT_DOUBLE_EQ(t.mass_est_kg, p.payload().mass_kg);
  EXPECT_TRUE(t.identification_done);
}
