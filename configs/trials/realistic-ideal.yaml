# The ideal twin of configs/trials/realistic.yaml (docs/robustness.md): the same 200 trials (the
# same payload masses and xy offsets, references, pushes and payload changes: the realism draws
# come after these, so a config without them draws the same values) with every realism factor
# off — the robot as modelled, ideal motors, no delay, no IMU bias, flat ground of the model's friction, rigid
# payloads at the torso origin's height with the assumed box. The degradation ratios divide the
# realistic campaign's figures by these, trial by trial (scripts/robustness_table.py).
#   build/pinnpc trials --config configs/trials/realistic-ideal.yaml --out out/trials-realistic-ideal --jobs 2
robot: models/kirin/kirin.xml
trials: 200
seed: 1
controllers: [acql, {name: cmpc, mass_model: identified}, {name: opi-pinnpc, predictor: srb-rk4},
              {name: opi-pinnpc, predictor: pinn}, l1-mpc, {name: cmpc, mass_model: nominal}]
duration: 13.0
payload: {mass: [25, 100], com_offset_xy: [-0.05, 0.05]}
reference: {speed: [0.0, 0.3], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}
pushes: {count: [0, 2], force: [0, 150], duration: [0.1, 0.2]}
payload_change: {probability: 0.3, mass: [0, 100]}
noise: true
estimator: kf
