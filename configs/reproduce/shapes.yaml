# Payloads of other shapes and heights than the controllers assume (docs/opi-pinnpc.md "One payload
# knowledge"): every model-based controller (and the PINN's residual body) takes a payload as a
# solid box of the robot's payload_box (Kirin: 0.4 x 0.3 x 0.2 m) with its CoM where the
# identification puts it (in the torso plane: a height is not identified while standing). The
# simulator's payload here is a tall, flat, long or small box, some with their CoM above the torso.
# `pinnpc reproduce --config configs/reproduce/shapes.yaml --seeds 5 --out DIR` (docs/reproduce.md).
title: "OPI-PINNPC, payloads of other shapes and heights than assumed"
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
  duration: 13.5          # s: OPI (<= 3 s) + 0.5 s stand + >= 10 s of trot
  seed: 1
  identification: {enabled: true, max_time: 3.0}
  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}   # the paper's trot
  gait: {type: trot, period: 0.4, duty: 0.5}
  estimator: kf            # the scenario default, the Kalman filter (docs/estimator.md)
  noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
                           # docs/ident.md's "noise on" sensors, seeded by `seed` (--seeds K: seed + K - 1)
cases:
  - {name: m50_tall, mass: 50.0, box_size: [0.2, 0.2, 0.6]}
  - {name: m50_flat_x+0.05, mass: 50.0, com_offset: [0.05, 0.0, 0.0], box_size: [0.6, 0.45, 0.08]}
  - {name: m75_long_y-0.04, mass: 75.0, com_offset: [0.0, -0.04, 0.0], box_size: [0.8, 0.2, 0.15]}
  - {name: m100_tall_high, mass: 100.0, com_offset: [0.0, 0.0, 0.15], box_size: [0.25, 0.25, 0.5]}
  - {name: m75_flat_high, mass: 75.0, com_offset: [-0.05, 0.03, 0.1], box_size: [0.6, 0.45, 0.08]}
  - {name: m100_small, mass: 100.0, box_size: [0.15, 0.15, 0.15]}
sets:
  paper: [m50_tall, m50_flat_x+0.05, m75_long_y-0.04, m100_tall_high, m75_flat_high, m100_small]   # the RMSE bars: every case
headline: m50_tall
convergence: {position_m: 0.005, orientation_rad: 0.01, window_s: 0.4}
figures: [pos_error, ori_error, error_norm, rmse_vs_payload]
log_rate_hz: 50
retrain: {datagen: configs/datagen/default.yaml, train: configs/pinn/default.yaml}
