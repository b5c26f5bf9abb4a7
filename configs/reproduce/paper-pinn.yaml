# The paper's PINN (models/pinn/kirin-paper.h5) tuned by scripts/tune.py, beside the default
# model and acql, on the standard set: configs/reproduce/paper.yaml with these controllers only
# (docs/tuning.md "The paper's PINN, tuned with the same budget").
# `pinnpc reproduce --config configs/reproduce/paper-pinn.yaml --seeds 5 --out DIR`.
# The paper's experiments (Li et al., OPI-PINNPC): `pinnpc reproduce --out DIR` runs this file
# (docs/reproduce.md). Every controller runs every case: the same scenario but for the
# controller line. Adding a controller is one line under `controllers:`; it then gets its runs,
# its bars, its row of the tables, its error-norm curve and its claims entries.
title: "OPI-PINNPC: quadruped trotting with unknown 25-100 kg payloads"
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
  duration: 13.5          # s: OPI (<= 3 s) + 0.5 s stand + >= 10 s of trot
  seed: 1
  identification: {enabled: true, max_time: 3.0}
  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}   # the paper's trot
  gait: {type: trot, period: 0.4, duty: 0.5}
  estimator: kf            # the scenario default, the Kalman filter (docs/estimator.md)
  noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
                           # docs/ident.md's "noise on" sensors, seeded by `seed` (--seeds K: seed + K - 1)
cases: {set: standard, trot_start: 3.5}   # configs/cases/standard.yaml (pushes at 3.5 s + their time after the trot start)
sets:
  paper: [m25, m50, m75, m100]   # the paper's Fig. 5 and its 35 % claim: one case per payload
  # trot_table: every case (the default)
headline: m50             # the paper's 50 kg trot: Figs. 3-4, the convergence claim
identification_case: m50_x-0.05_y+0.03   # pinnpc identify of this case: the identification figure
convergence: {position_m: 0.005, orientation_rad: 0.01, window_s: 0.4}
video: {controller: opi-pinnpc, case: m50, file: opi-pinnpc-50kg.mp4}
figures: [pos_error, ori_error, error_norm, rmse_vs_payload, identification, losses]
log_rate_hz: 50
retrain: {datagen: configs/datagen/default.yaml, train: configs/pinn/default.yaml}
