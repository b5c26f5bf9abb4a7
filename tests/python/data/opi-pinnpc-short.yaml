# The Python tests' short opi-pinnpc run (tests/python): identification (≤ 1 s), then the NMPC
# with the shipped PINN — 2.5 s in all.
robot: models/kirin/kirin.xml
controller: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-default.h5}
duration: 2.5
seed: 1
payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}
identification: {enabled: true, max_time: 1.0}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
