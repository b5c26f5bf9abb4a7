# Trot 0.3 m/s (reached over a 0.5 s ramp) for 10 s with a payload of the robot's mass at (0.05,
# 0) m, unknown to the controller (opi-pinnpc: OPI, then the trot): Kirin with 1 kg legs
# (models/kirin-light/kirin- light.xml, 50 kg). The reference height is the robot's standing
# height (the scenario default); the controller's defaults are fitted to the robot
# (control/robot_scale.hpp); the NMPC predicts with the robot's own PINN. docs/robots.md.
robot: models/kirin-light/kirin-light.xml
controller: {name: opi-pinnpc, predictor: pinn}   # the robot map's PINN, models/kirin-light/kirin-light.pinn.h5 (pinnpc adopt)
duration: 13.5
seed: 1
payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}
identification: {enabled: true, max_time: 3.0}
reference: {speed: 0.3, pitch: -0.05, yaw: 2.95, ramp_time: 0.5}
gait: {type: trot, period: 0.4, duty: 0.5}
