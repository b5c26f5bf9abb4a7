# One factor of the gap to a real robot alone (docs/robustness.md "Each factor alone"): the simulated robot off its model: torso mass ±10 %, leg masses and inertia ±20 %, the torso CoM ±2 cm, leg lengths ±5 mm, each motor's strength ±10 %, drawn per trial.
# The same 20 trials in every file of this folder (the realism draws come after the others).
#   build/pinnpc trials --config configs/trials/factors/mismatch.yaml --out out/factors/mismatch --jobs 2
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
mismatch: {torso_mass: [-0.1, 0.1], leg_mass: [-0.2, 0.2], inertia: [-0.2, 0.2], com_shift_xy: [-0.02, 0.02],
           leg_length: [-0.005, 0.005], motor_strength: [-0.1, 0.1]}
