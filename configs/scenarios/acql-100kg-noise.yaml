# ACQL with 100 kg at (−0.05, 0.03) m and sensor noise (docs/ident.md values).
robot: models/kirin/kirin.xml
controller: acql
duration: 13.0
seed: 1
payload: {mass: 100.0, com_offset: [-0.05, 0.03, 0.0]}
identification: {enabled: true, max_time: 3.0}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
