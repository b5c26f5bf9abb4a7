// The `opi-pinnpc` controller (control/opi_pinnpc_controller.hpp): closed-loop trots on the
// MuJoCo robot with an unknown payload — identification, the NMPC with the SRB-RK4 predictor
// plus PID — the PINN predictor wired through the scenario factory, the allocation-free tick,
// settings validation.
#include <gtest/gtest.h>

#include <algorithm>

#include "hand_over_run.hpp"
#include "payload_change_run.hpp"
#include "common/error.hpp"
#include "common/rotation.hpp"
#include "common/yaml_util.hpp"
#include "control/opi_pinnpc_controller.hpp"
#include "control/tuned_defaults.hpp"
#include "dynamics/srb_params.hpp"
#include "mpc/pinn_predictor.hpp"
#include "mpc/srb_rk4_predictor.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"
#include "support/robot_fixture.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::control::OpiPinnpcController;
using pinnpc::control::OpiPinnpcSettings;
using pinnpc::control::Adaptation;

namespace {

using pinnpc::test_support::kKirinModel;
const std::string kPinn = std::string(PINNPC_SOURCE_DIR) + "/models/pinn/kirin-paper.h5";
// The shipped default model (residual form; docs/pinn.md).
const std::string kDefaultPinn = std::string(PINNPC_SOURCE_DIR) + "/models/pinn/kirin-default.h5";
// m, rad: twice the RMSE of the shipped opi-pinnpc (tuned defaults) on the 50 kg (0.05, 0)
// headline case, configs/scenarios/opi-pinnpc-50kg.yaml (0.84 mm / 0.57 mrad, docs/opi-pinnpc.md).
constexpr double kHeadlinePositionBound = 2.0 * 0.00084;
constexpr double kHeadlineOrientationBound = 2.0 * 0.00057;

std::shared_ptr<const mpc::Predictor> srb_rk4(const RobotDescription& robot) {
  return std::make_shared<const mpc::SrbRk4Predictor>(dynamics::srb_params_from_robot(robot));
}

struct OpiTrotRun {
  bool fell = false;
  double rmse_pos = 0.0, rmse_ori = 0.0, trot_start = 0.0, mass_est = 0.0;
  int mpc_updates = 0, mpc_failures = 0, qp_failures = 0;
};

OpiTrotRun trot(double m_p, const Vec3& offset, double duration, const OpiPinnpcSettings& st,
             std::shared_ptr<const mpc::Predictor> predictor = nullptr) {
  test_support::Robot rig(2.95, m_p, offset);
  const RobotDescription& d = rig.sim.description();
  OpiPinnpcController c(d, st, predictor ? std::move(predictor) : srb_rk4(d));
  OpiTrotRun r;
  test_util::TrackingRmse rmse;
  const auto observe = [&](closed_loop::LoopTick& t) {
    rmse.add(t.m, t.telemetry);
    return closed_loop::LoopControl::next;
  };
  r.fell = rig.run(c, duration, observe, test_support::torso_or_height_fall()).fell;
  r.rmse_pos = rmse.position_m();
  r.rmse_ori = rmse.orientation_rad();
  r.trot_start = c.trot_start_time();
  r.mass_est = c.telemetry().mass_est_kg;
  r.mpc_updates = c.mpc_updates();
  r.mpc_failures = c.mpc_failures();
  r.qp_failures = c.qp_failures();
  return r;
}

}  // namespace

// Identification (≤ 3 s standing), then 4 s of trot at 0.2 m/s with 75 kg off centre, unknown
// to the controller: the same bounds as acql's closed-loop test (4 cm, 0.04 rad).
TEST(OpiPinnpcController, TrotsWithAnUnknownOffCentrePayloadOnTheSrbRk4Predictor) {
  const OpiTrotRun r = trot(75.0, Vec3(-0.05, 0.03, 0.0), 7.0, OpiPinnpcSettings{});
  std::printf("opi-pinnpc (srb-rk4), 75 kg: rmse %.4f m %.4f rad, m_p %.2f kg, %d MPC updates (%d failed)\n",
              r.rmse_pos, r.rmse_ori, r.mass_est, r.mpc_updates, r.mpc_failures);
  EXPECT_FALSE(r.fell);
  EXPECT_GT(r.trot_start, 0.5);
  EXPECT_LE(r.trot_start, 3.0 + 0.5 + 1e-6);  // OPI ≤ 3 s, then the 0.5 s stand
  EXPECT_NEAR(r.mass_est, 75.0, 0.02 * 75.0);
  EXPECT_LT(r.rmse_pos, 0.04);
  EXPECT_LT(r.rmse_ori, 0.04);
  EXPECT_GT(r.mpc_updates, 300);
  EXPECT_EQ(r.mpc_failures, 0);
  EXPECT_EQ(r.qp_failures, 0);
}

