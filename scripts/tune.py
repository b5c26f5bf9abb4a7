#!/usr/bin/env python3
"""The tuning protocol (docs/tuning.md): every controller variant gets the same budget of
closed-loop evaluations on the tuning cases (scripts/cases.py TUNING, disjoint from the
standard and hard evaluation cases), searching its own gains with the same method.

Method: coordinate search on log-scale multipliers of the variant's defaults (cases.TUNED_PARAMS:
the gains its controller takes, from the controller registry through `pinnpc controllers --json`),
starting from the defaults (multipliers 1): for each parameter in turn, try the current best
× f, then ÷ f, and move to the first that lowers the cost; a full pass without a move halves
the step on the log scale, f ← √f (f = 2 first). Stops when
the budget of evaluations (each = all tuning cases) is spent. Objective: cases.cost (mean of
mm + mrad, a fall costs 200).

Conditions: the evaluation's (since round 5, docs/tuning.md): the default estimator `kf` with the
campaigns' sensor noise (cases.NOISE_ON, scenario seed 1) — the conditions of the headline campaigns
(configs/reproduce/*.yaml) and of `pinnpc adopt`'s tuning. `--estimator ground_truth --noise off`
gives rounds 1-4's conditions (the simulator's truth, no noise).

Run from the repository root after building:
    /usr/bin/python3 scripts/tune.py [--variants acql,cmpc,...] [--budget 12] [--jobs 2]
        [--robot kirin|kirin-light|revolute] [--model F.h5 [--label NAME]] [--start K=V,...]
        [--estimator kf|ground_truth] [--noise on|off] [--pinnpc build/pinnpc] [--out out/tune]
--robot: another shipped robot than Kirin (docs/robots.md) — the tuning cases scaled to it
(cases.robot_cases), its PINN, the speed ramp of its cases; the multipliers found are on top
of the robot's fitted defaults and go into its robot map's `tuned_gains` (opi-pinnpc's step
weight is not searched there: its fitted default is kept).
--model: opi-pinnpc's PINN (`controller.model`) instead of the robot's default one, e.g.
models/pinn/kirin-paper.h5 (the paper's direct-form PINN; its NMPC then takes the network's
Jacobians, the scenario default for a direct model). The protocol is unchanged (the same start,
the variant's tuned defaults; the same budget, cases and cost); the tuned variant is named LABEL
(default: VARIANT-MODEL, the model file's name without .h5, e.g. opi-pinnpc-kirin-paper) in
OUT/LABEL/, summary.json and the tables.
--start: a further round from an earlier round's best without baking it into the defaults, e.g.
`--start q_pose=2,q_twist=2,ki=0.5` (multipliers of the defaults, step_weight absolute, the
others 1): the search starts there (its first evaluation) and every multiplier it writes stays
relative to the defaults.
Writes OUT/LABEL/sweep.json (every evaluation: parameters, per-case results, cost),
OUT/summary.json (each variant's default and best cost and parameters), OUT/sweep.md (every
evaluation of every variant as Markdown tables), prints a table.
Each evaluation is one `pinnpc reproduce` campaign (scripts/cases.py campaign_text, docs/reproduce.md
"Table campaigns") in OUT/LABEL/POINT (runs OUT/LABEL/POINT/runs/LABEL/CASE); finished runs are
kept: a rerun continues where it stopped."""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402

# 1/N²: opi-pinnpc's proximal step weight at its tuned defaults per variant
# (src/control/tuned_defaults.cpp kStepWeightPinnRound7, kStepWeightSrbRound7), the start of its
# search. Rounds 1-3 started from 1e-4, round 4 from 5e-5, round 5 from 2.5e-5 / 1.25e-5, round 6
# from 2.5e-5 / 6.25e-6, round 7 (the PID on the plan) from 2.5e-5 / 1.25e-5, the defaults of
# their time.
STEP_WEIGHT_DEFAULT = {"opi-pinnpc": 1.25e-5, "opi-srb": 3.125e-6}
TUNING_TROT_S = 6.0  # s of trot per tuning case (the evaluation cases trot 10 s)


def point_key(params):
    return "_".join(f"{k}{v:.4g}" for k, v in sorted(params.items())) or "defaults"


