# The shipped default PINN, models/pinn/kirin-default.h5 and its -seedK siblings (docs/gaits.md
# "One model for every gait", docs/pinn.md "The shipped default model"): one network for every
# gait. The residual form (one RK4 step of the composite rigid body of robot and identified
# payload, plus the network's term), the planned stance flags among its inputs and the feet's
# forces not (its force response is the composite rigid body's by construction; the network's
# term depends on the state and the stance), trained on configs/datagen/default.yaml's trots,
# paces, bounds and walks with the data loss alone (λ = 0), weights kept at the lowest rollout +
# force-response error. Chosen in session 26 on the tuning cases of every gait over
# configs/pinn/ablation/default-forces.yaml (the same with force inputs), the multi-gait model of
# 100 instances and the trot-only model (configs/pinn/trot.yaml).
# Run: build/pinnpc datagen --config configs/datagen/default.yaml --out data/default.h5
#      build/pinnpc train --config configs/pinn/default.yaml --data data/default.h5 --out models/pinn/kirin-default.h5   (7 min, one thread)
network: {hidden_layers: 4, hidden_width: 96, activation: relu, form: residual, inputs: {contact: true, forces: false}}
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
