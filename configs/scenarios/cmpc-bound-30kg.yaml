# Kirin with a 30 kg payload at the torso origin, OPI + cMPC ({name: cmpc, mass_model:
# identified}): the OPI standing phase (<= 3 s; 0.7 s here), cmpc's 0.5 s stand, then the
# bound (front and rear pairs; default period 0.25 s, duty 0.7)
# at 0.2 m/s until the end: at least 10 s of gait (docs/gaits.md). Period and duty are the
# gait's defaults; write e.g. gait: {type: bound, period: 0.3, duty: 0.6} to override them.
robot: models/kirin/kirin.xml
controller: {name: cmpc, mass_model: identified}
duration: 13.5
seed: 1
payload: {mass: 30.0, com_offset: [0.0, 0.0, 0.0]}
identification: {enabled: true, max_time: 3.0}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: bound}
