# Every gait (docs/gaits.md): the paper set's four centred payloads (25-100 kg, the paper's 0.2 m/s
# along yaw 2.95 rad) in trot, pace, bound and walk, each at its gait's default period and duty
# (docs/locomotion.md "Gaits"); the default PINN (multi-gait since session 26, its five seeds) and
# the trot-only model it replaced (models/pinn/kirin-trot.h5, its five seeds) and the default with
# the online adaptation beside the other controllers.
# `pinnpc reproduce --config configs/reproduce/gaits.yaml --seeds 5 --out DIR` (docs/reproduce.md).
title: "OPI-PINNPC in every gait: trot, pace, bound, walk with 25-100 kg"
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
  opi-pinnpc-rls: {name: opi-pinnpc, predictor: pinn, adaptation: rls}   # the default with the online adaptation (docs/pinn.md)
  l1-mpc: l1-mpc           # the L1-adaptive MPC baseline (docs/l1-mpc.md), no identification
  opi-pinnpc-trot: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-trot.h5}   # the trot-only model, the default until session 26
seeded_models: [opi-pinnpc-trot]   # seed K runs kirin-trot-seedK.h5
scenario:                 # the keys every run shares (docs/scenarios.md; not controller, payload)
  robot: models/kirin/kirin.xml
  duration: 13.5          # s: OPI (<= 3 s) + 0.5 s stand + >= 10 s of trot
  seed: 1
  identification: {enabled: true, max_time: 3.0}
  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}   # the paper's trot
  gait: {type: trot, period: 0.4, duty: 0.5}   # each case replaces it (its gait, at that gait's defaults)
  estimator: kf            # the scenario default, the Kalman filter (docs/estimator.md)
  noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
                           # docs/ident.md's "noise on" sensors, seeded by `seed` (--seeds K: seed + K - 1)
cases:
  - {name: trot_m25, mass: 25.0, scenario: {gait: {type: trot, period: 0.4, duty: 0.5}}}
  - {name: trot_m50, mass: 50.0, scenario: {gait: {type: trot, period: 0.4, duty: 0.5}}}
  - {name: trot_m75, mass: 75.0, scenario: {gait: {type: trot, period: 0.4, duty: 0.5}}}
  - {name: trot_m100, mass: 100.0, scenario: {gait: {type: trot, period: 0.4, duty: 0.5}}}
  - {name: pace_m25, mass: 25.0, scenario: {gait: {type: pace}}}
  - {name: pace_m50, mass: 50.0, scenario: {gait: {type: pace}}}
  - {name: pace_m75, mass: 75.0, scenario: {gait: {type: pace}}}
  - {name: pace_m100, mass: 100.0, scenario: {gait: {type: pace}}}
  - {name: bound_m25, mass: 25.0, scenario: {gait: {type: bound}}}
  - {name: bound_m50, mass: 50.0, scenario: {gait: {type: bound}}}
  - {name: bound_m75, mass: 75.0, scenario: {gait: {type: bound}}}
  - {name: bound_m100, mass: 100.0, scenario: {gait: {type: bound}}}
  - {name: walk_m25, mass: 25.0, scenario: {gait: {type: walk}}}
  - {name: walk_m50, mass: 50.0, scenario: {gait: {type: walk}}}
  - {name: walk_m75, mass: 75.0, scenario: {gait: {type: walk}}}
  - {name: walk_m100, mass: 100.0, scenario: {gait: {type: walk}}}
sets:
  paper: [trot_m25, trot_m50, trot_m75, trot_m100]   # the RMSE bars: the trot's
headline: bound_m50
convergence: {position_m: 0.005, orientation_rad: 0.01, window_s: 0.4}
figures: [pos_error, ori_error, error_norm, rmse_vs_payload]
log_rate_hz: 50
retrain: {datagen: configs/datagen/default.yaml, train: configs/pinn/default.yaml}   # the default recipe (the trot row names its model)
