# The hard cases (docs/tuning.md): speeds to 0.3 m/s, other headings, one or two 60–150 N pushes,
# payloads of 25–150 kg (10 cases). Keys: configs/cases/standard.yaml; one definition, read by
# `pinnpc reproduce` (`cases: {set: hard}`), `pinnpc adopt` (h01–h09 scaled to the robot) and
# scripts/cases.py.
cases:
  - {name: h01_m25_fast, mass: 25.0, com_offset: [0.0, 0.0], speed: 0.3, yaw: 2.95}
  - {name: h02_m150, mass: 150.0, com_offset: [0.0, 0.0], speed: 0.2, yaw: 2.95}
  - {name: h03_m125_yaw0.5, mass: 125.0, com_offset: [0.04, -0.03], speed: 0.25, yaw: 0.5}
  - {name: h04_m60_yaw-1.5_fast, mass: 60.0, com_offset: [-0.04, 0.04], speed: 0.3, yaw: -1.5}
  - {name: h05_m50_push100, mass: 50.0, com_offset: [0.05, 0.0], speed: 0.2, yaw: 2.95,
     pushes: [{after_trot_start: 4.0, force: [0.0, 100.0], duration: 0.2}]}
  - {name: h06_m100_push150, mass: 100.0, com_offset: [0.0, 0.0], speed: 0.2, yaw: 2.95,
     pushes: [{after_trot_start: 4.0, force: [90.0, 120.0], duration: 0.2}]}
  - {name: h07_m75_yaw1.5_2push, mass: 75.0, com_offset: [0.0, -0.04], speed: 0.3, yaw: 1.5,
     pushes: [{after_trot_start: 3.0, force: [60.0, 0.0], duration: 0.15}, {after_trot_start: 7.0, force: [0.0, -120.0], duration: 0.2}]}
  - {name: h08_m140_slow, mass: 140.0, com_offset: [-0.05, 0.03], speed: 0.1, yaw: -2.5}
  - {name: h09_m35_yaw3_push80, mass: 35.0, com_offset: [0.03, 0.03], speed: 0.3, yaw: 3.0,
     pushes: [{after_trot_start: 5.0, force: [-80.0, 0.0], duration: 0.2}]}
  - {name: h10_m110_yaw-0.5_fast, mass: 110.0, com_offset: [0.05, 0.0], speed: 0.3, yaw: -0.5}
