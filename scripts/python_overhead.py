#!/usr/bin/env python3
"""The Python package's overhead (docs/python.md "Overhead"), medians over repeats:

  loop: a Python step loop (measure → controller.step → simulator.step) of the simulator and a
        shipped controller against the C++ loop (closed_loop::run_loop through pinnpc.run_loop,
        no Python per tick), the same scenario, fresh simulator and controller each repeat;
  qp:   pinnpc.qp.solve(P, q, A, l, u) on QUADMPC0 (scipy matrices in; conversion, setup and
        solve; wall time of the call) against `pinnpc qp solve --repeat N` (its median setup_ms +
        median solve_ms, the CLI's total_ms).

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/python_overhead.py [--repeats 7]
       [--scenario F] [--controller NAME] [--duration S] [--qps F]
Prints one line per figure and, with --json, a JSON object. Times are wall clock: on a loaded
machine they are upper bounds.
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import pinnpc
from pinnpc import _paths

ROOT = pathlib.Path(_paths.SOURCE_DIR)


def python_loop(sc):
    sim = pinnpc.Simulator(sc)
    ctrl = pinnpc.Controller(sim)
    fall = pinnpc.FallCriteria(sim.scenario.reference_height_m)
    ticks = round(sim.scenario.duration / sim.timestep)
    t0 = time.perf_counter()
    ctrl.reset(sim.measure())
    for _ in range(ticks):
        m = sim.measure()
        tau = ctrl.step(m)
        if fall.fell(sim, m):
            break
        sim.step(tau)
    return time.perf_counter() - t0


def cpp_loop(sc):
    sim = pinnpc.Simulator(sc)
    ctrl = pinnpc.Controller(sim)
    t0 = time.perf_counter()
    pinnpc.run_loop(sim, ctrl, sc.duration)
    return time.perf_counter() - t0


def loop_figures(args):
    base = pinnpc.load_scenario(args.scenario)
    import yaml
    d = yaml.safe_load(pathlib.Path(args.scenario).read_text())
    if args.controller:
        d["controller"] = args.controller
    d["duration"] = args.duration
    d.pop("events", None)
    sc = pinnpc.load_scenario(dict(d, robot=base.robot))
    py, cpp = [], []
    for _ in range(args.repeats):            # interleaved: the machine's load hits both alike
        cpp.append(cpp_loop(sc))
        py.append(python_loop(sc))
    py_s, cpp_s = statistics.median(py), statistics.median(cpp)
    return {"controller": sc.controller, "sim_s": sc.duration, "python_loop_s": py_s, "cpp_loop_s": cpp_s,
            "speed_ratio": cpp_s / py_s, "python_us_per_tick_extra": (py_s - cpp_s) / (sc.duration * 1000) * 1e6}


def qp_figures(args):
    d = pinnpc.qp.read_qps(args.qps)
    wall, inner = [], []
    for _ in range(args.qp_repeats):
        t0 = time.perf_counter()
        r = pinnpc.qp.solve(d["P"], d["q"], d["A"], d["l"], d["u"])
        wall.append((time.perf_counter() - t0) * 1e3)
        inner.append(r.setup_ms + r.solve_ms)
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([_paths.CLI, "qp", "solve", args.qps, "--out", out, "--repeat", str(args.qp_repeats)],
                       check=True, capture_output=True)
        cli = json.loads(pathlib.Path(out, "metrics.json").read_text())
    cli_ms = cli["setup_ms"] + cli["solve_ms"]
    py_ms = statistics.median(wall)
    return {"problem": cli["problem"], "iterations": r.iter, "python_solve_call_ms": py_ms,
            "python_setup_plus_solve_ms": statistics.median(inner), "cli_setup_plus_solve_ms": cli_ms,
            "ratio_python_to_cli": py_ms / cli_ms}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--qp-repeats", type=int, default=101)
    ap.add_argument("--scenario", default=str(ROOT / "configs/scenarios/trot-50kg.yaml"))
    ap.add_argument("--controller", action="append", default=None,
                    help="controller names to time (default: stand, cmpc, acql, opi-pinnpc)")
    ap.add_argument("--duration", type=float, default=4.0, help="simulated seconds per loop")
    ap.add_argument("--qps", default=str(ROOT.parent / "shared/qp-problems/mpc/QUADMPC0.QPS"))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    os.chdir(ROOT)
    results = {"loop": [], "qp": None}
    for name in args.controller or ["stand", "cmpc", "acql", "opi-pinnpc"]:
        a = argparse.Namespace(**vars(args))
        a.controller = name
        f = loop_figures(a)
        results["loop"].append(f)
        print(f"loop {f['controller']}: Python {f['python_loop_s']:.3f} s, C++ {f['cpp_loop_s']:.3f} s for "
              f"{f['sim_s']} s simulated: Python at {f['speed_ratio']:.2f}x the C++ loop's speed "
              f"(+{f['python_us_per_tick_extra']:.1f} us per tick), medians of {args.repeats}")
    q = qp_figures(args)
    results["qp"] = q
    print(f"qp {q['problem']}: pinnpc.qp.solve {q['python_solve_call_ms']:.3f} ms per call (inside: setup + solve "
          f"{q['python_setup_plus_solve_ms']:.3f} ms), CLI setup + solve {q['cli_setup_plus_solve_ms']:.3f} ms: "
          f"ratio {q['ratio_python_to_cli']:.3f}, medians of {args.qp_repeats}")
    if args.json:
        print(json.dumps(results, indent=2))


if __name__ == "__main__":
    sys.exit(main())
