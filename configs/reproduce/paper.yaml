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
  cmpc: {name: cmpc, mass_model: nominal}
  opi-cmpc: {name: cmpc, mass_model: identified}
  cmpc-true: {name: cmpc, mass_model: true}
  opi-srb: {name: opi-pinnpc, predictor: srb-rk4}
  opi-pinnpc: {name: opi-pinnpc, predictor: pinn}
  l1-mpc: l1-mpc           # the L1-adaptive MPC baseline (docs/l1-mpc.md), no identification
  # the paper's PINN recipe (a direct network, physics loss λ = 1) on the project's data
  # (configs/pinn/paper-onpolicy.yaml), at the gains scripts/tune.py found for it (docs/tuning.md
  # "The paper's recipe on the project's data"); seed K runs its -seedK sibling (seeded_models)
  opi-pinnpc-paper-onpolicy: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-paper-onpolicy.h5, pid_target: reference, step_weight: 1.0e-4, gains: {kd: 4, ki: 0.25, kp: 0.04419417382415922, q_pose: 0.5, q_twist: 64, qp_force: 4, qp_moment: 0.03125, qp_reg: 0.25}}
seeded_models: [opi-pinnpc-paper-onpolicy]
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
