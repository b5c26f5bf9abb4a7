# Stand still for 10 s carrying a 100 kg payload (joint PID + gravity compensation).
robot: models/kirin/kirin.xml
controller: stand
duration: 10.0
seed: 1
payload: {mass: 100.0, com_offset: [0.0, 0.0, 0.0]}
reference: {speed: 0.0, height: 0.38, pitch: 0.0, yaw: 2.95}
gait: {type: stand}
