# The multi-gait PINN (docs/gaits.md "One model for every gait"): configs/pinn/trot.yaml's
# recipe with the planned stance flags as inputs (the network sees which legs the gait puts on
# the ground), trained on configs/datagen/multigait.yaml's trot, pace, bound and walk.
# Run: build/pinnpc train --config configs/pinn/multigait.yaml --data data/multigait.h5 --out models/pinn/kirin-multigait.h5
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
