# Payload identification only (`pinnpc identify`): 100 kg at (−0.05, 0.03) m with sensor
# noise — 2 % joint-torque noise and a typical MEMS IMU at 1 kHz (values: docs/ident.md).
robot: models/kirin/kirin.xml
controller: acql
duration: 3.0
seed: 1
payload: {mass: 100.0, com_offset: [-0.05, 0.03, 0.0]}
identification: {enabled: true, max_time: 3.0}
noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
