// The `acql` controller (control/acql_controller.hpp): the stance-force QP's certificates,
// closed-loop trots on the MuJoCo robot with unknown payloads, the continuous identification
// following a payload change, and the allocation-free tick.
#include <gtest/gtest.h>

#include <limits>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hand_over_run.hpp"
#include "payload_change_run.hpp"
#include "control/tuned_defaults.hpp"
#include "common/error.hpp"
#include "common/rotation.hpp"
#include "control/acql_controller.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"
#include "support/robot_fixture.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::control::AcqlController;
using pinnpc::control::StanceForceQp;
using pinnpc::control::StanceForceQpSettings;
using pinnpc::control::AcqlSettings;
using pinnpc::control::ForceQpStatus;

namespace {

using pinnpc::test_support::kKirinModel;

FootVecs stance_lever_arms() {
  FootVecs r;
  const double x[4] = {0.3, 0.3, -0.3, -0.3}, y[4] = {0.23, -0.23, 0.23, -0.23};
  for (int l = 0; l < 4; ++l) r.segment<3>(3 * l) = Vec3(x[l], y[l], -0.38);
  return r;
}

// max violation of the QP's constraints by F for the stance set.
double violation(const StanceForceQpSettings& s, const std::array<bool, 4>& stance, const Input& F) {
  double v = 0.0;
  for (int l = 0; l < 4; ++l) {
    const Vec3 f = F.segment<3>(3 * l);
    if (!stance[l]) {
      v = std::max(v, f.cwiseAbs().maxCoeff());
      continue;
    }
    v = std::max({v, std::abs(f.x()) - s.mu * f.z(), std::abs(f.y()) - s.mu * f.z(), s.fz_min - f.z(), f.z() - s.fz_max});
  }
  return v;
}

struct TrotRun {
  bool fell = false;
  double rmse_pos = 0.0, rmse_ori = 0.0, trot_start = 0.0;
  double mass_est = 0.0, offset_err = 0.0;
  double mass_at[3] = {0.0, 0.0, 0.0};  // m̂_p at probe times
};

// Runs the acql controller for `duration` s; RMSEs over the trot as the runner computes them.
TrotRun trot(double m_p, const Vec3& offset, double duration, const AcqlSettings& st,
             std::vector<sim::PayloadEvent> events = {}, const std::array<double, 3>& probes = {}) {
  test_support::Robot rig(2.95, m_p, offset);
  rig.sim.set_events({}, std::move(events));
  AcqlController c(rig.sim.description(), st);
  TrotRun r;
  test_util::TrackingRmse rmse;
  const auto observe = [&](closed_loop::LoopTick& t) {
    const RobotMeasurement& m = t.m;
    for (int i = 0; i < 3; ++i)
      if (probes[i] > 0.0 && std::abs(m.t - probes[i]) < 0.5e-3) r.mass_at[i] = c.identifier().payload_mass();
    rmse.add(m, t.telemetry);
    return closed_loop::LoopControl::next;
  };
  r.fell = rig.run(c, duration, observe, test_support::torso_or_height_fall()).fell;
  r.rmse_pos = rmse.position_m();
  r.rmse_ori = rmse.orientation_rad();
  r.trot_start = c.trot_start_time();
  r.mass_est = c.identifier().payload_mass();
  r.offset_err = (c.identifier().estimate().p_BP_B - offset).head<2>().norm();
  EXPECT_EQ(c.qp_failures(), 0);
  return r;
}

}  // namespace

