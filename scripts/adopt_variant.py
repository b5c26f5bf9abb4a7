#!/usr/bin/env python3
"""Another controller on an adoption's evaluation cases: every scenario of DIR/eval/runs/EST/BASE/
(the cases `pinnpc adopt` evaluated, with their robot, payload, pushes, seed and noise) run again
with its `controller:` line replaced, into DIR/variants/LABEL/CASE; then the mean position /
orientation RMSE over the cases of the variant and of BASE, and the falls. The robot's map gives
the variant the same tuned gains as the controller variant it names (docs/robots.md).

    /usr/bin/python3 scripts/adopt_variant.py DIR --label opi-pinnpc-rls \\
        --controller "{name: opi-pinnpc, predictor: pinn, adaptation: rls}" [--base opi-pinnpc] [--jobs 2]

A finished run (its metrics.json present) is kept, so a rerun only runs what is missing."""
import argparse
import concurrent.futures
import glob
import json
import os
import re
import subprocess
import sys


def run(pinnpc, scenario_text, out):
    if os.path.exists(os.path.join(out, "metrics.json")):
        return
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "scenario.yaml")
    with open(path + ".tmp", "w") as f:
        f.write(scenario_text)
    os.replace(path + ".tmp", path)
    with open(os.path.join(out, "pinnpc.log"), "w") as log:
        r = subprocess.run([pinnpc, "sim", "--scenario", path, "--out", out], stdout=log, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        raise RuntimeError(f"{out}: pinnpc sim exited {r.returncode} (see {out}/pinnpc.log)")


def means(folders):
    ms = [json.load(open(os.path.join(d, "metrics.json"))) for d in folders]
    n = len(ms)
    return (1e3 * sum(m["rmse_position_m"] for m in ms) / n, 1e3 * sum(m["rmse_orientation_rad"] for m in ms) / n,
            sum(1 for m in ms if m["fell"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--label", required=True, help="the variant's folder name under DIR/variants/")
    ap.add_argument("--controller", required=True, help="the scenario's new `controller:` value (flow YAML)")
    ap.add_argument("--base", default="opi-pinnpc", help="the adopted controller whose scenarios are rerun")
    ap.add_argument("--estimator", default="kf", help="the evaluation's estimator folder (kf | ground_truth)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--pinnpc", default="build/pinnpc")
    a = ap.parse_args()
    if not re.fullmatch(r"[A-Za-z0-9._+-]+", a.label):
        sys.exit(f"error: --label: expected [A-Za-z0-9._+-]+, got '{a.label}'")
    base = os.path.join(a.dir, "eval", "runs", a.estimator, a.base)
    cases = sorted(d for d in glob.glob(os.path.join(base, "*")) if os.path.exists(os.path.join(d, "scenario.yaml")))
    if not cases:
        sys.exit(f"error: {base}: expected an adoption's evaluation runs, got none")
    jobs = []
    for d in cases:
        text = open(os.path.join(d, "scenario.yaml")).read()
        new, n = re.subn(r"(?m)^controller: .*$", "controller: " + a.controller, text)
        if n != 1:
            sys.exit(f"error: {d}/scenario.yaml: expected one controller line, got {n}")
        jobs.append((new, os.path.join(a.dir, "variants", a.label, os.path.basename(d))))
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        for f in [ex.submit(run, a.pinnpc, t, o) for t, o in jobs]:
            f.result()
    bp, bo, bf = means(cases)
    vp, vo, vf = means([o for _, o in jobs])
    print(f"| controller | pos (mm) | ori (mrad) | falls | cases |\n|---|---|---|---|---|")
    print(f"| {a.base} | {bp:.2f} | {bo:.2f} | {bf} | {len(cases)} |")
    print(f"| {a.label} | {vp:.2f} | {vo:.2f} | {vf} | {len(cases)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
