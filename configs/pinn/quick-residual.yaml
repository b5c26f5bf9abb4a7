# The quick training of `pinnpc reproduce --quick --retrain` (configs/reproduce/quick.yaml): the
# trot-only model's form (configs/pinn/trot.yaml: one RK4 step of the composite rigid body of
# robot and identified payload plus the network's term, no contact inputs, data loss alone) on
# the small dataset of configs/datagen/quick.yaml, with the short schedule of quick.yaml. The
# paper's direct network (quick.yaml) trained this briefly does not carry the NMPC through the
# quick trot; the residual form starts from the rigid body and does (docs/reproduce.md).
# Run (from the repository root):
#   build/pinnpc datagen --config configs/datagen/quick.yaml --out data/quick.h5
#   build/pinnpc train --config configs/pinn/quick-residual.yaml --data data/quick.h5 --out data/quick-residual.h5
network: {hidden_layers: 4, hidden_width: 96, activation: relu, form: residual, inputs: {contact: false}}
selection: {criterion: combined, every: 5, rollout_steps: 10, rollout_starts: 200, force_points: 200}
loss: {physics_weight: 0.0, collocation_fraction: 0.25, t_max: 0.03, collocation_jitter_forces: 0.1}
adam: {epochs: 300, lr: 1.0e-3, lr_final: 1.0e-4, batch_size: 512}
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