// The headline path: the paper's method with the shipped default PINN as the NMPC's model
// (its default, the rigid body's Jacobians), on the
// standard 50 kg case (CoM 5 cm forward, unknown; configs/scenarios/opi-pinnpc-50kg.yaml):
// identification, then 10 s of trot at 0.2 m/s. Bounds: twice the RMSE docs/tuning.md
// reports for this case (a regression of the model, the NMPC or the PID shows), no failed
// MPC update or force QP.
TEST(OpiPinnpcController, TrotsTheStandard50KgCaseOnTheShippedPinn) {
  const auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(kDefaultPinn));
  const control::OpiPinnpcSettings st = control::default_opi_pinnpc_settings(control::NmpcModel::pinn);
  const OpiTrotRun r = trot(50.0, Vec3(0.05, 0.0, 0.0), 13.5, st,
                         std::make_shared<const mpc::PinnPredictor>(model, mpc::JacobianSource::rigid_body));
  std::printf("opi-pinnpc (pinn), 50 kg: rmse %.4f m %.4f rad, m_p %.2f kg, %d MPC updates (%d failed)\n",
              r.rmse_pos, r.rmse_ori, r.mass_est, r.mpc_updates, r.mpc_failures);
  EXPECT_FALSE(r.fell);
  EXPECT_NEAR(r.mass_est, 50.0, 0.02 * 50.0);
  EXPECT_LT(r.rmse_pos, kHeadlinePositionBound);
  EXPECT_LT(r.rmse_ori, kHeadlineOrientationBound);
  EXPECT_GT(r.mpc_updates, 1000);
  EXPECT_EQ(r.mpc_failures, 0);
  EXPECT_EQ(r.qp_failures, 0);
}

// Payload changes mid-trot with the shipped opi-pinnpc (default PINN, tuned) and
// identification continuous: 50 kg (0.05, 0) → 100 kg (−0.03, 0.02) and 100 kg → 25 kg at
// t = 4.5 s, run to 6.5 s. The mass estimate is within 5 % from ≤ 2 s after the change to the
// end, the change is detected, the new ω̂ is the NMPC's (mass and p̂ in its horizon data, what
// the PINN and its rigid-body step predict with) and the trot goes on. Measured (this
// test's printout): within 5 % after 0.360 s / 0.400 s (up / down); RMSE before the change
// 1.94 / 0.74 mm and 0.85 / 0.85 mrad, after it 5.27 / 1.00 mm and 3.50 / 0.59 mrad; the RMSE
// bounds are 1.5× those.
TEST(OpiPinnpcController, ContinuousIdentificationFollowsPayloadChangesUpAndDownWithin2s) {
  const auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(kDefaultPinn));
  for (const test_util::PayloadChangeCase& pc : {test_util::kChangeUp, test_util::kChangeDown}) {
    const bool up = pc.mass_after_kg > pc.mass_before_kg;
    control::OpiPinnpcSettings st = control::default_opi_pinnpc_settings(control::NmpcModel::pinn);
    st.payload.identification.ident.continuous = true;
    test_support::Robot rig(2.95, pc.mass_before_kg, pc.offset_before_B);
    const RobotDescription& d = rig.sim.description();
    OpiPinnpcController c(d, st, std::make_shared<const mpc::PinnPredictor>(model, mpc::JacobianSource::rigid_body));
    // At every MPC update after the change: the horizon's payload is the running estimate.
    double worst_data_gap = 0.0;
    const auto check = [&](const closed_loop::LoopTick& t) {
      if (t.m.t > 4.5 && t.telemetry.mpc_ms >= 0.0)
        worst_data_gap = std::max(worst_data_gap, std::abs(c.mpc().data().payload(0) - t.telemetry.mass_est_kg));
    };
    const test_util::PayloadChangeRun r = test_util::run_payload_change(rig, c, pc, 4.5, 6.5, check);
    test_util::print_and_expect_followed("opi-pinnpc", pc, r, 4.5);
    EXPECT_EQ(worst_data_gap, 0.0);  // the MPC's m_p is the estimate of that tick
    // The NMPC's payload parameters against the truth's ω at the attitude of its last update.
    const mpc::HorizonData& hd = c.mpc().data();
    const dynamics::SrbModel srb(dynamics::srb_params_from_robot(d));
    const Vec3 rpy = c.telemetry().x.segment<3>(sx::theta);
    const Vec3 p_true = srb.payload_params(rpy, pc.mass_after_kg, pc.offset_after_B - d.com_B).tail<3>();
    EXPECT_NEAR(hd.payload(0), pc.mass_after_kg, 0.05 * pc.mass_after_kg);
    // |p̂ − p| at the last update: 0.089 / 0.049 rad/s² (up / down) before the motors' effort rows,
    // 0.187 / 0.111 with them (offset error 0.38 / 0.29 → 0.72 / 1.21 mm). The rows are inactive
    // here (the same with effort_margin 0, 0.01 and 0.05; the old values with the limits ×100):
    // the force QP's ADMM path, within its tolerance, moves the final estimate. Bound: 1.5× 0.111.
    EXPECT_LT((hd.payload.tail<3>() - p_true).norm(), 0.17 * std::max(1.0, p_true.norm()))
        << hd.payload.tail<3>().transpose() << " vs " << p_true.transpose();
    EXPECT_LT(r.rmse_pos_before, 1.5 * (up ? 0.00194 : 0.00074));
    EXPECT_LT(r.rmse_pos_after, 1.5 * (up ? 0.00527 : 0.00100));
    EXPECT_LT(r.rmse_ori_before, 1.5 * 0.00085);
    EXPECT_LT(r.rmse_ori_after, 1.5 * (up ? 0.00350 : 0.00059));
    EXPECT_EQ(c.mpc_failures(), 0);
    EXPECT_EQ(c.qp_failures(), 0);
  }
}

