"""A Gymnasium-style environment on the simulator and a shipped controller (``reset`` /
``step``, Gymnasium's signatures, without requiring gymnasium).

    env = pinnpc.env.LocomotionEnv("configs/scenarios/trot-50kg.yaml", residual=True)
    obs, info = env.reset()
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))   # action: (12,) N·m | N
        if terminated or truncated: break

With ``residual=True`` (default) the scenario's controller runs every tick and the action is
added to its efforts (a residual policy); with ``residual=False`` the action is the efforts
(a Python controller; the scenario's controller is still built and its telemetry supplies the
reference). One env step is ``decimation`` ticks of 1 ms with the action held. The episode
ends with the scenario's fall criteria (terminated) or its duration (truncated).

Observation (float64): [truth state x (12), reference x_ref (12), q (12), q̇ (12), controller
efforts τ_c (12)] — ``OBSERVATION_FIELDS`` names the blocks. Reward (per env step, default):
−(‖p − p_ref‖² + ‖Θ − Θ_ref‖² (wrapped)) − 1e-6 ‖action‖², summed over the ticks; pass
``reward=f(env, action)`` to replace it.
"""
import numpy as _np

from . import Simulator, Controller, FallCriteria, load_scenario

OBSERVATION_FIELDS = (("x", 12), ("x_ref", 12), ("q", 12), ("qd", 12), ("tau_controller", 12))


def tracking_reward(env, action):
    """The default reward of one tick: −(position error² + wrapped orientation error²) − 1e-6 ‖a‖²."""
    x, ref = env.last_state, env.controller.telemetry.x_ref
    e_theta = (x[3:6] - ref[3:6] + _np.pi) % (2 * _np.pi) - _np.pi
    return -(float(_np.sum((x[:3] - ref[:3]) ** 2)) + float(_np.sum(e_theta ** 2))) - 1e-6 * float(action @ action)


class LocomotionEnv:
    """Simulator + the scenario's shipped controller, as a reset/step environment."""

    def __init__(self, scenario, residual=True, decimation=1, reward=tracking_reward, fall=None):
        self.scenario = load_scenario(scenario)
        self.simulator = None
        self.residual = bool(residual)
        self.decimation = int(decimation)
        if self.decimation < 1:
            raise ValueError(f"decimation: expected an integer ≥ 1, got {decimation}")
        self.reward_fn = reward
        self.fall = fall if fall is not None else FallCriteria(self.scenario.reference_height_m)
        self.max_ticks = None
        self.controller = None
        self.observation_size = sum(n for _, n in OBSERVATION_FIELDS)
        self.action_size = 12
        self._tau = _np.zeros(12)

    def reset(self, seed=None, options=None):
        """The scenario's initial condition: a new simulator (5 ms to load; a fresh one, so that
        every episode is bit for bit pinnpc.run's) and a new controller. Returns (obs, info).
        The scenario fixes the randomness (its seed); ``seed`` is accepted for Gymnasium's
        signature and must be None or the scenario's."""
        if seed is not None and seed != self.scenario.seed:
            raise ValueError(f"seed: expected None or the scenario's seed {self.scenario.seed}, got {seed}")
        self.simulator = Simulator(self.scenario)
        self.max_ticks = int(round(self.scenario.duration / self.simulator.timestep))
        self.controller = Controller(self.simulator)
        self.m = self.simulator.measure()
        self.controller.reset(self.m)
        self.ticks = 0
        self._control()
        return self._observation(), self._info(False)

    def _control(self):
        """The controller's step on the current measurement (its efforts kept for the obs)."""
        self._tau_c = self.controller.step(self.m)
        self.last_state = self.m.truth_state()

    def step(self, action):
        """Applies the action for ``decimation`` ticks. Returns (obs, reward, terminated,
        truncated, info)."""
        a = _np.asarray(action, dtype=_np.float64).reshape(12)
        reward, fell = 0.0, False
        for _ in range(self.decimation):
            if self.residual:
                _np.add(self._tau_c, a, out=self._tau)
            else:
                self._tau[:] = a
            reward += self.reward_fn(self, a)
            fell = self.fall.fell(self.simulator, self.m)
            if fell:
                break
            self.simulator.step(self._tau)
            self.ticks += 1
            self.m = self.simulator.measure()
            self.last_state = self.m.truth_state()
            if self.ticks >= self.max_ticks:
                break
            self._control()
        truncated = not fell and self.ticks >= self.max_ticks
        return self._observation(), reward, fell, truncated, self._info(fell)

    def _observation(self):
        m, tel = self.m, self.controller.telemetry
        return _np.concatenate([self.last_state, tel.x_ref, m.q, m.qd, self._tau_c])

    def _info(self, fell):
        tel = self.controller.telemetry
        return {"t": self.m.t, "tracking": tel.tracking, "fell": fell, "mass_est_kg": tel.mass_est_kg}
