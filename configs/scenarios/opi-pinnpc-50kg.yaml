# OPI-PINNPC, the paper's method: payload identification (≤ 3 s standing), then 10 s of trot at
# 0.2 m/s with the NMPC predicting with the PINN (models/pinn/kirin-default.h5) plus PID,
# carrying 50 kg at (0.05, 0) m unknown to the controller. docs/opi-pinnpc.md.
robot: models/kirin/kirin.xml
controller: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-default.h5}
duration: 13.5
seed: 1
payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}
identification: {enabled: true, max_time: 3.0}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
