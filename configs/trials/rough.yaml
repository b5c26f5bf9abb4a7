# A randomized campaign (docs/trials.md): 200 trials of acql and opi-pinnpc with
# random payloads, references, pushes and a payload change in 30 % of the trials, sensor noise
# and the Kalman filter, on rough ground: bumps within ±1.5 cm (3 cm peak to peak), a new ground
# per trial (its seed is the trial's), flat within 0.5 m of the start (docs/scenarios.md "Terrain").
#   build/pinnpc trials --config configs/trials/rough.yaml --out out/trials-rough --jobs 2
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
terrain: {type: rough, height: 0.03}
