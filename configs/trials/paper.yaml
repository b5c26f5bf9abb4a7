# A randomized campaign (docs/trials.md): 200 trials of acql and opi-pinnpc with
# random payloads, references, pushes and a payload change in 30 % of the trials, sensor noise
# and the Kalman filter, on flat ground.
#   build/pinnpc trials --config configs/trials/paper.yaml --out out/trials-paper --jobs 2
robot: models/kirin/kirin.xml
trials: 200
seed: 1
controllers: [acql, {name: opi-pinnpc, predictor: pinn}]
duration: 13.0
payload: {mass: [25, 225], com_offset_xy: [-0.06, 0.06]}
reference: {speed: [0.0, 0.3], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}
pushes: {count: [0, 2], force: [0, 150], duration: [0.1, 0.2]}
payload_change: {probability: 0.3, mass: [0, 150]}
noise: true
estimator: kf
terrain: {type: flat}
