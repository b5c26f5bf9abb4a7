# The Python tests' trials campaign (tests/python/test_campaigns.py): 2 trials × 1 controller
# of 2 s (identification ≤ 1 s, then the trot), a push and a payload change drawn per trial.
robot: models/kirin/kirin.xml
trials: 2
seed: 5
controllers: [acql]
duration: 2.0
payload: {mass: [25, 60], com_offset_xy: [-0.03, 0.03]}
reference: {speed: [0.1, 0.2], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}
pushes: {count: [1, 1], force: [40, 80], duration: [0.1, 0.1]}
payload_change: {probability: 1.0, mass: [0, 40]}
event_window: [1.2, 1.8]
noise: true
