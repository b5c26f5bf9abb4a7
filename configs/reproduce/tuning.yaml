# The tuning cases (configs/cases/tuning.yaml, docs/tuning.md): disjoint from the standard and hard sets; every
# decision (recipe, range, selection, gains) is taken on these, the evaluation sets run once at the end.
# `pinnpc reproduce --config configs/reproduce/tuning.yaml --seeds 5 --out DIR` (docs/reproduce.md).
# Each case of the set runs the shared reference with its own speed and heading (and its pushes as events).
title: "OPI-PINNPC, the tuning cases"
method: opi-pinnpc        # the method: OPI + NMPC + PID with the default PINN (the residual form; docs/pinn.md)
baseline: acql            # the paper's baseline: claims are gains of `method` over it
compare: [opi-pinnpc, acql]   # the per-axis error figures (the paper's Fig. 3) show these
controllers:              # label: a scenario `controller:` value (docs/scenarios.md)
  acql: acql
  cmpc: {name: cmpc, mass_model: nominal}
  opi-cmpc: {name: cmpc, mass_model: identified}
  cmpc-true: {name: cmpc, mass_model: true}
  opi-srb: {name: opi-pinnpc, predictor: srb-rk4}
  opi-pinnpc: {name: opi-pinnpc, predictor: pinn}
  l1-mpc: l1-mpc           # the L1-adaptive MPC baseline (docs/l1-mpc.md), no identification
scenario:                 # the keys every run shares (docs/scenarios.md; not controller, payload)
  robot: models/kirin/kirin.xml
  duration: 9.5           # s: OPI (<= 3 s) + 0.5 s stand + >= 6 s of trot
  seed: 1
  identification: {enabled: true, max_time: 3.0}
  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}   # each case replaces it (its speed, heading)
  gait: {type: trot, period: 0.4, duty: 0.5}
  estimator: kf            # the scenario default, the Kalman filter (docs/estimator.md)
  noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
                           # docs/ident.md's "noise on" sensors, seeded by `seed` (--seeds K: seed + K - 1)
cases: {set: tuning, trot_start: 3.5}   # configs/cases/tuning.yaml (pushes at 3.5 s + their time after the trot start)
sets:
  paper: [t1_m40, t2_m65, t3_m90, t4_m130, t5_m55_push90, t6_m115_push120, t7_m145, t8_m90_push150]   # the RMSE bars: every case
headline: t1_m40
convergence: {position_m: 0.005, orientation_rad: 0.01, window_s: 0.4}
figures: [pos_error, ori_error, error_norm, rmse_vs_payload]
log_rate_hz: 50
retrain: {datagen: configs/datagen/default.yaml, train: configs/pinn/default.yaml}
