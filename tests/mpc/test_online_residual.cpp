// mpc::OnlineResidual (mpc/online_residual.hpp): recursive least squares on random Fourier
// features of a residual acceleration, on synthetic prediction errors with known answers —
// a constant residual, one that depends on the stance, the monitor's reset when the correction
// makes the prediction worse, the clamp, the settings' checks, and no allocation per update.
#include <gtest/gtest.h>

#include <random>

#include "common/error.hpp"
#include "mpc/online_residual.hpp"
#include "support/alloc_counter.hpp"

using namespace pinnpc;
using mpc::OnlineResidual;
using mpc::OnlineResidualSettings;
using mpc::ResidualInput;

namespace {

constexpr double kInterval = 0.01;  // s, the MPC's 100 Hz

// A trotting-like input: forward speed, small attitude, diagonal pairs in stance.
ResidualInput trot_input(std::mt19937_64& rng, bool pair_a) {
  std::normal_distribution<double> n(0.0, 1.0);
  ResidualInput in;
  in.x.segment<3>(sx::v) = Vec3(0.2 + 0.02 * n(rng), 0.02 * n(rng), 0.02 * n(rng));
  in.x.segment<3>(sx::w) = Vec3(0.1 * n(rng), 0.1 * n(rng), 0.05 * n(rng));
  in.x.segment<3>(sx::theta) = Vec3(0.01 * n(rng), -0.05 + 0.01 * n(rng), 2.95);
  in.stance = {pair_a, !pair_a, !pair_a, pair_a};
  in.weight_N = 1000.0;
  for (int l = 0; l < kNumLegs; ++l) in.F_W(3 * l + 2) = in.stance[l] ? 500.0 : 0.0;
  return in;
}

// The measured state after an interval whose residual acceleration was `d` (+ noise σ), and the
// model's prediction of it (the state's velocities unchanged): what update() receives.
void measure(const Vec6& d, double sigma, std::mt19937_64& rng, State& x_meas, State& x_pred) {
  std::normal_distribution<double> n(0.0, sigma);
  x_pred.setZero();
  x_meas.setZero();
  for (int i = 0; i < 6; ++i) x_meas(6 + i) = (d(i) + n(rng)) * kInterval;
}

}  // namespace

TEST(OnlineResidual, LearnsAConstantResidualThroughNoise) {
  OnlineResidualSettings s;
  OnlineResidual r(s);
  std::mt19937_64 rng(3);
  const Vec6 d_true = (Vec6() << 0.4, -0.2, 1.0, 2.0, -3.0, 0.5).finished();
  State xm, xp;
  for (int j = 0; j < 1500; ++j) {
    const ResidualInput in = trot_input(rng, j % 40 < 20);
    measure(d_true, 0.5, rng, xm, xp);
    r.update(in, r.residual(in), xm, xp, kInterval);
  }
  const Vec6 d = r.residual(trot_input(rng, true));
  EXPECT_LT((d - d_true).norm(), 0.15 * d_true.norm()) << d.transpose();
  EXPECT_EQ(r.resets(), 0);
  EXPECT_EQ(r.updates(), 1500);
  // the monitor: the corrected residual's mean square is the noise's (6 × 0.25), the model's
  // carries d_true as well
  EXPECT_LT(r.adapted_mean_square(), 0.5 * r.model_mean_square());
}

TEST(OnlineResidual, LearnsAResidualThatDependsOnTheStance) {
  // pace-like: the residual's roll acceleration changes sign with the pair in stance, which a
  // constant correction (a disturbance observer) cannot follow
  OnlineResidualSettings s;
  OnlineResidual r(s);
  OnlineResidualSettings s0;
  s0.features = 0;
  OnlineResidual constant(s0);
  std::mt19937_64 rng(5);
  const Vec6 d_a = (Vec6() << 0.0, 0.3, 0.0, 6.0, 0.0, 0.0).finished();
  const Vec6 d_b = (Vec6() << 0.0, -0.3, 0.0, -6.0, 0.0, 0.0).finished();
  State xm, xp;
  for (int j = 0; j < 3000; ++j) {
    const bool a = j % 40 < 20;
    const ResidualInput in = trot_input(rng, a);
    measure(a ? d_a : d_b, 0.5, rng, xm, xp);
    r.update(in, r.residual(in), xm, xp, kInterval);
    constant.update(in, constant.residual(in), xm, xp, kInterval);
  }
  const Vec6 ra = r.residual(trot_input(rng, true)), rb = r.residual(trot_input(rng, false));
  EXPECT_LT((ra - d_a).norm(), 0.2 * d_a.norm()) << ra.transpose();
  EXPECT_LT((rb - d_b).norm(), 0.2 * d_b.norm()) << rb.transpose();
  // the constant alone learns about the mean, 0, and leaves the whole of it
  EXPECT_LT(constant.residual(trot_input(rng, true)).norm(), 0.3 * d_a.norm());
}

