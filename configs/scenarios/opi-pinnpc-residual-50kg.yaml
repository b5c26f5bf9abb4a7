# OPI-PINNPC with the residual PINN (models/pinn/kirin-residual-contact.h5: one SRB RK4 step +
# a network with the planned stance flags as inputs, data + physics loss; docs/pinn.md "Model
# options"): identification (≤ 3 s standing), then 10 s of trot at 0.2 m/s carrying 50 kg at
# (0.05, 0) m unknown to the controller. An ablation row (paper data, λ = 1; docs/pinn.md):
# the default model (models/pinn/kirin-default.h5) is the on-policy residual network.
robot: models/kirin/kirin.xml
controller: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-residual-contact.h5}
duration: 13.5
seed: 1
payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}
identification: {enabled: true, max_time: 3.0}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
