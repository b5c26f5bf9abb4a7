"""Step level: a Python loop around a shipped controller equals the C++ loop (the runner's log at
every tick, and closed_loop::run_loop's final state), for every shipped controller; the
Gymnasium-style env with a zero residual is that loop; a residual acts; measurements are views."""
import numpy as np
import pytest
import yaml

import pinnpc
from pinnpc.env import LocomotionEnv
from conftest import DATA

BASE = yaml.safe_load((DATA / "cmpc-trot-short.yaml").read_text())
CONTROLLERS = ["stand", {"name": "cmpc", "mass_model": "identified"}, "acql", "l1-mpc",
               {"name": "opi-pinnpc", "predictor": "pinn", "model": "models/pinn/kirin-default.h5"}]


def scenario(controller, duration=3.0):
    """The short scenario (its push at 1.8 s and payload change at 2.4 s) with this controller;
    shorter than the events: without them."""
    d = dict(BASE, controller=controller, duration=duration)
    if duration < 2.5:
        del d["events"]
    return d


def python_loop(sc):
    """The loop of closed_loop::run_loop written in Python: reset, then measure → step → fall
    check → simulator step. Returns the per-tick truth, efforts, reference and forces."""
    sim = pinnpc.Simulator(sc)
    ctrl = pinnpc.Controller(sim)
    fall = pinnpc.FallCriteria(sim.scenario.reference_height_m)
    ctrl.reset(sim.measure())
    rows = []
    for _ in range(round(sim.scenario.duration / sim.timestep)):
        m = sim.measure()
        tau = ctrl.step(m)
        tel = ctrl.telemetry
        rows.append(np.concatenate([[m.t], m.truth_state(), tel.x_ref, tau, tel.u_cmd]))
        if fall.fell(sim, m):
            break
        sim.step(tau)
    return np.array(rows), sim


def log_columns():
    names = ["t", "px", "py", "pz", "roll", "pitch", "yaw", "vx", "vy", "vz", "wx", "wy", "wz"]
    cols = pinnpc.log_columns
    names += [c for c in cols if c.startswith("ref_")] + [c for c in cols if c.startswith("tau_")]
    names += [c for c in cols if c.startswith("Fcmd_")]
    return names


@pytest.mark.parametrize("controller", CONTROLLERS, ids=lambda c: c if isinstance(c, str) else c["name"])
def test_python_loop_equals_the_cpp_loop(controller):
    sc = scenario(controller)
    rows, sim = python_loop(sc)
    run = pinnpc.run(sc, log_rate=1000)
    ref = np.stack([run.log[c] for c in log_columns()], axis=1)
    assert rows.shape == ref.shape == (3000, 1 + 12 + 12 + 12 + 12)
    assert np.array_equal(rows, ref)
    # the C++ loop itself on a second simulator ends in the same state, bit for bit
    sim2 = pinnpc.Simulator(sc)
    result = pinnpc.run_loop(sim2, pinnpc.Controller(sim2), sc["duration"])
    assert result.ticks == 3000 and not result.fell
    assert np.array_equal(sim2.qpos, sim.qpos) and np.array_equal(sim2.qvel, sim.qvel)


def test_env_with_a_zero_residual_is_the_shipped_loop():
    sc = scenario(CONTROLLERS[1], duration=1.5)
    run = pinnpc.run(sc, log_rate=1000)
    env = LocomotionEnv(sc, residual=True)
    obs, info = env.reset()
    states, done, steps = [obs[:12]], False, 0
    while not done:
        obs, reward, terminated, truncated, info = env.step(np.zeros(12))
        done = terminated or truncated
        states.append(obs[:12])
        steps += 1
        assert reward <= 0.0
    assert steps == 1500 and truncated and not terminated
    truth = np.stack([run.log[c] for c in ["px", "py", "pz", "roll", "pitch", "yaw",
                                           "vx", "vy", "vz", "wx", "wy", "wz"]], axis=1)
    assert np.array_equal(np.array(states[:1500]), truth)


def test_env_python_controller_and_residual():
    sc = scenario("stand", duration=0.3)
    # a Python controller that applies the shipped controller's efforts (the obs' last block) is
    # the shipped loop (the env with a zero residual)
    a, b = LocomotionEnv(sc, residual=False), LocomotionEnv(sc, residual=True)
    obs_a, _ = a.reset()
    obs_b, _ = b.reset()
    for _ in range(200):
        obs_a, *_ = a.step(obs_a[48:60].copy())
        obs_b, *_ = b.step(np.zeros(12))
    assert np.array_equal(obs_a, obs_b)
    # a residual acts on the robot; decimation holds it over its ticks
    c, d = LocomotionEnv(sc, residual=True, decimation=10), LocomotionEnv(sc, residual=True, decimation=10)
    obs_c, _ = c.reset()
    obs_d, _ = d.reset()
    push = np.zeros(12)
    push[2] = 50.0                                    # +50 N on LF's knee slide
    for _ in range(5):
        obs_c, *_ = c.step(push)
        obs_d, *_ = d.step(np.zeros(12))
    assert c.ticks == d.ticks == 50
    assert np.max(np.abs(obs_c[:12] - obs_d[:12])) > 1e-4


def test_measurement_is_a_read_only_view_updated_by_measure():
    sim = pinnpc.Simulator(scenario("stand", duration=0.1))
    m = sim.measure()
    q0 = m.q.copy()
    assert not m.q.flags.writeable and m.p_WF.shape == (4, 3) and m.J_F.shape == (4, 3, 3)
    tau = np.zeros(12)
    for _ in range(20):
        sim.step(tau)
    sim.measure()
    assert not np.array_equal(m.q, q0)           # the same view, the new measurement
    assert np.array_equal(m.q, sim.qpos[7:19])
    with pytest.raises(ValueError, match="tau: expected a \\(12,\\) array"):
        sim.step(np.zeros(11))
    sim.reset()
    assert sim.time == 0.0 and np.array_equal(sim.measure().q, q0)


def test_truth_of_a_standing_robot_carries_its_weight():
    """The stand controller for 0.8 s with 30 kg: the floor's normal forces (foot_contacts) and
    the measurement's true contact forces carry the total weight, the momentum is near zero."""
    sim = pinnpc.Simulator({"robot": "models/kirin/kirin.xml", "controller": "stand", "duration": 1.0,
                            "payload": {"mass": 30.0}})
    ctrl = pinnpc.Controller(sim)
    ctrl.reset(sim.measure())
    for _ in range(800):
        m = sim.measure()
        sim.step(ctrl.step(m))
    weight = sim.total_mass * 9.81
    assert sim.total_mass == pytest.approx(sim.robot_mass_kg + 30.0)
    contacts = sim.foot_contacts()
    assert all(c["touching"] for c in contacts)
    assert sum(c["normal_force_N"] for c in contacts) == pytest.approx(weight, rel=0.01)
    assert sim.measure().F_contact_W[:, 2].sum() == pytest.approx(weight, rel=0.01)
    linear, angular = sim.momentum()
    assert np.linalg.norm(linear) < 0.01 * sim.total_mass and np.linalg.norm(angular) < 0.1
