# l1-mpc, the L1-adaptive convex MPC (docs/l1-mpc.md): 0.5 s of standing under the MPC (the
# adaptation running from the first tick), then 10 s of trot at 0.2 m/s, carrying 50 kg at
# (0.05, 0) m that the controller is never told (no identification phase; the standard set's
# m50_x+0.05_y+0.00 case).
robot: models/kirin/kirin.xml
controller: l1-mpc
duration: 10.5
seed: 1
payload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}
reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
gait: {type: trot, period: 0.4, duty: 0.5}
