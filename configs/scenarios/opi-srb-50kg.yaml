# The opi-pinnpc controller with the SRB-RK4 model as the NMPC's predictor instead of the PINN
# (an ablation: identification, NMPC + PID, the physics model): as opi-pinnpc-50kg.yaml.
robot: models/kirin/kirin.xml
controller: {name: opi-pinnpc, predictor: srb-rk4, step_weight: 1.0e-4}
duration: 13.5
seed: 1
payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}
identification: {enabled: true, max_time: 3.0}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
