# One factor of the gap to a real robot alone (docs/robustness.md "Each factor alone"): a sloshing payload: half its mass on a 1.5 Hz spring, damping ratio 0.1, ±5 cm of travel.
# The same 20 trials in every file of this folder (the realism draws come after the others).
#   build/pinnpc trials --config configs/trials/factors/slosh.yaml --out out/factors/slosh --jobs 2
robot: models/kirin/kirin.xml
trials: 20
seed: 1
controllers: [acql, {name: cmpc, mass_model: identified}, {name: opi-pinnpc, predictor: srb-rk4},
              {name: opi-pinnpc, predictor: pinn}, l1-mpc, {name: cmpc, mass_model: nominal}]
duration: 13.0
reference: {speed: [0.0, 0.3], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}
noise: true
estimator: kf
payload: {mass: [25, 100], com_offset_xy: [-0.05, 0.05], motion: {probability: 1, slosh_share: 1, fraction: 0.5, range: 0.05, frequency: 1.5, damping_ratio: 0.1}}
