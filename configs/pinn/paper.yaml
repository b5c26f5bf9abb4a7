# PINN training with the paper's schedule (Sec. IV-B): an MLP of 4 hidden layers × 96 ReLU,
# Adam (lr 1e-3) for 5000 epochs then L-BFGS; loss = data MSE + physics MSE with equal
# weights (eqs. 18–26), the identified payload ω̂ in both the inputs and the physics.
# Also trains the same network without the physics loss (the nn_data_only baseline).
# Run (from the repository root, on the paper dataset of configs/datagen/paper.yaml):
#   build/pinnpc datagen --config configs/datagen/paper.yaml --out data/paper.h5
#   build/pinnpc train --config configs/pinn/paper.yaml --data data/paper.h5 --out models/pinn/paper.h5
# Keys and choices: docs/pinn.md.
network:
  hidden_layers: 4
  hidden_width: 96
  activation: relu          # relu | tanh | silu
loss:
  physics_weight: 1.0       # λ in loss = data + λ physics (paper: 1)
  collocation_fraction: 0.25  # physics points per data pair of a mini-batch
  collocation_jitter: 0.0   # collocation at the pairs' own inputs (times t ~ U[0, t_max] fresh each epoch) …
  # … with their foot forces moved by 0.1 σ (≈ 25 N): physics points off the recorded forces.
  # The dataset is closed-loop (the forces follow the state), so the data alone cannot tell
  # the network how the robot responds to a force; the NMPC needs exactly that
  # (docs/pinn.md "The physics loss and the force response", docs/opi-pinnpc.md).
  collocation_jitter_forces: 0.1
  t_max: 0.03               # s, the MPC's step
adam:
  epochs: 5000
  lr: 1.0e-3
  lr_final: 1.0e-3          # constant, as in the paper
  batch_size: 2048
lbfgs:
  iterations: 200           # full batch, after Adam
  round: 20                 # iterations per history row (validation, best-weights check)
  history: 50
  max_pairs: 0              # 0: all training pairs
data:
  windows: [3]              # samples: T = 0.03 s at 100 Hz, the MPC's step
  stride: 3                 # non-overlapping windows: one pair per MPC step of the record
  input: commanded          # u = the controller's commanded forces (what the NMPC outputs)
  hold: mean                # the force held over the window: its mean
  exclude_pushes: true      # windows overlapping a push are left out (the push is not an input)
  split: {validation: 0.1, test: 0.1, seed: 1}   # by payload; test payloads never trained on
physics:
  gyroscopic: false         # the paper's SRB model (no −ω × Iω)
  com_offset: true          # the robot's CoM offset from the base origin
  # How the identified payload enters the physics: composite = robot and payload as one rigid
  # body (identified mass and CoM, inertia of a solid box of payload_box with that mass);
  # paper = the paper's SRB (payload inertia neglected). docs/dynamics.md, docs/pinn.md.
  payload_model: composite
  payload_box: [0.4, 0.3, 0.2]   # m, the payloads' shape (the simulator's default box)
baseline: true
seed: 1
threads: 1                  # 1 or 2; see docs/pinn.md for why 1 on a shared machine
log_every: 100
