# A hand-written datagen recipe for the light-leg Kirin (docs/robots.md; `pinnpc adopt` writes its own): configs/datagen/trot.yaml (the
# trot-only Kirin model's recipe, which adopt scales) on models/kirin-light/kirin-light.xml — the same robot mass,
# payloads, excitation and on-policy controller (OPI, then cmpc with ω̂ and its tuned defaults
# fitted to the robot: control/robot_scale.hpp; on this robot every factor but the leg mass is 1).
# Run: build/pinnpc datagen --config configs/datagen/robots/kirin-light.yaml --out data/kirin-light.h5
# Keys and layout: docs/data.md.
robot: models/kirin-light/kirin-light.xml
seed: 1
instances: 100
duration: 10.0            # s recorded per instance (from the trot start): 1000 samples
sample_rate: 100.0        # Hz
payload:
  mass: [25.0, 150.0]     # kg, uniform
  com_offset_xy: [-0.05, 0.05]  # m, x and y independently uniform, torso frame
  com_offset_z: 0.0       # m
identification: {method: opi, max_time: 3.0}
controller: {name: cmpc, mass_model: estimate, defaults: tuned}
gait: {type: trot, period: 0.4, duty: 0.5}
excitation:
  yaw: [-3.141592653589793, 3.141592653589793]  # rad, initial heading over the full circle
  speed: [0.0, 0.3]       # m/s, forward speed commands (the first and every new one)
  speed_interval: [2.0, 4.0]  # s between new speed commands during the trot
  height: [0.36, 0.40]    # m, base height command
  pitch: [-0.10, 0.0]     # rad, pitch command
  pushes: 2               # per instance, one in each half of the record
  push_force: [40.0, 120.0]   # N, horizontal, direction uniform
  push_duration: [0.1, 0.2]   # s
  push_margin: 1.0        # s, none in the first and last second
  force_dither:
    amplitude: 40.0       # N, sigma per world axis of each stance foot's added force
    bandwidth: 10.0       # Hz, cut-off of the 4th-order Butterworth low-pass
replacement: {max_attempts: 10}
fall: {height_fraction: 0.5, tilt: 0.8}
