# The low-friction factor with every controller told a friction pyramid of the ground's 0.4 (docs/robustness.md
# "Ground friction": their default pyramid is 0.6).
# The same 20 trials in every file of this folder (the realism draws come after the others).
#   build/pinnpc trials --config configs/trials/factors/friction04-told.yaml --out out/factors/friction04-told --jobs 2
robot: models/kirin/kirin.xml
trials: 20
seed: 1
controllers: [{name: acql, friction: 0.4}, {name: cmpc, mass_model: identified, friction: 0.4}, {name: opi-pinnpc, predictor: srb-rk4, friction: 0.4},
              {name: opi-pinnpc, predictor: pinn, friction: 0.4}, {name: l1-mpc, friction: 0.4}, {name: cmpc, mass_model: nominal, friction: 0.4}]
duration: 13.0
reference: {speed: [0.0, 0.3], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}
noise: true
estimator: kf
payload: {mass: [25, 100], com_offset_xy: [-0.05, 0.05]}
ground_friction: 0.4
