# The paper's PINN (models/pinn/kirin-paper.h5) tuned by scripts/tune.py, beside the default
# model and acql, on the hard set: configs/reproduce/hard.yaml with these controllers only
# (docs/tuning.md "The paper's PINN, tuned with the same budget").
# `pinnpc reproduce --config configs/reproduce/paper-pinn-hard.yaml --seeds 5 --out DIR`.
# The hard evaluation set (configs/cases/hard.yaml, docs/tuning.md): speeds to 0.3 m/s, other headings, one or two
# 60-150 N pushes (at 3.5 s + the case's time after the trot start: OPI's latest trot start), 25-150 kg.
# `pinnpc reproduce --config configs/reproduce/hard.yaml --seeds 5 --out DIR` (docs/reproduce.md).
# Each case of the set runs the shared reference with its own speed and heading (and its pushes as events).
title: "OPI-PINNPC, the hard set: faster, other headings, pushes, 25-150 kg"
method: opi-pinnpc        # the method: OPI + NMPC + PID with the default PINN (the residual form; docs/pinn.md)
baseline: acql            # the paper's baseline: claims are gains of `method` over it
compare: [opi-pinnpc, acql]   # the per-axis error figures (the paper's Fig. 3) show these
controllers:              # label: a scenario `controller:` value (docs/scenarios.md)
  acql: acql
  opi-pinnpc: {name: opi-pinnpc, predictor: pinn}
  # the paper's PINN (direct form, data + physics loss; docs/pinn.md), the NMPC on the network's
  # Jacobians (the default for a direct model), at the gains scripts/tune.py found for it
  # (docs/tuning.md "The paper's PINN, tuned with the same budget"): its round of 12 evaluations
  # from today's defaults, and a second round of 12 from that round's best. A controller that
  # names its model runs that file for every seed (only the scenario seed varies).
  opi-pinnpc-paper: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-paper.h5, pid_target: reference, step_weight: 2.5e-5, gains: {ki: 0.25, kp: 0.25, q_pose: 0.5, q_twist: 8, qp_moment: 0.125}}
  opi-pinnpc-paper-r2: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-paper.h5, pid_target: reference, step_weight: 1e-4, gains: {ki: 0.25, kp: 0.25, q_pose: 0.5, q_twist: 16, qp_moment: 0.125, r: 2}}
scenario:                 # the keys every run shares (docs/scenarios.md; not controller, payload)
  robot: models/kirin/kirin.xml
  duration: 13.5           # s: OPI (<= 3 s) + 0.5 s stand + >= 10 s of trot
  seed: 1
  identification: {enabled: true, max_time: 3.0}
  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}   # each case replaces it (its speed, heading)
  gait: {type: trot, period: 0.4, duty: 0.5}
  estimator: kf            # the scenario default, the Kalman filter (docs/estimator.md)
  noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
                           # docs/ident.md's "noise on" sensors, seeded by `seed` (--seeds K: seed + K - 1)
cases: {set: hard, trot_start: 3.5}   # configs/cases/hard.yaml (pushes at 3.5 s + their time after the trot start)
sets:
  paper: [h01_m25_fast, h02_m150, h03_m125_yaw0.5, h04_m60_yaw-1.5_fast, h05_m50_push100, h06_m100_push150, h07_m75_yaw1.5_2push, h08_m140_slow, h09_m35_yaw3_push80, h10_m110_yaw-0.5_fast]   # the RMSE bars: every case
headline: h01_m25_fast
convergence: {position_m: 0.005, orientation_rad: 0.01, window_s: 0.4}
figures: [pos_error, ori_error, error_norm, rmse_vs_payload]
log_rate_hz: 50
retrain: {datagen: configs/datagen/default.yaml, train: configs/pinn/default.yaml}
