// The `l1-mpc` controller (control/l1_mpc_controller.hpp) on the MuJoCo robot: the standard
// 50 kg case through the scenario factory and runner (no fall, RMSE within twice the measured
// figure, far better than cmpc with the same unknown payload), the adaptation absorbing the
// payload's weight during the stand phase, the MPC at 100 Hz, an allocation-free tick, and
// settings errors.
#include <gtest/gtest.h>

#include <cmath>

#include "hand_over_run.hpp"
#include "common/error.hpp"
#include "control/l1_mpc_controller.hpp"
#include "control/tuned_defaults.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"
#include "support/robot_fixture.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::control::L1MpcController;
using pinnpc::control::L1MpcSettings;

namespace {

using pinnpc::test_support::kTestYaw;
}  // namespace


// Standing (the gait type stand, all feet down, the reference still) for 2 s with 0 and with
// 75 kg unknown: the height stays within 2 mm of the reference, and the adaptation's vertical
// estimate carries what the nominal model lacks. With no payload its implied mass −m σ_f,z / g is
// the nominal model's own error as a mass (the SRB model of the whole robot on massless legs:
// a few kg); the payload adds its mass to it, to within 2 % — where cmpc without the payload sags
// by more than 1 cm (its CmpcController test).
TEST(L1MpcController, AdaptationCarriesAnUnknownPayloadWhileStanding) {
  double implied[2] = {0.0, 0.0};
  for (int i = 0; i < 2; ++i) {
    const double m_p = i == 0 ? 0.0 : 75.0;
    test_support::Robot rig(kTestYaw, m_p);
    L1MpcSettings s = control::default_l1_mpc_settings();
    s.locomotion.gait.type = locomotion::GaitType::stand;
    s.reference.speed = 0.0;
    L1MpcController c(rig.sim.description(), s);
    double z_err = 0.0;
    int n = 0;
    const auto observe = [&](closed_loop::LoopTick& t) {
      if (t.m.t >= 1.5) {
        z_err = std::max(z_err, std::abs(t.m.p_WB.z() - t.telemetry.x_ref(sx::p + 2)));
        implied[i] += t.telemetry.mass_est_kg;
        ++n;
      }
      return closed_loop::LoopControl::next;
    };
    ASSERT_FALSE(rig.run(c, 2.0, observe, test_support::torso_or_height_fall()).fell);
    implied[i] /= n;
    std::printf("standing with %.0f kg: implied mass %.2f kg, max height error %.4f m\n", m_p, implied[i], z_err);
    EXPECT_LT(z_err, 0.002) << m_p;
    EXPECT_EQ(c.mpc_failures(), 0);
  }
  EXPECT_LT(std::abs(implied[0]), 5.0);
  EXPECT_NEAR(implied[1] - implied[0], 75.0, 0.02 * 75.0);
}

// Stand phase then trot: the MPC exactly on the 100 Hz grid, the stance pattern, forces of the
// stance legs inside the pyramid, zero on the swing legs.
TEST(L1MpcController, StandsThenTrotsWithTheMpcAt100Hz) {
  test_support::Robot rig(kTestYaw, 50.0, Vec3(0.05, 0.0, 0.0));
  L1MpcController c(rig.sim.description(), control::default_l1_mpc_settings());
  EXPECT_FALSE(c.identifies_payload());
  int updates = 0, k = 0;
  const auto observe = [&](closed_loop::LoopTick& t) {
    const control::ControllerTelemetry& tel = t.telemetry;
    if (tel.mpc_ms >= 0.0) {
      ++updates;
      EXPECT_EQ(k % 10, 0) << "MPC update off the 100 Hz grid at tick " << k;
    }
    EXPECT_EQ(tel.tracking, k >= 500) << k;
    int stance = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Vec3 F = tel.u_cmd.segment<3>(3 * leg);
      if (tel.stance[leg]) {
        ++stance;
        EXPECT_GE(F.z(), c.settings().mpc.fz_min - 1.0);
        EXPECT_LE(std::hypot(F.x(), F.y()), std::sqrt(2.0) * c.settings().mpc.mu * F.z() + 1.0);
      } else {
        EXPECT_EQ(F, Vec3::Zero());
      }
    }
    EXPECT_EQ(stance, k < 500 ? 4 : 2) << k;
    ++k;
    return closed_loop::LoopControl::next;
  };
  ASSERT_FALSE(rig.run(c, 2.0, observe, test_support::torso_or_height_fall()).fell);
  EXPECT_NEAR(c.trot_start_time(), 0.5, 1e-8);
  EXPECT_EQ(updates, 200);
  EXPECT_EQ(c.mpc_updates(), 200);
  EXPECT_EQ(c.mpc_failures(), 0);
}

// Every tick from the first after reset(): the stand phase, lift-offs, touchdowns, MPC updates,
// the adaptation's update and predictor.
TEST(L1MpcController, StepAllocatesNothing) {
  test_support::Robot rig(kTestYaw, 50.0, Vec3(0.05, 0.0, 0.0));
  L1MpcController c(rig.sim.description(), control::default_l1_mpc_settings());
  c.reset(rig.sim.measure());
  Vec12 tau;
  long allocations = 0;
  for (int k = 0; k < 1500; ++k) {
    const RobotMeasurement& m = rig.sim.measure();
    {
      test_support::AllocationCounter counter;
      c.step(m, tau);
      allocations += counter.count();
    }
    rig.sim.step(tau);
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(c.mpc_updates(), 150);
}

TEST(L1MpcController, BadSettingsAreInputErrors) {
  sim::Simulator sim(test_support::kRobotModel);
  auto field_of = [&](const L1MpcSettings& s) {
    return test_util::error_field([&] { L1MpcController c(sim.description(), s); });
  };
  L1MpcSettings s;
  EXPECT_EQ(field_of(s), "none");
  s.mpc_decimation = 0;
  EXPECT_EQ(field_of(s), "mpc_decimation");
  s = L1MpcSettings{};
  s.adaptation.cutoff[2] = 0.0;
  EXPECT_EQ(field_of(s), "cutoff[2]");
  s = L1MpcSettings{};
  s.locomotion.stand_time = -1.0;
  EXPECT_EQ(field_of(s), "stand_time");
  s = L1MpcSettings{};
  s.mpc.mu = -0.2;
  EXPECT_EQ(field_of(s), "mu");
}
