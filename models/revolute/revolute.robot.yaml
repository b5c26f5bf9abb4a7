# The revolute robot's map (sim/robot_map.hpp, docs/robots.md): it uses pinnpc's names, so only
# its per-robot setting is here. Payloads up to twice the robot's 12.45 kg.
payload_mass_max: 25.0
# A payload's default inertia: a solid box of 0.2 x 0.15 x 0.1 m (Kirin's is 0.4 x 0.3 x 0.2 m:
# half its torso's length, as here).
payload_box: [0.2, 0.15, 0.1]