// Every tick is counted, from the first after reset(): the OPI standing phase (50 kg, 5 cm
// forward, unknown), the hand-over tick (the payload into the MPC's horizon and the force QP,
// the MPC started) and the trot's lift-offs, touchdowns and MPC updates; with both predictors.
TEST(OpiPinnpcController, TickAllocatesNothingThroughIdentificationAndHandOver) {
  auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(kPinn));
  for (int which = 0; which < 3; ++which) {
    sim::Simulator s(kKirinModel);
    test_util::stand_with_50kg_forward(s);
    OpiPinnpcSettings st;  // payload.identify: true, the default
    if (which == 2) st.adaptation = Adaptation::rls;  // the PINN with its online adaptation
    OpiPinnpcController c(s.description(), st,
                          which == 0 ? srb_rk4(s.description())
                                     : std::shared_ptr<const mpc::Predictor>(std::make_shared<const mpc::PinnPredictor>(model)));
    const char* name = which == 0 ? "srb-rk4" : which == 1 ? "pinn" : "pinn + rls";
    const test_util::HandOverRun r = test_util::run_through_hand_over(s, c, 400);
    EXPECT_EQ(r.allocations, 0) << name;
    EXPECT_GT(r.handover, 100) << name;  // an identification phase did run
    EXPECT_EQ(r.ticks, r.handover + 400) << name;
    EXPECT_GT(c.mpc_updates(), 30) << name;
    EXPECT_NEAR(c.telemetry().mass_est_kg, 50.0, 0.05 * 50.0) << name;
    if (which == 2) {
      ASSERT_NE(c.online_residual(), nullptr);
      EXPECT_GT(c.online_residual()->updates(), 20);  // it learned during these ticks
    }
  }
}

TEST(OpiPinnpcController, SettingsAreValidated) {
  sim::Simulator s(kKirinModel);
  OpiPinnpcSettings st;
  st.pid.kp_position.x() = -1.0;
  EXPECT_EQ(test_util::error_field([&] { OpiPinnpcController c(s.description(), st, srb_rk4(s.description())); }),
            "kp_position[0]");
  st = OpiPinnpcSettings{};
  st.mpc_decimation = 0;
  EXPECT_EQ(test_util::error_field([&] { st.validate(); }), "mpc_decimation");
  EXPECT_THROW(OpiPinnpcController(s.description(), OpiPinnpcSettings{}, nullptr), InputError);
}
