# The Python tests' short run (tests/python): cmpc with the identification phase (OPI, ≤ 1 s),
# then trot with 30 kg, sensor noise, a push and a payload change — 3 s in all, so that every
# log column moves (estimate, truth, events) and the run stays short.
robot: models/kirin/kirin.xml
controller: {name: cmpc, mass_model: identified}
duration: 3.0
seed: 3
payload: {mass: 30.0, com_offset: [0.02, -0.01, 0.0]}
identification: {enabled: true, max_time: 1.0}
noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
events:
  - {time: 1.8, type: push, force: [0, 60, 0], duration: 0.1}
  - {time: 2.4, type: payload, mass: 40.0, com_offset: [0, 0, 0]}
