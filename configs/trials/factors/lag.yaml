# One factor of the gap to a real robot alone (docs/robustness.md "Each factor alone"): the motors' torque lag, a first-order 3 ms time constant (the realistic profile's).
# The same 20 trials in every file of this folder (the realism draws come after the others).
#   build/pinnpc trials --config configs/trials/factors/lag.yaml --out out/factors/lag --jobs 2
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
actuators: {lag: 0.003}
