# A small dataset for tests and the demo: the paper config (paper.yaml) with 12 instances of
# 4 s. Each instance: payload mass ~ U[25, 100] kg and CoM offset x, y ~ U[-5, 5] cm on the
# torso; OPI identification phase (≤ 3 s, standing) for ω̂; then the convex MPC trot (its
# model given the identified payload) with per-instance commands and two pushes.
# Run: build/pinnpc datagen --config configs/datagen/quick.yaml --out data/quick.h5
# Layout and choices: docs/data.md.
robot: models/kirin/kirin.xml
seed: 1
instances: 12
duration: 4.0             # s recorded per instance (from the trot start): 400 samples
sample_rate: 100.0        # Hz
payload:
  mass: [25.0, 100.0]     # kg, uniform
  com_offset_xy: [-0.05, 0.05]  # m, x and y independently uniform, torso frame
  com_offset_z: 0.0       # m
identification: {method: opi, max_time: 3.0}
controller: {name: cmpc, mass_model: estimate}
gait: {type: trot, period: 0.4, duty: 0.5}
excitation:
  yaw: 2.95               # rad, the paper's heading
  speed: [0.0, 0.3]       # m/s, forward speed command
  height: [0.36, 0.40]    # m, base height command
  pitch: [-0.10, 0.0]     # rad, pitch command
  pushes: 2               # per instance, one in each half of the record
  push_force: [40.0, 120.0]   # N, horizontal, direction uniform
  push_duration: [0.1, 0.2]   # s
  push_margin: 0.5        # s, none in the first and last half second
replacement: {max_attempts: 10}
fall: {height_fraction: 0.5, tilt: 0.8}
