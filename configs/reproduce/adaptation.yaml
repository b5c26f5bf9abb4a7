# Online adaptation (docs/pinn.md "Online adaptation"): the gait campaign's cases (trot, pace,
# bound and walk with 25-100 kg at the paper's 0.2 m/s) with the NMPC's model adapted while walking
# (`adaptation: rls`) beside the same controllers without it: opi-srb and opi-pinnpc with the
# trot-only PINN (models/pinn/kirin-trot.h5, the default until session 26) each with and without,
# the default multi-gait PINN (offline) as the target, and OPI + cMPC.
# `pinnpc reproduce --config configs/reproduce/adaptation.yaml [--seeds 5] --out DIR`.
title: "Online adaptation of the NMPC's model in every gait"
method: opi-pinnpc-trot-rls   # the adaptive variant of the trot-only PINN
baseline: opi-pinnpc-trot     # the same controller offline
compare: [opi-pinnpc-trot-rls, opi-pinnpc-trot]
controllers:
  opi-cmpc: {name: cmpc, mass_model: identified}
  opi-srb: {name: opi-pinnpc, predictor: srb-rk4}
  opi-srb-rls: {name: opi-pinnpc, predictor: srb-rk4, adaptation: rls}
  opi-pinnpc-trot: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-trot.h5}
  opi-pinnpc-trot-rls: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-trot.h5, adaptation: rls}
  opi-pinnpc: {name: opi-pinnpc, predictor: pinn}   # the default, multi-gait model: the target
seeded_models: [opi-pinnpc-trot, opi-pinnpc-trot-rls]   # seed K runs kirin-trot-seedK.h5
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
headline: pace_m50
convergence: {position_m: 0.005, orientation_rad: 0.01, window_s: 0.4}
figures: [pos_error, ori_error, error_norm, rmse_vs_payload]
log_rate_hz: 50
retrain: {datagen: configs/datagen/default.yaml, train: configs/pinn/default.yaml}   # the default recipe
