# The trot-only PINN, models/pinn/kirin-trot.h5 — the shipped default until session 26 (docs/pinn.md
# "The shipped default model"; the default now learns every gait: configs/pinn/default.yaml): the
# residual form (one RK4 step of the composite rigid body of robot and identified payload, plus
# the network's term), the feet's forces among its inputs, no contact inputs, trained on the
# on-policy excited trots with payload draws of 25-150 kg (configs/datagen/trot.yaml; the same
# recipe on the 25-100 kg draws of onpolicy.yaml is models/pinn/kirin-residual-100kg.h5)
# with the data loss alone (λ = 0: the physics enters through the residual form; a physics loss
# on top did worse in closed loop, docs/pinn.md's ablation), weights kept at the lowest rollout +
# force-response error. The ablation's short schedule. The same network with the planned stance
# flags as inputs (configs/pinn/ablation/default-contact.yaml) did slightly worse on the tuning
# cases (docs/pinn.md). `pinnpc adopt` trains this recipe on a robot's data, with and without the
# force inputs (docs/adopt.md).
# Run: build/pinnpc datagen --config configs/datagen/trot.yaml --out data/trot.h5
#      build/pinnpc train --config configs/pinn/trot.yaml --data data/trot.h5 --out models/pinn/kirin-trot.h5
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
physics: {gyroscopic: false, com_offset: true, payload_model: composite, payload_box: [0.4, 0.3, 0.2]}
baseline: false
seed: 1
threads: 1
log_every: 50
