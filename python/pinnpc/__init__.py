"""pinnpc from Python: runs, the simulator and the controllers, the PINN, the QP solver, campaigns.

The package binds the C++ libraries (the extension ``_pinnpc``); nothing here reimplements
what they do. Tutorial and reference: docs/python.md.

    import pinnpc
    r = pinnpc.run("configs/scenarios/trot-50kg.yaml")    # metrics (dict) and log (numpy)
    sim = pinnpc.Simulator(scenario); ctrl = pinnpc.Controller(sim)   # step level
    x = pinnpc.pinn.load("models/pinn/kirin-default.h5").predict(x0, u, r_c, T, w)
    res = pinnpc.qp.solve(P, q, A, l, u, eps_abs=1e-6)     # scipy.sparse P, A

Errors of the input (a file, a field) raise pinnpc.InputError (a ValueError) whose message is
the line the CLI prints after "error: ".
"""
import json as _json
import os as _os

from . import _pinnpc
from . import _paths
from ._pinnpc import InputError, Measurement, Telemetry, FallCriteria, LoopResult, Scenario

InputError.__module__ = "pinnpc"

__all__ = ["InputError", "Scenario", "Simulator", "Controller", "Measurement", "Telemetry", "FallCriteria",
           "RunResult", "load_scenario", "run", "run_loop", "log_columns", "reproduce", "trials", "qp", "pinn", "env"]

#: The names of the log's columns (log.csv's header, docs/outputs.md).
log_columns = tuple(_pinnpc.log_columns)
#: The log's columns that are wall-clock timings (they differ from run to run).
timing_columns = ("mpc_ms",)


def load_scenario(scenario):
    """A validated scenario (pinnpc.Scenario) from a file path, a dict or a Scenario.

    A dict holds the keys of a scenario file (docs/scenarios.md); relative paths in it resolve
    against the working directory and its parents, as a file's do against its folder. Errors
    name the file (for a dict: ``<dict>``) and the key.
    """
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, dict):
        text = _json.dumps(scenario, default=_to_plain)
        return _pinnpc.parse_scenario_text(text, "<dict>")
    if isinstance(scenario, (str, _os.PathLike)):
        return _pinnpc.load_scenario(_os.fspath(scenario))
    raise TypeError(f"scenario: expected a file path, a dict or a pinnpc.Scenario, got {type(scenario).__name__}")


def _to_plain(value):
    """numpy scalars and arrays in a scenario dict, as JSON numbers and lists."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"scenario: expected numbers, strings, lists and dicts, got {type(value).__name__}")


class RunResult:
    """One run: ``metrics`` (dict, what metrics.json holds), ``log`` (numpy structured array, one
    field per column of log.csv, float64, a view of the C++ rows: no copy), ``log_array``
    (the same as an (n, columns) float64 array), ``fell``, ``sim_time`` (s), ``wall_time`` (s)."""

    def __init__(self, holder):
        self._holder = holder
        self.metrics = _json.loads(holder.metrics_json)
        self.log_array = holder.log
        self.log = self.log_array.view([(name, "f8") for name in log_columns]).reshape(-1)
        self.fell = holder.fell
        self.sim_time = holder.sim_time
        self.wall_time = holder.wall_time

    def __repr__(self):
        return (f"RunResult(fell={self.fell}, rmse_position_m={self.metrics.get('rmse_position_m')}, "
                f"rows={len(self.log)}, sim_time={self.sim_time})")


def run(scenario, out=None, log_rate=200.0, video=None, record_qps=None):
    """Runs a scenario as ``pinnpc sim`` does (experiments::run_scenario).

    scenario: a file path, a dict of scenario keys or a pinnpc.Scenario. out: a directory to
    write log.csv and metrics.json into (the same files as ``pinnpc sim --out``; None: nothing
    written). log_rate: log rows per simulated second (≤ 1000). video, record_qps: as the CLI's
    --video and --record-qps. Returns a RunResult.
    """
    sc = load_scenario(scenario)
    holder = _pinnpc.run_scenario(sc, "" if out is None else _os.fspath(out), float(log_rate),
                                  "" if video is None else _os.fspath(video),
                                  "" if record_qps is None else _os.fspath(record_qps))
    return RunResult(holder)


class Simulator(_pinnpc.Simulator):
    """The MuJoCo simulator set up from a scenario as ``pinnpc sim`` sets it up: the robot, the
    payload, the sensor noise and the events (sim::Simulator, src/sim/simulator.hpp).

    Loop protocol per 1 ms tick: ``m = sim.measure()`` (the state at t), ``sim.step(tau)``
    (t → t + dt). ``m`` is a view of the simulator's measurement, updated in place by the next
    measure(). ``reset()`` returns to the scenario's initial condition.
    """

    def __init__(self, scenario):
        super().__init__(load_scenario(scenario))


class Controller(_pinnpc.Controller):
    """The shipped controller a simulator's scenario names (``controller:``), built by the
    controller registry with the scenario's settings (experiments::make_controller).

    ``reset(m)`` once before the first step; ``step(m)`` → efforts (12,) — a view of the
    controller's output buffer, overwritten by the next step (copy it to keep it);
    ``telemetry``: its report of the tick (estimate, reference, forces, payload estimate).
    """

    def __init__(self, simulator):
        super().__init__(simulator)


def run_loop(simulator, controller, duration_s, criteria=None):
    """The C++ closed loop (closed_loop::run_loop) without an observer: reset, then ticks of
    measure → step → fall check → simulator step. Returns a LoopResult (ticks, fell, fell_time_s)."""
    if criteria is None:
        criteria = FallCriteria(simulator.scenario.reference_height_m)
    return _pinnpc.run_loop(simulator, controller, float(duration_s), criteria)


def trials(config, out, jobs=1, shard="0/1", progress=True):
    """``pinnpc trials --config CONFIG --out OUT`` (docs/trials.md): runs (resumable) and returns
    OUT/metrics.json as a dict. The progress line is printed on stderr. Raises RuntimeError if a
    run failed."""
    rc = _pinnpc.run_trials(_os.fspath(config), _os.fspath(out), int(jobs), shard, bool(progress), _paths.CLI)
    return _campaign_metrics(out, rc, "trials")


def reproduce(out, quick=False, config=None, jobs=1, shard="0/1", seeds=1, model=None, progress=True):
    """``pinnpc reproduce [--quick | --config F] --out OUT`` (docs/reproduce.md): runs the
    campaign's runs (resumable), then the report; returns OUT/metrics.json as a dict."""
    if quick and config is not None:
        raise InputError("--config: expected either quick or config, got both")
    cfg = "configs/reproduce/quick.yaml" if quick else ("configs/reproduce/paper.yaml" if config is None
                                                         else _os.fspath(config))
    command = f"pinnpc.reproduce(out={_os.fspath(out)!r}, quick={quick}, config={config!r})"
    rc = _pinnpc.reproduce(cfg, _os.fspath(out), int(jobs), shard, int(seeds), "" if model is None else
                           _os.fspath(model), bool(progress), _paths.CLI, command)
    return _campaign_metrics(out, rc, "reproduce")


def _campaign_metrics(out, rc, name):
    if rc != 0:
        raise RuntimeError(f"{name}: a run failed (see its pinnpc.log under {_os.fspath(out)}/runs)")
    with open(_os.path.join(_os.fspath(out), "metrics.json")) as f:
        return _json.load(f)


from . import qp, pinn, env  # noqa: E402  (the submodules use the names above)
