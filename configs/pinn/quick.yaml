# A quick PINN training for the demo and the tests (minutes on one core): the paper's network
# (4 hidden layers × 96 ReLU) and loss, a short schedule. Also trains the data-only baseline.
# Run (from the repository root):
#   build/pinnpc datagen --config configs/datagen/quick.yaml --out data/quick.h5
#   build/pinnpc train --config configs/pinn/quick.yaml --data data/quick.h5 --out data/quick-pinn.h5
#   build/pinnpc eval-model --model data/quick-pinn.h5 --data data/quick.h5 --out data/quick-eval
# Keys and choices: docs/pinn.md.
network: {hidden_layers: 4, hidden_width: 96, activation: relu}
loss: {physics_weight: 1.0, collocation_fraction: 0.25, t_max: 0.03, collocation_jitter_forces: 0.1}  # as paper.yaml
adam: {epochs: 300, lr: 1.0e-3, lr_final: 1.0e-4, batch_size: 512}
lbfgs: {iterations: 40, round: 20, history: 50}
data:
  windows: [3]
  stride: 3
  input: commanded
  hold: mean
  exclude_pushes: true
  split: {validation: 0.1, test: 0.1, seed: 1}
physics:                    # as configs/pinn/paper.yaml
  gyroscopic: false
  com_offset: true
  payload_model: composite
  payload_box: [0.4, 0.3, 0.2]
baseline: true
seed: 1
threads: 1
log_every: 50