def label(a, variant):
    """The tuned variant's name in the outputs: the variant, or with --model its own name."""
    if not a.model:
        return variant
    return a.label or f"{variant}-{os.path.splitext(os.path.basename(a.model))[0]}"


def evaluate(a, variant, params):
    """One evaluation: the variant with `params` on every tuning case (one campaign)."""
    mjcf, model, _, _ = cases.ROBOTS[a.robot]
    name = label(a, variant)
    controller = [(name, cases.controller_text(variant, params, a.model or (None if a.robot == "kirin" else model)))]
    if a.robot == "kirin":
        text = cases.campaign_text(f"tuning, {name}", controller, "tuning", trot_s=TUNING_TROT_S,
                                   noise=a.noise == "on", estimator=a.estimator)
    else:
        ramp = cases.ROBOT_RAMP_TIME
        text = cases.campaign_text(f"tuning, {name} on {a.robot}", controller,
                                   [cases.case_text(k, mjcf, ramp) for k in cases.robot_cases(cases.TUNING, a.robot)],
                                   trot_s=TUNING_TROT_S, robot=mjcf, ramp_time=ramp,
                                   noise=a.noise == "on", estimator=a.estimator)
    runs = cases.run_campaign(a.pinnpc, os.path.join(a.out, name, point_key(params)), text, a.jobs)
    res = [runs[(name, c["name"])] for c in cases.TUNING]
    return cases.cost(res), res


