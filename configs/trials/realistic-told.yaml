# configs/trials/realistic.yaml with the identifying controllers told a friction pyramid of 0.4,
# the low end of the ground's friction (docs/robustness.md "Ground friction"; their default is 0.6):
# the same 200 trials where the simulation stops being what the controllers assume — the robot's masses,
# inertia, CoM, leg lengths and motor strengths off the model (drawn per trial), motors with a
# lag, a speed limit and friction and a 1 ms delay each way plus IMU biases (`profile: realistic`),
# the ground's friction drawn in [0.4, 1.2] (the controllers' friction pyramids assume 0.6), payloads to
# 100 kg mounted on top (CoM 5-25 cm above the torso origin, unknown to the identification), of
# other sizes than the assumed box, 30 % of them with a sliding or sloshing part, pushes and a
# payload change in 30 % of the trials, rough ground (bumps within ±1.5 cm, a new ground per
# trial, as configs/trials/rough.yaml), sensor noise and the Kalman filter.
#   build/pinnpc trials --config configs/trials/realistic-told.yaml --out out/trials-realistic-told --jobs 2
# Its ideal twin (the same trials, every factor off): configs/trials/realistic-ideal.yaml.
robot: models/kirin/kirin.xml
trials: 200
seed: 1
controllers: [{name: cmpc, mass_model: identified, friction: 0.4}, {name: opi-pinnpc, predictor: srb-rk4, friction: 0.4},
              {name: opi-pinnpc, predictor: pinn, friction: 0.4}, {name: acql, friction: 0.4}]
duration: 13.0
payload:
  mass: [25, 100]
  com_offset_xy: [-0.05, 0.05]
  com_offset_z: [0.05, 0.25]
  box_scale: [0.5, 1.5]
  motion: {probability: 0.3, slosh_share: 0.5, fraction: [0.2, 0.6], range: [0.02, 0.08],
           frequency: [0.8, 3.0], damping_ratio: [0.05, 0.3], friction: [0.05, 0.3]}
reference: {speed: [0.0, 0.3], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}
pushes: {count: [0, 2], force: [0, 150], duration: [0.1, 0.2]}
payload_change: {probability: 0.3, mass: [0, 100]}
noise: true
estimator: kf
terrain: {type: rough, height: 0.03}
profile: realistic
ground_friction: [0.4, 1.2]
mismatch: {torso_mass: [-0.1, 0.1], leg_mass: [-0.2, 0.2], inertia: [-0.2, 0.2], com_shift_xy: [-0.02, 0.02],
           leg_length: [-0.005, 0.005], motor_strength: [-0.1, 0.1]}