TEST(StanceForceQp, RealizesAFeasibleWrenchWithinTheFrictionPyramid) {
  StanceForceQpSettings st;
  StanceForceQp qp(st);
  const FootVecs r = stance_lever_arms();
  Eigen::Matrix<double, 6, 12> A = Eigen::Matrix<double, 6, 12>::Zero();
  for (int l = 0; l < 4; ++l) {
    A.block<3, 3>(0, 3 * l).setIdentity();
    A.block<3, 3>(3, 3 * l) = skew(r.segment<3>(3 * l));
  }
  for (const auto& stance : {std::array<bool, 4>{true, true, true, true}, std::array<bool, 4>{true, false, false, true}}) {
    // A wrench that feet inside their pyramids can produce.
    Input F_ok = Input::Zero();
    for (int l = 0; l < 4; ++l)
      if (stance[l]) F_ok.segment<3>(3 * l) = Vec3(30.0 - 10.0 * l, 20.0 * l - 25.0, 500.0 + 40.0 * l);
    const Eigen::Matrix<double, 6, 1> w = A * F_ok;
    for (int rep = 0; rep < 3; ++rep) ASSERT_NE(qp.solve(stance, r, w), ForceQpStatus::failed);
    const Input& F = qp.forces();
    // The optimum reproduces the wrench up to the tolerances (1e-4 of forces of ~500 N) and the
    // regularization α ‖F‖² (α = 1e-4: a shift of ≈ α F / S ≈ 0.05 N).
    const Eigen::Matrix<double, 6, 1> err = qp.wrench_matrix() * F - w;
    EXPECT_LT(err.head<3>().norm(), 0.2) << err.transpose();
    EXPECT_LT(err.tail<3>().norm(), 0.02) << err.transpose();
    EXPECT_LT(violation(st, stance, F), 0.1);
    EXPECT_TRUE(qp.solved_by_active_set());
  }
}

// The KKT conditions of the force QP at acql's tuned weights (S's moment rows 64× the force
// rows' relative weight, α = 2.5e-5 after issue 24 item 5's tuning), rebuilt here from the
// wrench matrix: stationarity P F + q + Cᵀ y = 0 with P = AᵀSA + αI, q = −AᵀS w; C F within
// [l, u]; y > 0 only on rows at u, y < 0 only at l — for a trot's diagonal pair asked for a roll
// moment two feet cannot make, and for four feet.
TEST(StanceForceQp, SatisfiesTheKktConditionsAtAcqlsTunedWeights) {
  const StanceForceQpSettings st = control::default_acql_settings().qp;
  ASSERT_LT(st.force_weight.x() / st.moment_weight.x(), 1.0 / 100.0);  // the tuned, anisotropic S
  StanceForceQp qp(st);
  const FootVecs r = stance_lever_arms();
  Eigen::Matrix<double, 6, 1> w;
  w << 40.0, -25.0, 1100.0, 30.0, -12.0, 6.0;
  for (const auto& stance : {std::array<bool, 4>{true, false, false, true}, std::array<bool, 4>{true, true, true, true}}) {
    for (int rep = 0; rep < 3; ++rep) ASSERT_NE(qp.solve(stance, r, w), ForceQpStatus::failed);
    ASSERT_TRUE(qp.solved_by_active_set());  // exact: the conditions hold to rounding (1e-8 here)
    const Input& F = qp.forces();
    const Eigen::Matrix<double, 6, 12>& A = qp.wrench_matrix();
    Eigen::Matrix<double, 6, 1> S;
    S << st.force_weight, st.moment_weight;
    const Eigen::Matrix<double, 12, 12> P =
        A.transpose() * S.asDiagonal() * A + (st.regularization + st.smoothing) * Eigen::Matrix<double, 12, 12>::Identity();
    const Input q = -A.transpose() * S.asDiagonal() * w - st.smoothing * F;  // β = 0 here: F_prev drops out
    const Eigen::VectorXd& y = qp.duals();
    const Eigen::MatrixXd C = Eigen::MatrixXd(qp.constraints());
    const Eigen::VectorXd Cty = C.transpose() * y;
    const Input grad = P * F + q;
    const double scale = std::max({grad.cwiseAbs().maxCoeff(), q.cwiseAbs().maxCoeff(), Cty.cwiseAbs().maxCoeff()});
    EXPECT_LT((grad + Cty).cwiseAbs().maxCoeff(), 1e-8 * scale) << (grad + Cty).transpose();
    const Eigen::VectorXd CF = C * F;
    for (int i = 0; i < qp.num_constraints(); ++i) {
      const double l = qp.lower()(i), u = qp.upper()(i), tol = 1e-8 * (1.0 + std::abs(CF(i)));
      EXPECT_GE(CF(i), l - tol) << i;
      EXPECT_LE(CF(i), u + tol) << i;
      if (y(i) > 1e-6 * scale) EXPECT_NEAR(CF(i), u, tol) << "row " << i << " y " << y(i);
      if (y(i) < -1e-6 * scale) EXPECT_NEAR(CF(i), l, tol) << "row " << i << " y " << y(i);
    }
  }
}

