// The cmpc controller on the simulator: stand phase then trot, MPC at 100 Hz, telemetry,
// the mass model, settings errors, and an allocation-free step().
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "control/cmpc_controller.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::control::CmpcController;
using pinnpc::control::CmpcSettings;

namespace {

using pinnpc::test_support::kKirinModel;
using pinnpc::test_support::kTestYaw;

struct Rig {
  sim::Simulator sim{kKirinModel};
  std::unique_ptr<CmpcController> c;
  explicit Rig(const CmpcSettings& s = {}, double payload = 0.0) {
    sim.reset_standing(kTestYaw);
    sim::PayloadSpec p;
    p.mass_kg = payload;
    sim.set_payload(p);
    c = std::make_unique<CmpcController>(sim.description(), s);
    c->set_payload({payload, Vec3::Zero()});
    c->reset(sim.measure());
  }
  // One control tick; returns the telemetry of it.
  const control::ControllerTelemetry& tick() {
    Vec12 tau;
    c->step(sim.measure(), tau);
    sim.step(tau);
    return c->telemetry();
  }
};

}  // namespace

TEST(CmpcController, StandsThenTrotsWithTheMpcAt100Hz) {
  Rig rig;
  const auto& d = rig.sim.description();
  EXPECT_NEAR(rig.c->trot_start_time(), 0.5, 1e-8);
  int updates = 0;
  int swing_ticks = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = rig.sim.time();
    const auto& tel = rig.tick();
    if (tel.mpc_ms >= 0.0) {
      ++updates;
      EXPECT_EQ(k % 10, 0) << "MPC update off the 100 Hz grid at tick " << k;
    }
    EXPECT_EQ(tel.tracking, k >= 500) << t;
    // The reference: start position, height, pitch −0.05, yaw of the start, forward along it.
    EXPECT_NEAR(tel.x_ref(sx::theta + 2), kTestYaw, 1e-12);
    EXPECT_NEAR(tel.x_ref(sx::theta + 1), -0.05, 1e-12);
    EXPECT_NEAR(tel.x_ref(sx::p + 2), 0.38, 1e-12);
    const double speed = k >= 500 ? 0.2 : 0.0;
    EXPECT_NEAR(tel.x_ref(sx::v), speed * std::cos(kTestYaw), 1e-12);
    EXPECT_NEAR(tel.x_ref(sx::v + 1), speed * std::sin(kTestYaw), 1e-12);
    int stance = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Vec3 F = tel.u_cmd.segment<3>(3 * leg);
      if (tel.stance[leg]) {
        ++stance;
        EXPECT_GE(F.z(), rig.c->settings().mpc.fz_min - 1.0);
        EXPECT_LE(std::hypot(F.x(), F.y()), std::sqrt(2.0) * rig.c->settings().mpc.mu * F.z() + 1.0);
      } else {
        ++swing_ticks;
        EXPECT_EQ(F, Vec3::Zero());
      }
    }
    EXPECT_EQ(stance, k < 500 ? 4 : 2) << t;
    // The estimate is the truth.
    EXPECT_LT((tel.x.segment<3>(sx::p) - rig.sim.qpos().head<3>()).norm(), 0.01);
  }
  EXPECT_EQ(updates, 200);
  EXPECT_EQ(rig.c->mpc_updates(), 200);
  EXPECT_EQ(rig.c->mpc_failures(), 0);
  EXPECT_EQ(swing_ticks, 2 * 1500);
  // It walked along the heading: about 0.2 m/s × 1.5 s.
  const Vec3 p = rig.sim.qpos().head<3>();
  const Vec3 heading(std::cos(kTestYaw), std::sin(kTestYaw), 0.0);
  EXPECT_NEAR(p.dot(heading), 0.3, 0.03);
  EXPECT_NEAR(p.z(), d.stand_height, 0.02);
}

