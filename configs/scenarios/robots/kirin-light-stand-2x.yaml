# Stand 10 s with a payload of twice the robot's mass: Kirin with 1 kg legs (models/kirin-light/kirin-light.xml, 50 kg).
# The stand controller's Kirin gains fitted to the robot (control/robot_scale.hpp). docs/robots.md.
robot: models/kirin-light/kirin-light.xml
controller: stand
duration: 10.0
seed: 1
payload: {mass: 100.0, com_offset: [0.0, 0.0, 0.0]}
reference: {speed: 0.0, pitch: 0.0, yaw: 2.95}
gait: {type: stand}
