# OPI-PINNPC with continuous identification (beyond the paper; docs/ident.md): 50 kg at (0.05, 0) m
# during the identification (≤ 3 s standing) and the first part of the trot, then at t = 8 s the
# payload becomes 100 kg at (−0.03, 0.02) m — mass doubled and the CoM moved. The identifier
# keeps running on the stance feet, detects the change from its residual and re-converges; the
# new ω̂ = [m̂_p, p̂] goes to the NMPC's PINN prediction, the PID wrench, the force QP and the
# footholds. docs/ident.md "Continuous identification during the trot", docs/opi-pinnpc.md.
robot: models/kirin/kirin.xml
controller: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-default.h5}
duration: 13.0
seed: 1
payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}
identification: {enabled: true, max_time: 3.0, continuous: true}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
events:
  - {time: 8.0, type: payload, mass: 100.0, com_offset: [-0.03, 0.02, 0.0]}
