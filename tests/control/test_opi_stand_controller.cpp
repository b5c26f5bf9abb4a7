// The identification-phase controller (control/opi_stand_controller.hpp) on the MuJoCo
// robot: its foot-force feed-forward realizes the estimated weight and the auxiliary law.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "control/opi_stand_controller.hpp"
#include "sim/simulator.hpp"
#include "support/robot_fixture.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::control::OpiStandController;
using pinnpc::control::OpiStandSettings;

namespace {
using pinnpc::test_support::kKirinModel;

struct StandRun {
  double mass = 0.0, offset_err = 0.0, max_tilt = 0.0;
};

StandRun stand(bool feedforward) {
  const Vec3 offset(-0.05, 0.03, 0.0);
  test_support::Robot rig(2.95, 75.0, offset);
  OpiStandSettings st;
  st.feedforward = feedforward;
  OpiStandController c(rig.sim.description(), st);
  StandRun r;
  // Until the phase is done (its last efforts applied) or 3 s.
  rig.run(c, 3.0, [&](closed_loop::LoopTick& t) {
    const Vec3 rpy = rpy_from_quat(t.m.quat_WB);
    if (t.m.t > 0.5) r.max_tilt = std::max(r.max_tilt, std::max(std::abs(rpy.x()), std::abs(rpy.y())));
    return c.done() ? closed_loop::LoopControl::step_and_stop : closed_loop::LoopControl::next;
  });
  r.mass = c.identifier().payload_mass();
  r.offset_err = (c.identifier().estimate().p_BP_B - offset).head<2>().norm();
  return r;
}

}  // namespace

TEST(OpiStandController, FeedForwardCarriesTheEstimatedWeightAndTheAuxiliaryMoment) {
  test_support::Robot rig(1.0, 50.0, Vec3(0.05, 0.0, 0.0));
  sim::Simulator& s = rig.sim;
  const RobotDescription& d = s.description();
  OpiStandController c(d);
  rig.run(c, 0.8);
  Vec12 tau;
  const RobotMeasurement& m = s.measure();
  c.step(m, tau);
  const ident::PayloadIdentifier& id = c.identifier();
  const Input& F = c.telemetry().u_cmd;
  Vec3 sum = Vec3::Zero(), moment = Vec3::Zero();
  const Vec3 c_W = id.R_WB() * d.com_B;
  for (int l = 0; l < kNumLegs; ++l) {
    sum += F.segment<3>(3 * l);
    moment += (m.p_WF[l] - m.p_WB - c_W).cross(Vec3(F.segment<3>(3 * l)));
  }
  EXPECT_NEAR(sum.z(), (d.mass_total + id.payload_mass()) * kGravity, 1e-6);
  EXPECT_LT(sum.head<2>().norm(), 1e-12);
  const Eigen::AngleAxisd e(id.R_WB() * rotation_from_rpy(Vec3(0, 0, 1.0)).transpose());
  const Vec3 target = id.inertia_W() * id.auxiliary_control(e.angle() * e.axis());
  EXPECT_LT((moment.head<2>() - target.head<2>()).norm(), 1e-6);
  // At 0.8 s the laws already compensate most (1 − e^{−1.7·0.8} ≈ 74 %) of the payload's
  // moment, m_p g |offset − com_B| ≈ 26 N·m.
  EXPECT_GT(target.head<2>().norm(), 0.6 * 50.0 * kGravity * (0.05 - d.com_B.x()));
}

TEST(OpiStandController, FeedForwardKeepsTheTorsoLevelerWithTheSameEstimates) {
  const StandRun with = stand(true), without = stand(false);
  EXPECT_NEAR(with.mass, 75.0, 0.02 * 75.0);
  EXPECT_NEAR(without.mass, 75.0, 0.02 * 75.0);
  EXPECT_LT(with.offset_err, 0.01);
  EXPECT_LT(without.offset_err, 0.01);
  EXPECT_LT(with.max_tilt, without.max_tilt);
}

TEST(OpiStandController, SettingsAreValidated) {
  sim::Simulator s(kKirinModel);
  OpiStandSettings st;
  st.ident.settle_window = 0.0;
  EXPECT_THROW(OpiStandController(s.description(), st), InputError);
  st = OpiStandSettings{};
  st.stand.kp.x() = -1.0;
  EXPECT_THROW(st.validate(), InputError);
}
