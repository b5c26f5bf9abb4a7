# The CI-sized campaign of `pinnpc reproduce --quick` (docs/reproduce.md): the paper's 50 kg
# trot only, OPI-PINNPC against ACQL and the convex MPC, a short trot and a short video. Same
# keys as paper.yaml.
title: "OPI-PINNPC, quick check: the 50 kg trot"
method: opi-pinnpc
baseline: acql
controllers:
  acql: acql
  cmpc: {name: cmpc, mass_model: nominal}
  opi-pinnpc: {name: opi-pinnpc, predictor: pinn}
scenario:
  robot: models/kirin/kirin.xml
  duration: 5.0           # s: OPI + 0.5 s stand + about 3.7 s of trot at 50 kg
  seed: 1
  identification: {enabled: true, max_time: 3.0}
  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
  gait: {type: trot, period: 0.4, duty: 0.5}
  estimator: kf            # the scenario default, the Kalman filter (docs/estimator.md)
  noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
                           # docs/ident.md's "noise on" sensors, seeded by `seed` (--seeds K: seed + K - 1)
cases:
  - {name: m50, mass: 50.0}
sets:
  paper: [m50]
headline: m50
convergence: {position_m: 0.005, orientation_rad: 0.01, window_s: 0.4}
video: {controller: opi-pinnpc, case: m50, file: opi-pinnpc-50kg.mp4}
figures: [pos_error, ori_error, error_norm, rmse_vs_payload, identification, losses]
log_rate_hz: 50
retrain: {datagen: configs/datagen/quick.yaml, train: configs/pinn/quick-residual.yaml}
