# The paper's PINN recipe trained on the project's data (models/pinn/kirin-paper-onpolicy.h5 and its
# -seedK siblings, configs/pinn/paper-onpolicy.yaml) at its tuned gains, beside opi-srb, on the
# standard set (docs/tuning.md "The paper's recipe on the project's data").
# `pinnpc reproduce --config configs/reproduce/paper-pinn-onpolicy.yaml --model models/pinn/kirin-paper-onpolicy.h5 --seeds 5 --out DIR`.
title: "The paper's PINN recipe on the project's data: the standard set"
method: opi-pinnpc-paper-onpolicy   # the paper's recipe on the project's data
baseline: opi-srb        # claims are its gains over the rigid body
compare: [opi-pinnpc-paper-onpolicy, opi-srb]
controllers:              # label: a scenario `controller:` value (docs/scenarios.md)
  opi-srb: {name: opi-pinnpc, predictor: srb-rk4}   # the rigid body with the identified payload: the reference row
  # the paper's recipe on the project's data (configs/pinn/paper-onpolicy.yaml): names no model, so
  # it runs --model's file, seed K its -seedK sibling; the NMPC on the network's Jacobians (the
  # default for a direct model), at the gains scripts/tune.py found for it (36 evaluations from
  # opi-pinnpc's round-3 defaults on the tuning cases: q_pose 2, q_twist 2, r 2, kp 1/√2; then
  # round 4's 36 over its space with the force QP's weights, from that point written on the
  # round-4 defaults: ki ×4; the multipliers below are of the round-4 defaults, β = 5e-5)
  opi-pinnpc-paper-onpolicy: {name: opi-pinnpc, predictor: pinn, step_weight: 5.0e-5, gains: {kd: 8, ki: 2, kp: 0.1767766952966369, q_pose: 0.5, q_twist: 2, qp_force: 8, qp_moment: 0.125, qp_reg: 0.25}}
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
figures: [rmse_vs_payload, error_norm]
log_rate_hz: 50
retrain: {datagen: configs/datagen/default.yaml, train: configs/pinn/paper-onpolicy.yaml}
