#pragma once
// The synthetic 100 Hz MPC loop of bench_mpc and mpc_steps (N = 10, dt = 0.03 s): the
// controller's horizon data (reference knots, trot contact schedule, contact points) rebuilt
// at every step, the MPC solved, and the plant — the predictor's own model about the current
// point — stepped 10 ms with the first input, so that every solve sees a new state, a moving
// reference and a sliding contact schedule, as in the controller.
#include <cmath>
#include <memory>
#include <string>

#include "common/rotation.hpp"
#include "mpc/convex_predictor.hpp"
#include "mpc/mpc.hpp"
#include "mpc/pinn_predictor.hpp"
#include "mpc/srb_rk4_predictor.hpp"

namespace pinnpc::bench {

inline constexpr double kYaw = 2.95, kHeight = 0.38, kSpeed = 0.2;

inline dynamics::SrbParams kirin_params() {
  dynamics::SrbParams p;
  p.mass = 50.0;
  p.inertia_B << 1.38578, 0.0, -0.0230542, 0.0, 3.42356, 0.0, -0.0230542, 0.0, 4.19951;
  p.com_B = Vec3(-0.00328, 0.0, -0.02089);
  return p;
}

inline bool trot_stance(int leg, double t) {
  const double c = t / 0.4 - std::floor(t / 0.4);
  return (leg == 0 || leg == 3) ? c < 0.5 : c >= 0.5;
}

// What the controller writes before a solve at time t with the base at x.
inline void build_horizon(mpc::HorizonData& d, int N, double dt, double t, const State& x) {
  const Vec3 heading(std::cos(kYaw), std::sin(kYaw), 0.0);
  const Mat3 Rz = rotation_from_rpy(Vec3(0.0, 0.0, kYaw));
  for (int k = 0; k <= N; ++k) {
    State& r = d.x_ref[k];
    r.setZero();
    r.segment<3>(sx::p) = kSpeed * (t + k * dt) * heading + Vec3(0.0, 0.0, kHeight);
    r.segment<3>(sx::theta) = Vec3(0.0, -0.05, kYaw);
    r.segment<3>(sx::v) = kSpeed * heading;
  }
  for (int k = 0; k < N; ++k) {
    const double tk = k == 0 ? t : t + (k + 0.5) * dt;
    const Vec3 base = x.segment<3>(sx::p) + kSpeed * (k + 0.5) * dt * heading;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      d.stance[k][leg] = trot_stance(leg, tk);
      // Footholds on a grid that advances with the reference (a stand-in for Raibert).
      const double s = kSpeed * 0.2 * std::floor((tk + 0.2) / 0.2);
      const Vec3 foot = s * heading + Rz * Vec3(leg < 2 ? 0.3 : -0.3, leg % 2 == 0 ? 0.23 : -0.23, 0.0);
      d.r_c[k].segment<3>(3 * leg) = foot - base;
    }
  }
  // The effort rows of a Kirin-like leg standing under its hip (HAA about x, HFE about y, the
  // KFE slide along the leg; 350, 350, 3500 N·m | N): inactive in this trot, as on Kirin.
  const Vec3 r_leg(0.0, 0.0, -kHeight);
  Mat3 J_B;
  J_B.col(0) = Vec3::UnitX().cross(r_leg);
  J_B.col(1) = Vec3::UnitY().cross(r_leg);
  J_B.col(2) = r_leg.normalized();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    d.efforts.M[leg] = -(Rz * J_B).transpose();
    d.efforts.tau_max.segment<3>(3 * leg) = Vec3(350.0, 350.0, 3500.0);
  }
  d.efforts.tau_0.setZero();
}

// 0: convex SRB (cmpc), 1: SRB-RK4, 2: PINN — the shipped default model (residual form) with
// the rigid body's Jacobians (its default), 3: the same model with the network's Jacobians,
// 4: the paper's PINN (models/pinn/kirin-paper.h5, direct form, network Jacobians), 5: the
// shipped default with the rigid body's Jacobians and the float32 network (pinn::Precision).
inline std::shared_ptr<const mpc::Predictor> make_predictor(int which) {
  const auto load = [](const char* file) {
    return std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(std::string(PINNPC_SOURCE_DIR) + file));
  };
  switch (which) {
    case 0: return std::make_shared<const mpc::ConvexSrbPredictor>(kirin_params());
    case 1: return std::make_shared<const mpc::SrbRk4Predictor>(kirin_params());
    case 2:
      return std::make_shared<const mpc::PinnPredictor>(load("/models/pinn/kirin-default.h5"),
                                                        mpc::JacobianSource::rigid_body);
    case 3: return std::make_shared<const mpc::PinnPredictor>(load("/models/pinn/kirin-default.h5"));
    case 5:
      return std::make_shared<const mpc::PinnPredictor>(load("/models/pinn/kirin-default.h5"),
                                                        mpc::JacobianSource::rigid_body, pinn::Precision::float32);
    default: return std::make_shared<const mpc::PinnPredictor>(load("/models/pinn/kirin-paper.h5"));
  }
}

class SyntheticLoop {
 public:
  SyntheticLoop(const mpc::MpcSettings& s, std::shared_ptr<const mpc::Predictor> pred, double payload_kg)
      : pred_(std::move(pred)), mpc_(s, pred_), payload_(payload_kg) {
    x_.setZero();
    x_(sx::p + 2) = kHeight;
    x_(sx::theta + 2) = kYaw;
    u_.setZero();
    for (int leg = 0; leg < kNumLegs; ++leg) u_(3 * leg + 2) = (50.0 + payload_kg) * kGravity / 4.0;
  }

  // The MPC update of one control step (what the controller's update costs).
  mpc::MpcStatus solve() noexcept {
    mpc::HorizonData& d = mpc_.data();
    build_horizon(d, mpc_.horizon(), mpc_.settings().dt, t_, x_);
    d.payload = dynamics::Payload(payload_, 0.0, 0.0, 0.0);
    d.payload_estimate.mass_kg = payload_;  // at the torso origin (the PINN's r̂_p)
    const mpc::MpcStatus st = mpc_.solve(x_, u_);
    if (mpc::usable(st)) u_ = mpc_.input(0);
    return st;
  }
  // The plant: the model itself over the 10 ms until the next update.
  void advance() noexcept {
    mpc::AffineModel m;
    pred_->linearize(mpc_.data(), 0, 0.01, x_, u_, m);
    x_ = m.A * x_ + m.B * u_ + m.c;
    t_ += 0.01;
  }

  const mpc::Mpc& mpc() const noexcept { return mpc_; }
  const mpc::Predictor& predictor() const noexcept { return *pred_; }

 private:
  std::shared_ptr<const mpc::Predictor> pred_;
  mpc::Mpc mpc_;
  double payload_ = 0.0;
  State x_;
  Input u_;
  double t_ = 0.0;
};

}  // namespace pinnpc::bench
