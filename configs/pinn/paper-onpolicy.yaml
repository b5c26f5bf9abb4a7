# The paper's PINN recipe on the project's data: models/pinn/kirin-paper-onpolicy.h5 (seed 1) and
# kirin-paper-onpolicy-seedK.h5 (--seed K, K = 2..5). The paper's network and loss — a direct
# network of the state over one MPC step, 4 x 96 ReLU, data + physics loss with λ = 1 (the
# composite payload, force-jittered physics points), weights kept at the lowest validation total
# loss — on the short schedule every model here shares (400 Adam epochs + 40 L-BFGS iterations;
# the paper's 5000 epochs, configs/pinn/paper.yaml, were level with it on the tuning cases), trained
# on the trot-only data (configs/datagen/trot.yaml), as the residual trot model kirin-trot.h5 is. docs/pinn.md
# "The physics loss where the paper says it matters", docs/tuning.md "The paper's recipe on the
# project's data".
# Run: build/pinnpc datagen --config configs/datagen/trot.yaml --out data/trot.h5
#      build/pinnpc train --config configs/pinn/paper-onpolicy.yaml --data data/trot.h5 --out models/pinn/kirin-paper-onpolicy.h5
network: {hidden_layers: 4, hidden_width: 96, activation: relu, form: direct, inputs: {contact: false}}
selection: {criterion: val_total, every: 5, rollout_steps: 10, rollout_starts: 500, force_points: 500}
loss: {physics_weight: 1.0, collocation_fraction: 0.25, t_max: 0.03, collocation_jitter_forces: 0.1}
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
