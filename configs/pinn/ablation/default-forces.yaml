# configs/pinn/default.yaml with the feet's forces among the network's inputs (as the trot-only
# model configs/pinn/trot.yaml has them): the candidate the default was chosen over in session 26
# (docs/gaits.md "One model for every gait": 4 % higher in the all-gait tuning cost, one seed).
# Run: build/pinnpc train --config configs/pinn/ablation/default-forces.yaml --data data/default.h5 --out M.h5
network: {hidden_layers: 4, hidden_width: 96, activation: relu, form: residual, inputs: {contact: true}}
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
physics: {gyroscopic: false, com_offset: true, payload_model: composite, payload_box: [0.4, 0.3, 0.2]}
baseline: false
seed: 1
threads: 1
log_every: 50
