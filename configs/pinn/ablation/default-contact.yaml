# Ablation row: the trot-only model (the default until session 26) with the planned stance flags as inputs (docs/pinn.md, the
# ablation at the current defaults; models/pinn/kirin-default-contact.h5, the default before the
# tuning cases ranked the two): configs/pinn/trot.yaml with inputs.contact true — the residual form, λ = 0, the
# short schedule, the same data (on-policy excited).
# Run: build/pinnpc train --config configs/pinn/ablation/default-contact.yaml --data data/onpolicy.h5 --out M.h5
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