TEST(OnlineResidual, TheMonitorResetsWhenTheCorrectionMakesThePredictionWorse) {
  // The rule itself: the MPC's correction (`applied`) leaves a larger error than the model alone
  // (a correction learned on other conditions, a stale one): reset once the mean squares say so
  // after the warm-up, and apply nothing during the next warm-up.
  OnlineResidualSettings s;
  OnlineResidual r(s);
  std::mt19937_64 rng(7);
  const Vec6 d = (Vec6() << 0.5, 0.0, 0.0, 2.0, 0.0, 0.0).finished();
  State xm, xp;
  for (int j = 0; j < 300; ++j) {  // a correction that helps: no reset
    const ResidualInput in = trot_input(rng, j % 40 < 20);
    measure(d, 0.3, rng, xm, xp);
    r.update(in, r.residual(in), xm, xp, kInterval);
  }
  ASSERT_EQ(r.resets(), 0);
  const Vec6 wrong = -3.0 * d;  // the model is right now, the correction applied is not
  int j = 0;
  for (; j < 500 && r.resets() == 0; ++j) {
    const ResidualInput in = trot_input(rng, true);
    measure(Vec6::Zero(), 0.3, rng, xm, xp);
    r.update(in, wrong, xm, xp, kInterval);
  }
  EXPECT_EQ(r.resets(), 1) << "after " << j << " updates";
  EXPECT_LT(j, 200);
  EXPECT_EQ(r.residual(trot_input(rng, true)).norm(), 0.0);
}

TEST(OnlineResidual, TheCorrectionIsClampedAndZeroDuringTheWarmUp) {
  OnlineResidualSettings s;
  s.max_linear = 0.5;
  s.max_angular = 2.0;
  s.warmup = 50;
  OnlineResidual r(s);
  std::mt19937_64 rng(11);
  const Vec6 d = (Vec6() << 5.0, 0.0, 0.0, 0.0, 20.0, 0.0).finished();
  State xm, xp;
  for (int j = 0; j < 600; ++j) {
    const ResidualInput in = trot_input(rng, true);
    if (j < 50) EXPECT_EQ(r.residual(in).norm(), 0.0) << j;
    measure(d, 0.1, rng, xm, xp);
    r.update(in, r.residual(in), xm, xp, kInterval);
  }
  const Vec6 out = r.residual(trot_input(rng, true));
  EXPECT_NEAR(out.head<3>().norm(), 0.5, 1e-9);
  EXPECT_NEAR(out.tail<3>().norm(), 2.0, 1e-9);
  r.reset();
  EXPECT_EQ(r.residual(trot_input(rng, true)).norm(), 0.0);
}

TEST(OnlineResidual, SettingsOutOfRangeAreRefusedNamingTheField) {
  const auto refused = [](OnlineResidualSettings s, const char* field) {
    try {
      OnlineResidual r(s);
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted " << field;
  };
  OnlineResidualSettings s;
  s.features = 257;
  refused(s, "features");
  s = {};
  s.forgetting = 0.5;
  refused(s, "forgetting");
  s = {};
  s.length_scale = 0.0;
  refused(s, "length_scale");
  s = {};
  s.reset_ratio = 1.0;
  refused(s, "reset_ratio");
  s = {};
  s.max_angular = -1.0;
  refused(s, "max_angular");
}

TEST(OnlineResidual, UpdateAndResidualAllocateNothing) {
  OnlineResidualSettings s;
  s.features = 128;
  OnlineResidual r(s);
  std::mt19937_64 rng(13);
  std::vector<ResidualInput> inputs;
  for (int j = 0; j < 200; ++j) inputs.push_back(trot_input(rng, j % 40 < 20));
  const Vec6 d = Vec6::Constant(0.5);
  std::vector<State> xm(200), xp(200);
  for (int j = 0; j < 200; ++j) measure(d, 0.2, rng, xm[j], xp[j]);
  test_support::AllocationCounter counter;
  double sum = 0.0;
  for (int j = 0; j < 200; ++j) {
    const Vec6 applied = r.residual(inputs[j]);
    r.update(inputs[j], applied, xm[j], xp[j], kInterval);
    sum += applied.norm();
  }
  r.reset();
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(sum, 0.0);
}
