# The revolute robot's map (sim/robot_map.hpp, docs/robots.md): it uses pinnpc's names, so only
# its per-robot settings are here. Payloads up to twice the robot's 12.45 kg.
payload_mass_max: 25.0
# A payload's default inertia: a solid box of 0.2 x 0.15 x 0.1 m (Kirin's is 0.4 x 0.3 x 0.2 m:
# half its torso's length, as here).
payload_box: [0.2, 0.15, 0.1]
# The controllers' multipliers tuned on this robot, on top of Kirin's tuned defaults fitted to it
# (control/robot_scale.hpp): `scripts/tune.py --robot revolute --budget 12 --jobs 2`, one round,
# the same budget for every controller, on the tuning cases scaled to the robot (disjoint from
# scripts/robot_table.py's evaluation cases). Costs (mm + mrad, default → tuned): acql 43.10 →
# 20.63, cmpc 22.03 → 21.75, opi-cmpc 7.19 → 6.64, opi-srb 9.00 → 7.93, opi-pinnpc 7.38 → 6.76.
tuned_gains:
  acql: {kp: 2, kd: 4, ki: 2}
  cmpc: {q_twist: 0.5}
  opi-cmpc: {q_pose: 4, q_twist: 0.25, r: 2}
  opi-srb: {r: 2, kp: 0.5, kd: 0.5}
  opi-pinnpc: {q_pose: 2, q_twist: 0.5, kp: 0.5, ki: 2}
# The robot's PINN (docs/robots.md "Each robot's PINN"): opi-pinnpc's model when a scenario names none.
pinn: ../pinn/revolute.h5
