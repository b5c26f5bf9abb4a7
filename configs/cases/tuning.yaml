# The tuning cases (docs/tuning.md): disjoint from the standard and hard sets (other masses,
# offsets, speeds, headings, pushes); every decision is taken on these (8 cases). Keys:
# configs/cases/standard.yaml; one definition, read by `pinnpc reproduce` (`cases: {set: tuning}`),
# `pinnpc adopt` (scaled to the robot) and scripts/cases.py.
cases:
  - {name: t1_m40, mass: 40.0, com_offset: [0.02, 0.02], speed: 0.15, yaw: 2.0}
  - {name: t2_m65, mass: 65.0, com_offset: [-0.02, -0.03], speed: 0.25, yaw: -1.0}
  - {name: t3_m90, mass: 90.0, com_offset: [0.04, -0.02], speed: 0.20, yaw: 0.3}
  - {name: t4_m130, mass: 130.0, com_offset: [-0.03, 0.01], speed: 0.10, yaw: 2.95}
  - {name: t5_m55_push90, mass: 55.0, com_offset: [0.0, 0.03], speed: 0.28, yaw: -2.8,
     pushes: [{after_trot_start: 4.0, force: [0.0, 90.0], duration: 0.2}]}
  - {name: t6_m115_push120, mass: 115.0, com_offset: [0.03, 0.03], speed: 0.22, yaw: 1.2,
     pushes: [{after_trot_start: 5.0, force: [-70.0, -100.0], duration: 0.2}]}
  - {name: t7_m145, mass: 145.0, com_offset: [0.04, 0.03], speed: 0.15, yaw: -0.7}
  - {name: t8_m90_push150, mass: 90.0, com_offset: [-0.03, 0.0], speed: 0.25, yaw: 2.4,
     pushes: [{after_trot_start: 4.0, force: [100.0, -110.0], duration: 0.2}]}
