# Stand 10 s with a payload of twice the robot's mass: the A1-class revolute-knee robot (models/revolute/revolute.xml, 12.45 kg).
# The stand controller's Kirin gains fitted to the robot (control/robot_scale.hpp). docs/robots.md.
robot: models/revolute/revolute.xml
controller: stand
duration: 10.0
seed: 1
payload: {mass: 24.9, com_offset: [0.0, 0.0, 0.0]}
reference: {speed: 0.0, pitch: 0.0, yaw: 2.95}
gait: {type: stand}
