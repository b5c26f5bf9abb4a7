#pragma once
// The MPC's horizon data from the gait plan, shared by the MPC controllers (cmpc,
// opi-pinnpc; docs/cmpc.md): reference knots x_ref[k] = ref(t + k dt), k = 0..N; the planned
// contact of step k sampled at its start for k = 0 (the force applies from now to the next
// update) and at its midpoint after; the contact point of each stance foot — the measured
// foot, or, for a foot that touches down later within its stance, the planned foothold —
// under the sphere centre, relative to the base moved along the reference during step k.
// The payload parameters are left to the caller. Allocation-free, non-throwing.
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "control/locomotion_assembly.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "mpc/mpc.hpp"
#include "mpc/predictor.hpp"

namespace pinnpc::control {

// N steps of dt (s) from time t (s) with the base at x; foot_radius (m) of the robot.
void fill_horizon(const LocomotionAssembly& legs, const locomotion::ReferenceTrajectory& ref, double foot_radius,
                  const RobotMeasurement& m, const State& x, double t, double dt, int N,
                  mpc::HorizonData& d) noexcept;

// After a solve at time t (s) with status `st`: u = the plan's first input if the solution is
// usable (returns true; t_plan = t). Otherwise (returns false: a failure the caller counts) the
// fallback: the last usable plan shifted to t, its input of step k = ⌊(t − t_plan) / dt⌋ (dt the
// MPC's step, k clamped to the horizon), or u held when there is none; either with the legs not
// in stance at the first step of `d` zeroed.
bool take_first_input(const mpc::Mpc& mpc, mpc::MpcStatus st, const mpc::HorizonData& d, double t, double& t_plan,
                      Input& u) noexcept;

}  // namespace pinnpc::control
