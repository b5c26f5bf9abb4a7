# One factor of the gap to a real robot alone (docs/robustness.md "Each factor alone"): the ground's friction coefficient 0.4 (the controllers' friction pyramids assume 0.6).
# The same 20 trials in every file of this folder (the realism draws come after the others).
#   build/pinnpc trials --config configs/trials/factors/friction04.yaml --out out/factors/friction04 --jobs 2
robot: models/kirin/kirin.xml
trials: 20
seed: 1
controllers: [acql, {name: cmpc, mass_model: identified}, {name: opi-pinnpc, predictor: srb-rk4},
              {name: opi-pinnpc, predictor: pinn}, l1-mpc, {name: cmpc, mass_model: nominal}]
duration: 13.0
reference: {speed: [0.0, 0.3], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}
noise: true
estimator: kf
payload: {mass: [25, 100], com_offset_xy: [-0.05, 0.05]}
ground_friction: 0.4
