# The light-leg Kirin's map (sim/robot_map.hpp, docs/robots.md): Kirin's names, Kirin's payload
# bound (the default 4.5 x 50 kg = 225 kg) and payload box; only the controllers' multipliers
# tuned on this robot are here, on top of Kirin's tuned defaults fitted to it
# (control/robot_scale.hpp): `scripts/tune.py --robot kirin-light --budget 12 --jobs 2`, one
# round, the same budget for every controller, on Kirin's tuning cases (disjoint from
# scripts/robot_table.py's evaluation cases). Costs (mm + mrad, default → tuned):
# acql 14.01 → 13.86, cmpc 68.26 → 67.95, opi-cmpc 9.01 → 8.50, opi-srb 7.33 → 6.85, opi-pinnpc
# 5.63 → 5.32.
tuned_gains:
  acql: {ki: 0.5}
  cmpc: {q_pose: 2, q_twist: 0.5}
  opi-cmpc: {q_pose: 4, q_twist: 0.25, r: 2}
  opi-srb: {q_pose: 2, q_twist: 0.5, r: 0.5, kp: 2}
  opi-pinnpc: {q_pose: 2, q_twist: 0.5, r: 0.5, kp: 2, kd: 2, ki: 2}
# The robot's PINN (docs/robots.md "Each robot's PINN"): opi-pinnpc's model when a scenario names none.
pinn: ../pinn/kirin-light.h5
