# opi-pinnpc on 3 cm rough ground (bumps within ±1.5 cm, seed 1, flat within 0.5 m of the start;
# docs/scenarios.md "Terrain"): identification (≤ 3 s standing), then 10 s of trot at 0.2 m/s with
# 50 kg at (0.05, 0) m. The controller is blind: it assumes flat ground at z = 0.
robot: models/kirin/kirin.xml
controller: {name: opi-pinnpc, predictor: pinn}
duration: 13.5
seed: 1
payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}
identification: {enabled: true, max_time: 3.0}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
terrain: {type: rough, height: 0.03}
