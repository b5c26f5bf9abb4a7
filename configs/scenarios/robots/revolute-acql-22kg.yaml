# Trot 0.3 m/s (reached over a 0.5 s ramp) for 10 s with a payload of 22 kg (1.77× the robot's
# mass), unknown to the controller (acql: OPI, then the trot): the A1-class revolute-knee robot
# (models/revolute/revolute.xml, 12.45 kg, 33.5 N·m motors). Its knees cannot carry what an
# unbounded force QP asks of them: without the motors' effort rows (docs/mpc.md "Motor limits")
# the knee commands were clipped in 51 % of stance samples and the robot fell at 4.0 s; with
# them it trots. docs/robots.md "Motor limits".
robot: models/revolute/revolute.xml
controller: acql
duration: 13.5
seed: 1
payload: {mass: 22.0, com_offset: [0.0, 0.0, 0.0]}
identification: {enabled: true, max_time: 3.0}
reference: {speed: 0.3, pitch: -0.05, yaw: 2.95, ramp_time: 0.5}
gait: {type: trot, period: 0.4, duty: 0.5}
