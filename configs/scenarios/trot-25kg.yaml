# Trot at 0.2 m/s for 10 s carrying a 25 kg payload with the convex MPC (cmpc): 0.5 s of
# standing (MPC holding the pose), then 10 s of trot (the tracked phase), so duration 10.5 s.
# mass_model: nominal (the default) gives the MPC the robot's mass only (the payload is
# unknown to it); write  controller: {name: cmpc, mass_model: true}  to give it the
# simulator's payload (an oracle for comparisons).
robot: models/kirin/kirin.xml
controller: {name: cmpc, mass_model: nominal}
duration: 10.5
seed: 1
payload: {mass: 25.0, com_offset: [0.0, 0.0, 0.0]}
identification: {enabled: false}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