def tune(a, variant):
    # On another robot the proximal step weight is not searched: its default is Kirin's tuned
    # value fitted to the robot (absolute, 1/N²), not Kirin's STEP_WEIGHT_DEFAULT.
    names = [n for n in cases.TUNED_PARAMS[variant] if a.robot == "kirin" or n != "step_weight"]
    defaults = {k: 1.0 for k in names}
    if "step_weight" in defaults:
        defaults["step_weight"] = STEP_WEIGHT_DEFAULT[variant]
    for k in a.start:
        if k not in defaults:
            sys.exit(f"error: --start: '{k}' is not a tuned parameter of {variant} ({', '.join(names)})")
    start = dict(defaults, **a.start)
    sweep = []

    def run(p):
        # a point is stored with the parameters that differ from the defaults only
        shown = {k: v for k, v in p.items() if not math.isclose(v, defaults[k], rel_tol=1e-9)}
        c, res = evaluate(a, variant, shown)
        sweep.append({"params": dict(p), "cost": c, "results": res})
        print(f"  {label(a, variant)} [{len(sweep)}/{a.budget}] cost {c:7.3f}  {point_key(shown)}", flush=True)
        return c

    best, best_cost = dict(start), run(start)
    f = 2.0
    while len(sweep) < a.budget:
        improved_any = False
        for k in names:
            for s in (f, 1.0 / f):
                if len(sweep) >= a.budget:
                    break
                p = dict(best)
                p[k] = best[k] * s
                c = run(p)
                if c < best_cost - 1e-9:
                    best, best_cost, improved_any = p, c, True
                    break  # keep moving this parameter's way in the next pass
        if not improved_any:
            f = math.sqrt(f)
    result = {"variant": variant, "label": label(a, variant), "model": a.model, "budget": a.budget,
              "cases": [c["name"] for c in cases.TUNING],
              "conditions": {"estimator": a.estimator, "noise": a.noise == "on", "seed": 1},
              "default": {"params": start, "cost": sweep[0]["cost"]},
              "best": {"params": best, "cost": best_cost}, "sweep": sweep}
    path = os.path.join(a.out, label(a, variant), "sweep.json")
    with open(path + ".tmp", "w") as fh:
        json.dump(result, fh, indent=1)
    os.replace(path + ".tmp", path)
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pinnpc", default="build/pinnpc")
    ap.add_argument("--out", default="out/tune")
    ap.add_argument("--variants", default=None, help="default: every variant of the controller registry")
    ap.add_argument("--budget", type=int, default=12, help="evaluations (each: every tuning case) per variant")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--robot", default="kirin", choices=list(cases.ROBOTS))
    ap.add_argument("--model", default=None, help="opi-pinnpc's PINN file (controller.model); default: the robot's")
    ap.add_argument("--label", default=None, help="with --model: the tuned variant's name (default VARIANT-MODEL)")
    ap.add_argument("--estimator", default="kf", choices=["kf", "ground_truth"],
                    help="the tuning runs' state estimator (default kf: the evaluation's)")
    ap.add_argument("--noise", default="on", choices=["on", "off"],
                    help="the campaigns' sensor noise in the tuning runs (default on: the evaluation's)")
    ap.add_argument("--start", default="", help="K=V,...: the search's start (default: the defaults, all 1)")
    a = ap.parse_args()
    try:
        a.start = {k.strip(): float(v) for k, v in (kv.split("=") for kv in a.start.split(",") if kv.strip())}
    except ValueError:
        sys.exit(f"error: --start: expected K=V,... with numbers V, got '{a.start}'")
    for k, v in a.start.items():
        if not v > 0:
            sys.exit(f"error: --start: {k} must be > 0, got {v}")
    cases.load_controllers(a.pinnpc)  # the registry's variants
    variants = a.variants.split(",") if a.variants else list(cases.TUNED_PARAMS)
    for v in variants:
        if v not in cases.TUNED_PARAMS:
            sys.exit(f"error: --variants: expected names from {', '.join(cases.TUNED_PARAMS)}, got '{v}'")
    if a.label and not a.model:
        sys.exit("error: --label: names a --model's variant; no --model given")
    if a.model:
        if not os.path.isfile(a.model):
            sys.exit(f"error: --model: no file '{a.model}'")
        for v in variants:
            if not cases.controller_text(v, model=a.model).count("model:"):
                sys.exit(f"error: --model: variant '{v}' takes no PINN (only {', '.join(sorted(cases.PINN_VARIANTS))} do)")
        if a.label and len(variants) > 1:
            sys.exit("error: --label: names one variant; got --variants with several")
    if a.budget < 1:
        sys.exit(f"error: --budget: expected an integer >= 1, got {a.budget}")
    os.makedirs(a.out, exist_ok=True)
    # finished runs in OUT are reused: refuse an OUT whose runs were made in other conditions
    conditions = {"estimator": a.estimator, "noise": a.noise == "on"}
    cpath = os.path.join(a.out, "conditions.json")
    if os.path.exists(cpath):
        with open(cpath) as fh:
            old_conditions = json.load(fh)
        if old_conditions != conditions:
            sys.exit(f"error: {cpath}: its runs were made with {old_conditions}, not {conditions}; choose another --out")
    elif any(os.scandir(a.out)):
        sys.exit(f"error: --out: {a.out} holds runs of unrecorded conditions (no {cpath}); choose another --out")
    else:
        with open(cpath + ".tmp", "w") as fh:
            json.dump(conditions, fh)
        os.replace(cpath + ".tmp", cpath)
    summary = {}
    for v in variants:
        r = tune(a, v)
        summary[label(a, v)] = {"default": r["default"], "best": r["best"], "budget": r["budget"], "conditions": conditions,
                                **({"variant": v, "model": a.model} if a.model else {})}
    path = os.path.join(a.out, "summary.json")
    old = {}
    if os.path.exists(path):
        with open(path) as fh:
            old = json.load(fh)
    old.update(summary)
    with open(path + ".tmp", "w") as fh:
        json.dump(old, fh, indent=1)
    os.replace(path + ".tmp", path)
    lines = []
    for v in old:
        path_v = os.path.join(a.out, v, "sweep.json")
        if not os.path.exists(path_v):
            continue
        with open(path_v) as fh:
            sw = json.load(fh)
        lines.append(f"\n{v} (budget {sw['budget']}):\n\n| # | cost | parameters (multipliers; step_weight 1/N²) |\n|---|---|---|")
        for i, e in enumerate(sw["sweep"]):
            ps = ", ".join(f"{k} {x:.3g}" for k, x in e["params"].items())
            lines.append(f"| {i + 1} | {e['cost']:.3f} | {ps} |")
    with open(os.path.join(a.out, "sweep.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n| variant | default cost | tuned cost | tuned parameters |\n|---|---|---|---|")
    for v, s in old.items():
        ps = ", ".join(f"{k} {x:.3g}" for k, x in s["best"]["params"].items())
        print(f"| {v} | {s['default']['cost']:.3f} | {s['best']['cost']:.3f} | {ps} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
