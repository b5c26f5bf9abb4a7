# Payload identification only (`pinnpc identify`): 50 kg at (0.05, 0) m, noise off. The robot
# stands holding its posture while the OPI laws run, until the estimate settles
# (e_threshold, N·m of residual moment error) or max_time.
robot: models/kirin/kirin.xml
controller: acql
duration: 3.0
seed: 1
payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}
identification: {enabled: true, max_time: 3.0, e_threshold: 0.5}
