#!/usr/bin/env python3
"""Another controller on an adoption's evaluation cases: every scenario of DIR/eval/runs/EST/BASE/
(the cases `pinnpc adopt` evaluated, with their robot, payload, pushes, seed and noise) run again
with its `controller:` value replaced; then the mean position / orientation RMSE over the cases of
the variant and of BASE, and the falls. The robot's map gives the variant the same tuned gains as
the controller variant it names, and a PINN variant naming no model the robot's PINN, as for BASE
(docs/robots.md).

    /usr/bin/python3 scripts/adopt_variant.py DIR --label opi-pinnpc-rls \\
        --controller "{name: opi-pinnpc, predictor: pinn, adaptation: rls}" [--base opi-pinnpc] [--jobs 2]

The runs are one `pinnpc reproduce` campaign (scripts/cases.py rerun_campaign_text; docs/reproduce.md
"Table campaigns") in DIR/variants/LABEL/: its file table-campaign.yaml, the runs
runs/LABEL/CASE/ (each `pinnpc sim` of BASE's scenario of CASE with the new controller line). A
finished run is kept, so a rerun only runs what is missing."""
import argparse
import glob
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402


def means(ms):
    """Mean position (mm) and orientation (mrad) RMSE of metrics dicts, and their falls."""
    n = len(ms)
    return (1e3 * sum(m["rmse_position_m"] for m in ms) / n, 1e3 * sum(m["rmse_orientation_rad"] for m in ms) / n,
            sum(1 for m in ms if m["fell"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--label", required=True, help="the variant's folder name under DIR/variants/ (a campaign label)")
    ap.add_argument("--controller", required=True, help="the scenario's new `controller:` value (flow YAML)")
    ap.add_argument("--base", default="opi-pinnpc", help="the adopted controller whose scenarios are rerun")
    ap.add_argument("--estimator", default="kf", help="the evaluation's estimator folder (kf | ground_truth)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--pinnpc", default="build/pinnpc")
    a = ap.parse_args()
    if not re.fullmatch(r"[A-Za-z0-9_+-]+", a.label) or a.label == "identify" or re.fullmatch(r"seed\d+", a.label):
        sys.exit(f"error: --label: expected letters, digits, _ + - (a campaign label, not identify or seedN), "
                 f"got '{a.label}'")
    if a.jobs < 1:
        sys.exit(f"error: --jobs: expected a count >= 1, got {a.jobs}")
    base = os.path.join(a.dir, "eval", "runs", a.estimator, a.base)
    runs = sorted(d for d in glob.glob(os.path.join(base, "*")) if os.path.exists(os.path.join(d, "scenario.yaml")))
    if not runs:
        sys.exit(f"error: {base}: expected an adoption's evaluation runs, got none")
    for d in runs:
        if not os.path.exists(os.path.join(d, "metrics.json")):
            sys.exit(f"error: {d}/metrics.json: expected the finished run of BASE, got none")
    names = [os.path.basename(d) for d in runs]
    text = cases.rerun_campaign_text(f"{a.label} on {os.path.abspath(base)}", [(a.label, a.controller)],
                                     [(n, os.path.join(d, "scenario.yaml")) for n, d in zip(names, runs)])
    variant = cases.run_campaign(a.pinnpc, os.path.join(a.dir, "variants", a.label), text, a.jobs)
    bp, bo, bf = means([json.load(open(os.path.join(d, "metrics.json"))) for d in runs])
    vp, vo, vf = means([variant[(a.label, n)] for n in names])
    print("| controller | pos (mm) | ori (mrad) | falls | cases |\n|---|---|---|---|---|")
    print(f"| {a.base} | {bp:.2f} | {bo:.2f} | {bf} | {len(runs)} |")
    print(f"| {a.label} | {vp:.2f} | {vo:.2f} | {vf} | {len(runs)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
