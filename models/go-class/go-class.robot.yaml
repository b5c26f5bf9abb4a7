# The go-class robot's map (sim/robot_map.hpp, docs/robots.md): Unitree's names onto pinnpc's
# conventions (legs FL, FR, RL, RR are pinnpc's LF, RF, LH, RH).
torso: trunk
keyframe: home
legs:
  LF: {joints: [FL_hip_joint, FL_thigh_joint, FL_calf_joint], foot: FL_foot}
  RF: {joints: [FR_hip_joint, FR_thigh_joint, FR_calf_joint], foot: FR_foot}
  LH: {joints: [RL_hip_joint, RL_thigh_joint, RL_calf_joint], foot: RL_foot}
  RH: {joints: [RR_hip_joint, RR_thigh_joint, RR_calf_joint], foot: RR_foot}
# A payload's default inertia: a box half the trunk's length.
payload_box: [0.19, 0.1, 0.1]
# Payloads up to twice the robot's 12.98 kg (as the revolute robot).
payload_mass_max: 26.0
