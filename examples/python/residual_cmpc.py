#!/usr/bin/env python3
"""A residual controller in Python around the shipped cmpc (docs/python.md "Tutorial 2").

Notebook-style. cmpc with `mass_model: nominal` does not know the 40 kg payload: its MPC plans
with the robot's mass alone, and the base sags below the reference height. A Python residual —
a PI law on the height error, the extra weight shared by the stance feet and mapped to joint
efforts through each foot's Jacobian (τ = −J_Fᵀ ΔF) — is added to cmpc's efforts every tick
through pinnpc.env.LocomotionEnv (Gymnasium's reset/step, no gymnasium needed). Prints the
tracking with and without it.

Run from the checkout's root after `make build`:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/residual_cmpc.py [--duration S]
"""
import argparse

import numpy as np

from pinnpc.env import LocomotionEnv

ap = argparse.ArgumentParser()
ap.add_argument("--duration", type=float, default=6.0)
args = ap.parse_args()

# %% The scenario: a dict with the keys of a scenario file (docs/scenarios.md)
scenario = {"robot": "models/kirin/kirin.xml", "controller": {"name": "cmpc", "mass_model": "nominal"},
            "duration": args.duration, "seed": 1, "payload": {"mass": 40.0, "com_offset": [0.0, 0.0, 0.0]},
            "identification": {"enabled": False},
            "reference": {"speed": 0.2, "height": 0.38, "pitch": -0.05, "yaw": 2.95}}


# %% The residual policy: yours — anything from the observation (and the env's measurement) to 12 efforts
class HeightPI:
    """ΔF_z = kp e + ki ∫e over the stance feet (e = z_ref − z), τ_leg = −J_Fᵀ ΔF (world frame)."""

    def __init__(self, kp=3000.0, ki=6000.0, dt=0.001):
        self.kp, self.ki, self.dt, self.integral = kp, ki, dt, 0.0

    def __call__(self, obs, env):
        x, x_ref = obs[0:12], obs[12:24]
        tel, m = env.controller.telemetry, env.m
        if not tel.tracking:
            return np.zeros(12)
        e = x_ref[2] - x[2]
        self.integral += e * self.dt
        stance = [leg for leg in range(4) if tel.stance[leg]]
        tau = np.zeros(12)
        for leg in stance:
            dF = np.array([0.0, 0.0, (self.kp * e + self.ki * self.integral) / len(stance)])
            tau[3 * leg:3 * leg + 3] = -m.J_F[leg].T @ dF
        return tau


# %% The loop: with and without the residual
def episode(policy):
    env = LocomotionEnv(scenario, residual=True)
    obs, info = env.reset()
    errors, done = [], False
    while not done:
        action = policy(obs, env) if policy else np.zeros(12)
        obs, reward, terminated, truncated, info = env.step(action)
        done = terminated or truncated
        if info["tracking"]:
            errors.append(obs[0:3] - obs[12:15])
    e = np.array(errors)
    return terminated, np.sqrt(np.mean(np.sum(e ** 2, axis=1))), np.sqrt(np.mean(e[:, 2] ** 2)), np.mean(e[:, 2])


for label, policy in [("cmpc alone", None), ("cmpc + Python residual", HeightPI())]:
    fell, rmse, rmse_z, mean_z = episode(policy)
    print(f"{label:24s}: fell {fell}, position RMSE {rmse * 1e3:.2f} mm, height RMSE {rmse_z * 1e3:.2f} mm "
          f"(mean height error {mean_z * 1e3:+.2f} mm)")
