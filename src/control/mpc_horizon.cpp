#include "control/mpc_horizon.hpp"

#include <algorithm>
#include <cmath>

namespace pinnpc::control {

void fill_horizon(const LocomotionAssembly& legs, const locomotion::ReferenceTrajectory& ref, double foot_radius,
                  const RobotMeasurement& m, const State& x, double t, double dt, int N,
                  mpc::HorizonData& d) noexcept {
  const locomotion::GaitScheduler& gait = legs.gait();
  const double T_st = gait.stance_duration();
  for (int k = 0; k <= N; ++k) d.x_ref[k] = ref.at(t + k * dt);
  const State& x_ref_now = d.x_ref[0];
  const Vec3 p = x.segment<3>(sx::p);
  const double s_now = ref.distance(t);
  for (int k = 0; k < N; ++k) {
    // Contact of step k: at its start for k = 0 (the force is applied from now until the next
    // update), at its midpoint for the later steps (the state over most of the step).
    const double tk = k == 0 ? t : t + (k + 0.5) * dt;
    // Base during step k: the current position moved along the reference.
    const Vec3 base = p + (ref.distance(t + (k + 0.5) * dt) - s_now) * ref.heading();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const locomotion::LegPhase lp = gait.leg_phase(leg, tk);
      d.stance[k][leg] = lp.stance;
      Vec3 foot = m.p_WF[leg];
      if (lp.stance && gait.running(tk)) {
        const double t_td = tk - lp.phase * T_st;  // touchdown that began this stance
        if (t_td > t) foot = legs.foothold(leg, x, x_ref_now, t_td - t);
      }
      foot.z() -= foot_radius;  // contact point under the sphere centre
      d.r_c[k].segment<3>(3 * leg) = foot - base;
    }
  }
}

bool take_first_input(const mpc::Mpc& mpc, mpc::MpcStatus st, const mpc::HorizonData& d, double t, double& t_plan,
                      Input& u) noexcept {
  if (mpc::usable(st)) {
    u = mpc.input(0);
    t_plan = t;
    return true;
  }
  if (mpc.has_solution()) {
    const double steps = std::floor((t - t_plan) / mpc.settings().dt);
    const int k = static_cast<int>(std::clamp(steps, 0.0, static_cast<double>(mpc.horizon() - 1)));
    u = mpc.input(k);
  }
  for (int leg = 0; leg < kNumLegs; ++leg)
    if (!d.stance[0][leg]) u.segment<3>(3 * leg).setZero();
  return false;
}

}  // namespace pinnpc::control