TEST(CmpcController, MassModelSetsTheSupportedWeight) {
  // Standing with 50 kg: the stand-phase MPC forces carry the model's weight (robot only for
  // nominal, robot + payload for true); in both the first held forces are the model weight / 4.
  for (bool truth : {false, true}) {
    CmpcSettings s;
    s.payload.knowledge = truth ? pinnpc::control::PayloadKnowledge::oracle : pinnpc::control::PayloadKnowledge::none;
    s.locomotion.gait.type = locomotion::GaitType::stand;
    Rig rig(s, 50.0);
    const double m_model = rig.sim.description().mass_total + (truth ? 50.0 : 0.0);
    EXPECT_NEAR(rig.c->telemetry().u_cmd(2), m_model * kGravity / 4.0, 1e-9);
    EXPECT_DOUBLE_EQ(rig.c->telemetry().mass_est_kg, truth ? 50.0 : 0.0);
    double fz = 0.0, z_err = 0.0;
    for (int k = 0; k < 1500; ++k) {
      const auto& tel = rig.tick();
      if (k >= 1000) {
        for (int leg = 0; leg < kNumLegs; ++leg) fz += tel.u_cmd(3 * leg + 2) / 500.0;
        z_err += (tel.x(sx::p + 2) - tel.x_ref(sx::p + 2)) / 500.0;
      }
    }
    // The MPC's position feedback adds what the model lacks; the oracle needs little of it.
    const double weight = (rig.sim.description().mass_total + 50.0) * kGravity;
    EXPECT_NEAR(fz, weight, 0.02 * weight) << truth;
    if (truth) {
      EXPECT_LT(std::abs(z_err), 0.005);
    } else {
      EXPECT_LT(z_err, -0.01);  // a nominal model sags under the unknown payload
    }
  }
}

TEST(CmpcController, StepAllocatesNothing) {
  Rig rig(CmpcSettings{}, 25.0);
  Vec12 tau;
  long allocations = 0;
  for (int k = 0; k < 1500; ++k) {  // stand phase, then 1 s of trot with MPC updates
    const RobotMeasurement& m = rig.sim.measure();
    {
      test_support::AllocationCounter counter;
      rig.c->step(m, tau);
      allocations += counter.count();
    }
    rig.sim.step(tau);
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(rig.c->mpc_updates(), 150);
}

TEST(CmpcController, BadSettingsAndPayloadAreInputErrors) {
  sim::Simulator sim(kKirinModel);
  auto field_of = [&](const CmpcSettings& s) {
    try {
      CmpcController c(sim.description(), s);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string();
  };
  CmpcSettings s;
  s.mpc_decimation = 0;
  EXPECT_EQ(field_of(s), "mpc_decimation");
  s = CmpcSettings{};
  s.locomotion.stand_time = -1.0;
  EXPECT_EQ(field_of(s), "stand_time");
  s = CmpcSettings{};
  s.locomotion.touchdown_depth = -0.01;
  EXPECT_EQ(field_of(s), "touchdown_depth");
  s = CmpcSettings{};
  s.mpc.mu = -0.2;
  EXPECT_EQ(field_of(s), "mu");
  s = CmpcSettings{};
  s.locomotion.gait.duty = 1.5;
  EXPECT_EQ(field_of(s), "duty");
  CmpcController c(sim.description());
  try {
    c.set_payload({-5.0, Vec3::Zero()});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "payload.mass");
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos);
  }
}

// The plan the state estimator's contact trust reads (StateEstimator::set_planned_stance):
// every leg in stance before the first begin() (the OPI / stand phase) and during the
// stand_time after it, then the trot's diagonal pairs.
TEST(LocomotionAssembly, PlannedStanceForTheEstimatorFollowsTheGait) {
  sim::Simulator sim{kKirinModel};
  control::LocomotionAssemblySettings s;
  control::LocomotionAssembly legs(sim.description(), s);
  const std::array<bool, kNumLegs> all{true, true, true, true};
  EXPECT_EQ(legs.planned_stance_at(0.0), all);
  EXPECT_EQ(legs.planned_stance_at(5.0), all);  // not begun: the robot stands
  const double t_start = legs.begin(1.0);
  EXPECT_NEAR(t_start, 1.0 + s.stand_time, 1e-6);
  EXPECT_EQ(legs.planned_stance_at(t_start - 0.01), all);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double t = t_start + 0.05;  // RF + LH lift off at the start (trot offsets 0, 0.5, 0.5, 0)
    EXPECT_EQ(legs.planned_stance_at(t)[leg], legs.gait().stance(leg, t)) << leg;
  }
  const std::array<bool, kNumLegs> first{true, false, false, true};
  EXPECT_EQ(legs.planned_stance_at(t_start + 0.05), first);
}