// The active set's exact optimum against the ADMM fallback's (active_set_iterations = 0) solved
// to 1e-9 and polished, with the motors' effort rows active (a 1100 N wrench, knees of 30 N·m):
// the same forces to 1e-4 N and the same duals on the stance feet's rows. An effort limit no f_z ≥ fz_min meets:
// both paths fail, the forces stay, the fallback is counted.
TEST(StanceForceQp, ActiveSetMatchesThePolishedAdmmWithEffortRowsActive) {
  StanceForceQpSettings st = control::default_acql_settings().qp;
  StanceForceQpSettings admm = st;
  admm.active_set_iterations = 0;
  admm.qp.eps_abs = admm.qp.eps_rel = 1e-9;
  admm.qp.max_iter = 200000;
  admm.qp.polish = true;
  StanceForceQp a(st), b(admm);
  for (StanceForceQp* qp : {&a, &b}) {
    mpc::LegEffortLimits& e = qp->efforts();
    for (int l = 0; l < 4; ++l) {
      e.M[l] << 0.0, -0.25, 0.05 * l, 0.3, 0.0, -0.1, 0.15, 0.0, 0.28;
      for (int j = 0; j < 3; ++j) e.tau_max[3 * l + j] = j == 2 ? 30.0 : 60.0;
      e.tau_0.segment<3>(3 * l) = Vec3(0.1, -0.2, 0.3);
    }
  }
  const FootVecs r = stance_lever_arms();
  Eigen::Matrix<double, 6, 1> w;
  w << 40.0, -25.0, 1100.0, 30.0, -12.0, 6.0;
  int active_effort_rows = 0;
  for (const auto& stance : {std::array<bool, 4>{true, false, false, true}, std::array<bool, 4>{true, true, true, true},
                             std::array<bool, 4>{false, true, true, false}}) {
    ASSERT_EQ(a.solve(stance, r, w), ForceQpStatus::solved);
    ASSERT_TRUE(a.solved_by_active_set());
    ASSERT_EQ(b.solve(stance, r, w), ForceQpStatus::solved);
    EXPECT_LT((a.forces() - b.forces()).cwiseAbs().maxCoeff(), 1e-4) << a.forces().transpose() << "\n" << b.forces().transpose();
    // The stance feet's rows (the ADMM's swing rows, F = 0, carry the swing variables' gradient;
    // the active set has no such variables).
    const double ys = std::max(1.0, b.duals().cwiseAbs().maxCoeff());
    for (int l = 0; l < 4; ++l) {
      if (!stance[l]) continue;
      for (int k = 0; k < 5; ++k)
        EXPECT_NEAR(a.duals()[StanceForceQp::force_row(l) + k], b.duals()[StanceForceQp::force_row(l) + k], 1e-5 * ys);
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(a.duals()[StanceForceQp::effort_row(l) + j], b.duals()[StanceForceQp::effort_row(l) + j], 1e-5 * ys);
    }
    for (int l = 0; l < 4; ++l)
      for (int j = 0; j < 3; ++j) active_effort_rows += std::abs(a.duals()[StanceForceQp::effort_row(l) + j]) > 1e-9;
  }
  EXPECT_GE(active_effort_rows, 3);  // the motors bound the forces: the rows did work
  EXPECT_EQ(a.active_set_fallbacks(), 0);
  const Input kept = a.forces();
  for (int l = 0; l < 4; ++l) a.efforts().tau_max.segment<3>(3 * l).setConstant(0.5);  // f_z ≥ 10 N needs > 2.8 N·m
  EXPECT_EQ(a.solve({true, true, true, true}, r, w), ForceQpStatus::failed);
  EXPECT_EQ(a.active_set_fallbacks(), 1);
  EXPECT_EQ(a.forces(), kept);
  // No foot in stance (a bound's flight): zero forces, nothing to solve, no fallback.
  ASSERT_EQ(a.solve({false, false, false, false}, r, w), ForceQpStatus::solved);
  EXPECT_TRUE(a.solved_by_active_set());
  EXPECT_EQ(a.forces(), Input::Zero());
  EXPECT_EQ(a.active_set_fallbacks(), 1);
  // Non-finite data (a NaN lever arm) fails before either solver: the forces stay.
  ASSERT_EQ(a.solve({true, true, true, true}, r, w), ForceQpStatus::failed);  // still infeasible: the limit above
  for (int l = 0; l < 4; ++l) a.efforts().tau_max.segment<3>(3 * l).setConstant(60.0);
  ASSERT_EQ(a.solve({true, false, false, true}, r, w), ForceQpStatus::solved);
  const Input good = a.forces();
  FootVecs r_nan = r;
  r_nan(4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(a.solve({true, false, false, true}, r_nan, w), ForceQpStatus::failed);
  EXPECT_EQ(a.forces(), good);
  EXPECT_EQ(a.active_set_fallbacks(), 2);  // the infeasible one again; the NaN never reached a solver
}

TEST(StanceForceQp, ClipsAnUnachievableWrenchToTheConstraints) {
  // A sideways force beyond μ Σ f_z cannot be realized: the solution stays in the pyramid.
  StanceForceQpSettings st;
  StanceForceQp qp(st);
  const std::array<bool, 4> stance{true, true, true, true};
  Eigen::Matrix<double, 6, 1> w;
  w << 0.0, 1200.0, 1000.0, 0.0, 0.0, 0.0;
  ASSERT_NE(qp.solve(stance, stance_lever_arms(), w), ForceQpStatus::failed);
  const Input& F = qp.forces();
  EXPECT_LT(violation(st, stance, F), 0.1);
  double fy = 0, fz = 0;
  for (int l = 0; l < 4; ++l) {
    fy += F(3 * l + 1);
    fz += F(3 * l + 2);
  }
  EXPECT_NEAR(fy, st.mu * fz, 0.01 * fy);  // on the pyramid's face
  EXPECT_GT(fy, 600.0);

  StanceForceQpSettings bad;
  bad.fz_max = 5.0;
  EXPECT_THROW(StanceForceQp{bad}, InputError);
}

TEST(AcqlController, TrotsWithAnUnknownOffCentrePayload) {
  // 3 s of identification (at most), then 4 s of trot at 0.2 m/s.
  const TrotRun r = trot(75.0, Vec3(-0.05, 0.03, 0.0), 7.0, AcqlSettings{});
  EXPECT_FALSE(r.fell);
  EXPECT_GT(r.trot_start, 0.5);
  EXPECT_LE(r.trot_start, 3.0 + 0.5 + 1e-6);  // OPI ≤ 3 s, then the 0.5 s stand
  EXPECT_LT(r.rmse_pos, 0.04);
  EXPECT_LT(r.rmse_ori, 0.04);
  EXPECT_NEAR(r.mass_est, 75.0, 0.02 * 75.0);
  EXPECT_LT(r.offset_err, 0.01);
}

TEST(AcqlController, ContinuousIdentificationFollowsAPayloadChangeDuringTheTrot) {
  AcqlSettings st;
  st.payload.identification.ident.continuous = true;
  // 100 kg until t = 6 s (trotting from ≤ 3 s), then 50 kg; the estimate within 5 % by 8 s.
  const TrotRun r = trot(100.0, Vec3::Zero(), 9.0, st, {{6.0, sim::PayloadSpec{50.0, Vec3::Zero(), {}}}},
                         {5.9, 8.0, 9.0 - 1e-3});
  EXPECT_FALSE(r.fell);
  EXPECT_NEAR(r.mass_at[0], 100.0, 0.05 * 100.0);
  EXPECT_NEAR(r.mass_at[1], 50.0, 0.05 * 50.0);
  EXPECT_NEAR(r.mass_at[2], 50.0, 0.05 * 50.0);
  EXPECT_LT(r.rmse_pos, 0.04);
  EXPECT_LT(r.rmse_ori, 0.04);
}

// Payload changes mid-trot with the tuned acql and identification continuous:
// 50 kg (0.05, 0) → 100 kg (−0.03, 0.02) and 100 kg → 25 kg at t = 4.5 s, run to 6.5 s. The mass
// estimate is within 5 % from ≤ 2 s after the change to the end, the change is detected, the
// new weight moment reaches the desired wrench, and the trot goes on. Measured (this
// test's printout): within 5 % after 0.370 s / 0.400 s (up / down); RMSE before the change
// 4.55 / 5.29 mm and 9.15 / 15.44 mrad, after it 6.15 / 1.42 mm and 16.49 / 3.25 mrad; the
// RMSE bounds are 1.5× those. With the OPI phase's defaults of issue 24 item 5 (the force QP's
// weights tuned): 0.360 / 0.400 s, before 4.95 / 5.96 mm and 0.44 / 0.44 mrad, after 7.07 / 1.53 mm
// and 0.89 / 0.38 mrad (within the bounds).
TEST(AcqlController, ContinuousIdentificationFollowsPayloadChangesUpAndDownWithin2s) {
  for (const test_util::PayloadChangeCase& pc : {test_util::kChangeUp, test_util::kChangeDown}) {
    const bool up = pc.mass_after_kg > pc.mass_before_kg;
    AcqlSettings st = control::default_acql_settings(control::AcqlUpdateLaw::opi_phase);
    st.payload.identification.ident.continuous = true;
    test_support::Robot rig(2.95, pc.mass_before_kg, pc.offset_before_B);
    AcqlController c(rig.sim.description(), st);
    const test_util::PayloadChangeRun r = test_util::run_payload_change(rig, c, pc, 4.5, 6.5);
    test_util::print_and_expect_followed("acql", pc, r, 4.5);
    // The new estimate is the one the wrench uses (the composite payload model, the default): the
    // wrench's body is the composite of the robot and the estimate, within the CoM shift of the
    // 5 mm offset bound (m_p · 5 mm / (m + m_p)) of the truth's composite; no separate weight moment.
    const RobotDescription& d = rig.sim.description();
    const double m = d.mass_total;
    const Vec3 com_true = (m * d.com_B + pc.mass_after_kg * pc.offset_after_B) / (m + pc.mass_after_kg);
    EXPECT_NEAR(c.payload_mass(), pc.mass_after_kg, 0.05 * pc.mass_after_kg);
    EXPECT_LT((c.wrench_body_used().com_B - com_true).head<2>().norm(), 0.005 * pc.mass_after_kg / (m + pc.mass_after_kg))
        << c.wrench_body_used().com_B.transpose() << " vs " << com_true.transpose();
    EXPECT_EQ(c.payload_moment_W().norm(), 0.0);
    EXPECT_LT(r.rmse_pos_before, 1.5 * (up ? 0.00455 : 0.00529));
    EXPECT_LT(r.rmse_pos_after, 1.5 * (up ? 0.00615 : 0.00142));
    EXPECT_LT(r.rmse_ori_before, 1.5 * (up ? 0.00915 : 0.01544));
    EXPECT_LT(r.rmse_ori_after, 1.5 * (up ? 0.01649 : 0.00325));
  }
}

// A change during the trot's bias calibration (docs/ident.md: [t_end + 1.0, t_end + 1.8] s):
// 100 kg centred settles at ≈ 1.15 s, the payload becomes 25 kg at 2.4 s. The calibration stops
// without a bias (the payload changed under it), the change is detected and followed at once.
TEST(AcqlController, APayloadChangeDuringTheBiasCalibrationIsFollowedWithoutTheBias) {
  AcqlSettings st = control::default_acql_settings(control::AcqlUpdateLaw::opi_phase);
  st.payload.identification.ident.continuous = true;
  test_support::Robot rig(2.95, 100.0, Vec3::Zero());
  AcqlController c(rig.sim.description(), st);
  const test_util::PayloadChangeRun r = test_util::run_payload_change(rig, c, test_util::kChangeDown, 2.4, 4.4);
  const ident::PayloadIdentifier& id = c.payload_phase().identifier();
  std::printf("acql 100 -> 25 kg at 2.4 s (phase end %.3f s): within 5 %% after %.3f s, detected at %.3f s, m_p %.2f kg\n",
              id.done_time(), r.mass_within_s, r.change_detected_s, r.mass_end_kg);
  ASSERT_GT(2.4, id.done_time() + st.payload.identification.ident.trot_calibration_delay);
  ASSERT_LT(2.4, id.done_time() + st.payload.identification.ident.trot_calibration_delay +
                     st.payload.identification.ident.trot_calibration_time);
  EXPECT_FALSE(r.fell);
  EXPECT_TRUE(id.trot_calibrated());
  EXPECT_EQ(id.trot_mass_bias(), 0.0);
  EXPECT_GT(r.change_detected_s, 2.4);
  EXPECT_LT(r.change_detected_s, 2.4 + 0.5);
  EXPECT_GE(r.mass_within_s, 0.0);
  EXPECT_LE(r.mass_within_s, 2.0);
}


TEST(AcqlController, OracleSkipsNothingButUsesTheTruth) {
  AcqlSettings st;
  st.payload.knowledge = pinnpc::control::PayloadKnowledge::oracle;
  st.payload.payload_model = dynamics::PayloadModel::paper;  // the paper's SRB: the weight moment
  sim::Simulator s(kKirinModel);
  AcqlController c(s.description(), st);
  c.set_payload({50.0, Vec3(0.05, 0.0, 0.0)});
  c.reset(s.measure());
  EXPECT_TRUE(c.trotting());
  EXPECT_DOUBLE_EQ(c.payload_mass(), 50.0);
  EXPECT_NEAR(c.payload_moment_W().y(), 50.0 * kGravity * (0.05 - s.description().com_B.x()), 1e-9);
  EXPECT_THROW(c.set_payload({-1.0, Vec3::Zero()}), InputError);
  // The composite payload model (the default): the wrench about the composite body of robot and
  // the true payload (a box of the robot's payload_box), no separate weight moment.
  AcqlSettings comp = st;
  comp.payload.payload_model = dynamics::PayloadModel::composite;
  AcqlController k(s.description(), comp);
  k.set_payload({50.0, Vec3(0.05, 0.0, 0.0)});
  k.reset(s.measure());
  Vec12 tau;
  k.step(s.measure(), tau);
  const dynamics::SrbParams body =
      dynamics::composite_srb_params(dynamics::srb_params_from_robot(s.description()), 50.0, Vec3(0.05, 0.0, 0.0),
                                     50.0 * dynamics::box_inertia_per_kg(s.description().payload_box));
  EXPECT_LT((k.wrench_body_used().com_B - body.com_B).norm(), 1e-12);
  EXPECT_LT((k.wrench_body_used().inertia_B - body.inertia_B).norm(), 1e-9);
  EXPECT_EQ(k.payload_moment_W().norm(), 0.0);
}

// Every tick is counted, from the first after reset(): the OPI standing phase (50 kg, 5 cm
// forward, unknown), the hand-over tick (payload terms, footholds, the force QP re-seeded) and
// two gait cycles of the trot; once with the estimate frozen at the hand-over, once with the
// identification continuous through the trot.
TEST(AcqlController, TickAllocatesNothingThroughIdentificationAndHandOver) {
  for (const bool continuous : {false, true}) {
    sim::Simulator s(kKirinModel);
    test_util::stand_with_50kg_forward(s);
    AcqlSettings st;  // payload.identify: true, the default
    st.payload.identification.ident.continuous = continuous;
    AcqlController c(s.description(), st);
    const test_util::HandOverRun r = test_util::run_through_hand_over(s, c, 800);
    EXPECT_EQ(r.allocations, 0) << "continuous " << continuous;
    EXPECT_GT(r.handover, 100) << continuous;  // an identification phase did run
    EXPECT_EQ(r.ticks, r.handover + 800) << continuous;
    EXPECT_GT(c.qp_solves(), 800) << continuous;
    EXPECT_NEAR(c.payload_mass(), 50.0, 0.05 * 50.0) << continuous;
  }
}

TEST(AcqlController, SettingsAreValidated) {
  sim::Simulator s(kKirinModel);
  AcqlSettings st;
  st.pid.kp_position.x() = -1.0;
  EXPECT_EQ(test_util::error_field([&] { AcqlController c(s.description(), st); }), "kp_position[0]");
  AcqlSettings bad_rate, bad_mu;
  bad_rate.qp_decimation = 0;
  bad_mu.qp.mu = 0.0;
  EXPECT_EQ(test_util::error_field([&] { bad_rate.validate(); }), "qp_decimation");
  EXPECT_THROW(bad_mu.validate(), InputError);
}


// ACQL's published update law (update_law paper; docs/acql.md "The paper's update law"): the
// payload's wrench estimated every tick from the reset, through the identification stand
// (identification max_time, 3 s) and the trot, on the MuJoCo robot (estimator kf, noise off).
// The law's error decays as e^{−K t} (K = 1.7 s⁻¹): after the 3 s stand the zero start's error
// m_p g is down to e^{−5.1} = 0.6 % of it; what remains is unmodelled (the legs' dynamics, the
// base-origin velocity for the CoM's): 1 % of the payload's weight is allowed. In the trot the
// payload's inertia (−m_p a, the 0.4 s gait's oscillation) enters the estimate lagged by 1/K;
// its mean over whole gait cycles stays within 2 % of the weight, the CoM within 1 cm.
TEST(AcqlController, PaperLawConvergesToThePayloadsWrenchStandingAndTrotting) {
  const double m_p = 60.0, K = 1.7;
  const Vec3 offset(0.04, -0.03, 0.0);
  test_support::Robot rig(2.95, m_p, offset);
  const AcqlSettings st = control::default_acql_settings(control::AcqlUpdateLaw::paper);
  AcqlController c(rig.sim.description(), st);
  const double weight = m_p * kGravity, t_stand = st.payload.identification.ident.max_time;
  double stand_err = -1.0, sum_fz = 0.0, max_fz_dev = 0.0;
  Vec3 sum_offset = Vec3::Zero();
  int n = 0;
  const auto observe = [&](closed_loop::LoopTick& t) {
    const double since = t.m.t - c.trot_start_time();
    if (stand_err < 0.0 && since >= -1e-3) stand_err = std::abs(c.update_law().force_W().z() + weight);
    if (since >= 1.0 && since < 5.0) {  // ten gait cycles of trot
      sum_fz += c.update_law().force_W().z();
      max_fz_dev = std::max(max_fz_dev, std::abs(c.update_law().force_W().z() + weight));
      sum_offset += c.update_law().estimate().p_BP_B;
      ++n;
    }
    return closed_loop::LoopControl::next;
  };
  const bool fell = rig.run(c, t_stand + 5.0, observe, test_support::torso_or_height_fall()).fell;
  EXPECT_FALSE(fell);
  EXPECT_NEAR(c.trot_start_time(), t_stand, 1e-3);  // the identification stand, then the gait
  EXPECT_LE(stand_err, weight * (std::exp(-K * t_stand) + 0.01));
  ASSERT_GT(n, 3000);
  EXPECT_NEAR(sum_fz / n, -weight, 0.02 * weight);
  EXPECT_LT(max_fz_dev, 0.2 * weight);  // the gait's oscillation, lagged: bounded
  EXPECT_LT((sum_offset / n - offset).head<2>().norm(), 0.01);
  EXPECT_NEAR(c.payload_mass(), m_p, 0.05 * m_p);
  EXPECT_EQ(c.qp_failures(), 0);
  EXPECT_EQ(c.telemetry().mass_est_kg, c.update_law().estimate().mass_kg);
}

// Every tick from the first after reset: the identification stand under the QP with the law
// running, the start of the gait and two gait cycles of the trot.
TEST(AcqlController, PaperLawTickAllocatesNothingThroughTheStandAndTheTrot) {
  sim::Simulator s(kKirinModel);
  test_util::stand_with_50kg_forward(s);
  const AcqlSettings st = control::default_acql_settings(control::AcqlUpdateLaw::paper);
  AcqlController c(s.description(), st);
  c.reset(s.measure());
  Vec12 tau;
  test_support::AllocationCounter counter;
  const int ticks = static_cast<int>(std::lround((st.payload.identification.ident.max_time + 0.8) / 1e-3));
  for (int k = 0; k < ticks; ++k) {
    c.step(s.measure(), tau);
    s.step(tau);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(c.trotting());
  EXPECT_GT(c.qp_solves(), ticks - 10);
  EXPECT_NEAR(c.payload_mass(), 50.0, 0.05 * 50.0);
}

// The law is acql's identification: told the payload (oracle), acql uses it as with opi-phase.
TEST(AcqlController, PaperLawIsTheIdentificationOnly) {
  AcqlSettings st;
  st.update_law = control::AcqlUpdateLaw::paper;
  st.paper_law.K_force.z() = -1.0;
  EXPECT_EQ(test_util::error_field([&] { st.validate(); }), "identification.K_force");
  {
    AcqlSettings told = control::default_acql_settings(control::AcqlUpdateLaw::paper);
    told.payload.knowledge = pinnpc::control::PayloadKnowledge::oracle;
    told.payload.payload_model = dynamics::PayloadModel::paper;
    sim::Simulator s(kKirinModel);
    AcqlController c(s.description(), told);
    c.set_payload({50.0, Vec3(0.05, 0.0, 0.0)});
    c.reset(s.measure());
    EXPECT_DOUBLE_EQ(c.payload_mass(), 50.0);
    EXPECT_NEAR(c.payload_moment_W().y(), 50.0 * kGravity * (0.05 - s.description().com_B.x()), 1e-9);
    EXPECT_NEAR(c.trot_start_time(), s.measure().t + told.locomotion.stand_time, 1e-6);  // no identification stand
  }
  // identification disabled: the law does not run (ω̂ = 0), no identification stand
  AcqlSettings off = control::default_acql_settings(control::AcqlUpdateLaw::paper);
  off.payload.identify = false;
  sim::Simulator s(kKirinModel);
  test_util::stand_with_50kg_forward(s);
  AcqlController c(s.description(), off);
  c.reset(s.measure());
  Vec12 tau;
  for (int k = 0; k < 200; ++k) {
    c.step(s.measure(), tau);
    s.step(tau);
  }
  EXPECT_EQ(c.payload_mass(), 0.0);
  EXPECT_NEAR(c.trot_start_time(), s.measure().t - 0.2 + off.locomotion.stand_time, 2e-3);
}
