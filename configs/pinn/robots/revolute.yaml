# The revolute robot's PINN, models/pinn/revolute.h5 (docs/robots.md): the shipped Kirin model's
# recipe (configs/pinn/default.yaml: residual form, no contact inputs, data loss alone, the
# ablation's schedule) on the revolute robot's on-policy data, with its payload box.
# Run: build/pinnpc datagen --config configs/datagen/robots/revolute.yaml --out data/revolute.h5
#      build/pinnpc train --config configs/pinn/robots/revolute.yaml --data data/revolute.h5 --out models/pinn/revolute.h5
network: {hidden_layers: 4, hidden_width: 96, activation: relu, form: residual, inputs: {contact: false}}
selection: {criterion: combined, every: 5, rollout_steps: 10, rollout_starts: 500, force_points: 500}
loss: {physics_weight: 0.0, collocation_fraction: 0.25, t_max: 0.03, collocation_jitter_forces: 0.1}
adam: {epochs: 400, lr: 1.0e-3, lr_final: 1.0e-4, batch_size: 512}
lbfgs: {iterations: 40, round: 20, history: 50}
data:
  windows: [3]
  stride: 3
  input: commanded
  hold: mean
  exclude_pushes: true
  split: {validation: 0.1, test: 0.1, seed: 1}
physics: {gyroscopic: false, com_offset: true, payload_model: composite, payload_box: [0.2, 0.15, 0.1]}
baseline: false
seed: 1
threads: 1
log_every: 50
