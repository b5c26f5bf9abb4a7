# A hand-written datagen recipe for the revolute robot (docs/robots.md; `pinnpc adopt` writes its own, scaled to the found trotting bound): configs/datagen/trot.yaml's
# recipe (on-policy excited trots: OPI, then cmpc with ω̂ and its tuned defaults, here fitted
# to the robot by control/robot_scale.hpp) on models/revolute/revolute.xml, with every
# dimensional value scaled as the controllers' are: payloads to 1.5x the robot's mass
# (Kirin: 25-150 kg of 50 kg; here 3-18 kg of 12.45 kg) and offsets to 0.02 m, base heights
# around its 0.3 m, pushes and the force dither in proportion to its mass (x 0.25).
# Run: build/pinnpc datagen --config configs/datagen/robots/revolute.yaml --out data/revolute.h5
# Keys and layout: docs/data.md.
robot: models/revolute/revolute.xml
seed: 1
instances: 100
duration: 10.0            # s recorded per instance (from the trot start): 1000 samples
sample_rate: 100.0        # Hz
payload:
  mass: [3.0, 18.0]       # kg, uniform (the excited trots fall from about 24 kg: 2x is for standing)
  com_offset_xy: [-0.02, 0.02]  # m, x and y independently uniform, torso frame
  com_offset_z: 0.0       # m
identification: {method: opi, max_time: 3.0}
controller: {name: cmpc, mass_model: estimate, defaults: tuned}
gait: {type: trot, period: 0.4, duty: 0.5}
excitation:
  yaw: [-3.141592653589793, 3.141592653589793]  # rad, initial heading over the full circle
  speed: [0.0, 0.3]       # m/s, forward speed commands (the first and every new one)
  speed_interval: [2.0, 4.0]  # s between new speed commands during the trot
  height: [0.285, 0.315]  # m, base height command
  pitch: [-0.10, 0.0]     # rad, pitch command
  pushes: 2               # per instance, one in each half of the record
  push_force: [10.0, 30.0]    # N, horizontal, direction uniform
  push_duration: [0.1, 0.2]   # s
  push_margin: 1.0        # s, none in the first and last second
  force_dither:
    amplitude: 10.0       # N, sigma per world axis of each stance foot's added force
    bandwidth: 10.0       # Hz, cut-off of the 4th-order Butterworth low-pass
replacement: {max_attempts: 10}
fall: {height_fraction: 0.5, tilt: 0.8}
