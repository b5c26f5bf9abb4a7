# The standard cases: the paper's trot (docs/reproduce.md) — 25/50/75/100 kg × four payload CoM
# offsets, 0.2 m/s along yaw 2.95 rad, no pushes (16 cases).
#
# The one definition of this set: `pinnpc reproduce` campaigns name it (`cases: {set: standard}`),
# `pinnpc adopt` scales four of its cases to the robot (docs/adopt.md), scripts/cases.py reads it;
# the binary embeds this file when it is built. Keys of a case (docs/reproduce.md "Case sets"):
#   name      the run folder ([A-Za-z0-9._+-], not starting with '.')
#   mass      kg, the payload (unknown to every controller but the oracle)
#   com_offset [x, y] m, the payload CoM in the torso frame, from the torso origin (z = 0)
#   speed     m/s forward; yaw rad, the heading
#   pushes    [{after_trot_start: s, force: [x, y] N (world), duration: s}], timed from the start
#             of the trot (OPI ≤ 3 s and 0.5 s standing for an identifying controller)
cases:
  - {name: m25, mass: 25.0, com_offset: [0.0, 0.0], speed: 0.2, yaw: 2.95}
  - {name: m25_x+0.05, mass: 25.0, com_offset: [0.05, 0.0], speed: 0.2, yaw: 2.95}
  - {name: m25_y-0.04, mass: 25.0, com_offset: [0.0, -0.04], speed: 0.2, yaw: 2.95}
  - {name: m25_x-0.05_y+0.03, mass: 25.0, com_offset: [-0.05, 0.03], speed: 0.2, yaw: 2.95}
  - {name: m50, mass: 50.0, com_offset: [0.0, 0.0], speed: 0.2, yaw: 2.95}
  - {name: m50_x+0.05, mass: 50.0, com_offset: [0.05, 0.0], speed: 0.2, yaw: 2.95}
  - {name: m50_y-0.04, mass: 50.0, com_offset: [0.0, -0.04], speed: 0.2, yaw: 2.95}
  - {name: m50_x-0.05_y+0.03, mass: 50.0, com_offset: [-0.05, 0.03], speed: 0.2, yaw: 2.95}
  - {name: m75, mass: 75.0, com_offset: [0.0, 0.0], speed: 0.2, yaw: 2.95}
  - {name: m75_x+0.05, mass: 75.0, com_offset: [0.05, 0.0], speed: 0.2, yaw: 2.95}
  - {name: m75_y-0.04, mass: 75.0, com_offset: [0.0, -0.04], speed: 0.2, yaw: 2.95}
  - {name: m75_x-0.05_y+0.03, mass: 75.0, com_offset: [-0.05, 0.03], speed: 0.2, yaw: 2.95}
  - {name: m100, mass: 100.0, com_offset: [0.0, 0.0], speed: 0.2, yaw: 2.95}
  - {name: m100_x+0.05, mass: 100.0, com_offset: [0.05, 0.0], speed: 0.2, yaw: 2.95}
  - {name: m100_y-0.04, mass: 100.0, com_offset: [0.0, -0.04], speed: 0.2, yaw: 2.95}
  - {name: m100_x-0.05_y+0.03, mass: 100.0, com_offset: [-0.05, 0.03], speed: 0.2, yaw: 2.95}
