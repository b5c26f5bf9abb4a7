# The Python tests' reproduce campaign (tests/python/test_campaigns.py): OPI-PINNPC against ACQL
# on one 2.5 s case (identification ≤ 1 s, then the trot), no video, one figure.
title: "pinnpc.reproduce test campaign"
method: opi-pinnpc
baseline: acql
controllers:
  acql: acql
  opi-pinnpc: {name: opi-pinnpc, predictor: pinn}
scenario:
  robot: models/kirin/kirin.xml
  duration: 2.5
  seed: 1
  identification: {enabled: true, max_time: 1.0}
  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
  gait: {type: trot, period: 0.4, duty: 0.5}
cases:
  - {name: m40, mass: 40.0}
sets:
  paper: [m40]
headline: m40
convergence: {position_m: 0.005, orientation_rad: 0.01, window_s: 0.4}
figures: [pos_error]
log_rate_hz: 50
