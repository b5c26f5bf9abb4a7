#!/usr/bin/env python3
"""Does the PINN training's selection criterion predict the closed loop? (docs/pinn.md
"Criterion and closed loop").

Trains variants of an adoption's PINN recipe on its dataset (force inputs on/off x Adam epochs
60/400 x contact inputs off/on), and runs opi-pinnpc with each at the fitted defaults (the robot's
map without its tuned gains) on the adoption's tuning cases and, with kf, its evaluation cases.
Prints per model the training's figures at the kept weights (validation data loss, rollout,
force response, their sum: the `combined` criterion) and the closed-loop costs (mean position mm
+ orientation mrad over the cases, a fall 200), then the Spearman rank correlation of each
figure with each closed-loop cost.

    /usr/bin/python3 scripts/criterion_study.py --adopt DIR --out OUT [--pinnpc build/pinnpc] [--jobs 2]
        [--seeds N]

--seeds N: instead of the eight variants, adopt's two candidates (force inputs on / off, 400
epochs, no contact inputs) each trained with training seeds 1..N; the correlations are given over
all 2 N models and within each recipe's N seeds (does a criterion pick the better seed?).

DIR is a finished `pinnpc adopt` folder (data/dataset.h5, data/model.yaml, choose/ and eval/
runs); OUT receives the models, the robot without its tuned gains (robot/), the runs and
criterion.md. Finished models and runs are kept.

The runs are two `pinnpc reproduce` campaigns (scripts/cases.py rerun_campaign_text; docs/reproduce.md
"Table campaigns"), OUT/tuning/ and OUT/evaluation/: every model a controller, every case the
adoption's scenario of it (choose/runs/candidate0/CASE, eval/runs/kf/opi-pinnpc/CASE) on OUT/robot/
with the model; the runs in OUT/SET/runs/MODEL/CASE/.
"""
import argparse
import csv
import json
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402

VARIANTS = [(f, e, c) for f in (True, False) for e in (60, 400) for c in (False, True)]


def name_of(forces, epochs, contact, seed=0):
    return f"{'force' if forces else 'noforce'}-e{epochs}{'-contact' if contact else ''}{f'-s{seed}' if seed else ''}"


def recipe_of(name):
    return re.sub(r"-s\d+$", "", name)


def variant_yaml(base, forces, epochs, contact):
    y = re.sub(r"inputs: \{[^}]*\}", "inputs: {contact: " + ("true" if contact else "false") +
               ("" if forces else ", forces: false") + "}", base)
    y = re.sub(r"epochs: \d+", f"epochs: {epochs}", y, count=1)
    return y


def run(cmd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"criterion_study: {' '.join(cmd)} failed (exit {r.returncode}); log: {log}")


def kept_row(losses_csv, best_epoch):
    rows = [r for r in csv.DictReader(open(losses_csv)) if r["val_rollout"]]
    best = min(rows, key=lambda r: float(r["val_rollout"]) + float(r["val_force"]))
    return {"val_data": float(best["val_data"]), "rollout": float(best["val_rollout"]),
            "force": float(best["val_force"]), "combined": float(best["val_rollout"]) + float(best["val_force"]),
            "kept_epoch": best_epoch}


def ranks(v):
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v)
    i = 0
    while i < len(order):  # ties share their mean rank
        j = i
        while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0
        i = j + 1
    return r


def spearman(a, b):
    ra, rb = ranks(a), ranks(b)
    n = len(a)
    ma, mb = sum(ra) / n, sum(rb) / n
    cov = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    va = sum((x - ma) ** 2 for x in ra) ** 0.5
    vb = sum((y - mb) ** 2 for y in rb) ** 0.5
    return cov / (va * vb) if va > 0 and vb > 0 else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--adopt", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--pinnpc", default="build/pinnpc")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=0)
    a = ap.parse_args()
    if a.seeds < 0:
        sys.exit(f"criterion_study: --seeds: expected a count >= 1, got {a.seeds}")
    variants = (VARIANTS if a.seeds == 0 else
                [(f, 400, False, k) for f in (True, False) for k in range(1, a.seeds + 1)])
    adopt = os.path.abspath(a.adopt)
    out = os.path.abspath(a.out)
    pinnpc = os.path.abspath(a.pinnpc)
    data = os.path.join(adopt, "data", "dataset.h5")
    for p in (data, os.path.join(adopt, "data", "model.yaml"), os.path.join(adopt, "metrics.json"), pinnpc):
        if not os.path.exists(p):
            sys.exit(f"criterion_study: {p}: not found")
    base = open(os.path.join(adopt, "data", "model.yaml")).read()
    src = {"tuning": os.path.join(adopt, "choose", "runs", "candidate0"),
           "evaluation": os.path.join(adopt, "eval", "runs", "kf", "opi-pinnpc")}
    for s, d in src.items():
        if not os.path.isdir(d) or not any(os.path.exists(os.path.join(d, c, "scenario.yaml")) for c in os.listdir(d)):
            sys.exit(f"criterion_study: {d}: expected the adoption's {s} runs, got none")
    os.makedirs(out, exist_ok=True)

    # the robot without its tuned gains: opi-pinnpc at its fitted defaults, as adopt's choice runs it
    mjcf = json.load(open(os.path.join(adopt, "metrics.json")))["robot"]["mjcf"]
    robot_dir = os.path.join(out, "robot")
    os.makedirs(robot_dir, exist_ok=True)
    stem = os.path.splitext(os.path.basename(mjcf))[0]
    shutil.copy(mjcf, os.path.join(robot_dir, stem + ".xml"))
    src_map = os.path.join(os.path.dirname(mjcf), stem + ".robot.yaml")
    lines, skip = [], False
    for line in open(src_map):
        if line.startswith("tuned_gains:"):
            skip = True
            continue
        if skip and line.startswith("  "):
            continue
        skip = False
        if not line.startswith("pinn:"):
            lines.append(line)
    open(os.path.join(robot_dir, stem + ".robot.yaml"), "w").write("".join(lines))
    robot = os.path.join(robot_dir, stem + ".xml")

    # train the variants (one thread each, side by side)
    def train(v):
        n = name_of(*v)
        model = os.path.join(out, n + ".h5")
        if not os.path.exists(model):
            cfg = os.path.join(out, n + ".yaml")
            open(cfg, "w").write(variant_yaml(base, *v[:3]))
            seed = ["--seed", str(v[3])] if len(v) > 3 else []
            run([pinnpc, "train", "--config", cfg, "--data", data, "--out", model] + seed, os.path.join(out, n + ".train.log"))
        return n
    with ThreadPoolExecutor(a.jobs) as ex:
        names = list(ex.map(train, variants))

    # the closed loop: tuning cases (as adopt's choice) and evaluation cases (kf), one campaign each
    controllers = [(n, "{name: opi-pinnpc, predictor: pinn, model: %s}" % json.dumps(os.path.join(out, n + ".h5")))
                   for n in names]
    costs = {}
    for s, d in src.items():
        cases_of = sorted(c for c in os.listdir(d) if os.path.exists(os.path.join(d, c, "scenario.yaml")))
        text = cases.rerun_campaign_text(f"criterion study, {s} cases of {adopt}", controllers,
                                         [(c, os.path.join(d, c, "scenario.yaml")) for c in cases_of], robot=robot)
        runs = cases.run_campaign(pinnpc, os.path.join(out, s), text, a.jobs)
        for n in names:
            costs[(n, s)] = cases.cost([runs[(n, c)] for c in cases_of])

    rows = []
    for n in names:
        m = json.load(open(os.path.join(out, n + ".metrics.json")))["pinn"]
        r = kept_row(os.path.join(out, n + ".losses.csv"), m["best_epoch"])
        for s in src:
            r[s] = costs[(n, s)]
        r["name"] = n
        rows.append(r)
    figs = ["val_data", "rollout", "force", "combined"]
    md = [f"# PINN criterion against the closed loop: {adopt}", "",
          f"`/usr/bin/python3 scripts/criterion_study.py --adopt {a.adopt} --out {a.out}"
          f"{f' --seeds {a.seeds}' if a.seeds else ''}`", "",
          "| model | kept epoch | val data | rollout | force response | combined | tuning cost | evaluation cost (kf) |",
          "|---|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: r["tuning"]):
        md.append(f"| {r['name']} | {r['kept_epoch']} | {r['val_data']:.4f} | {r['rollout']:.4f} | {r['force']:.4f} | "
                  f"{r['combined']:.4f} | {r['tuning']:.3f} | {r['evaluation']:.3f} |")
    md += ["", f"Spearman rank correlation over the {len(rows)} models (1: the figure ranks them as the closed loop):", "",
           "| figure | tuning cost | evaluation cost |", "|---|---|---|"]
    for f in figs:
        md.append(f"| {f} | {spearman([r[f] for r in rows], [r['tuning'] for r in rows]):+.2f} | "
                  f"{spearman([r[f] for r in rows], [r['evaluation'] for r in rows]):+.2f} |")
    md.append(f"| tuning cost | 1 | {spearman([r['tuning'] for r in rows], [r['evaluation'] for r in rows]):+.2f} |")
    for recipe in sorted({recipe_of(r["name"]) for r in rows}):
        sel = [r for r in rows if recipe_of(r["name"]) == recipe]
        if a.seeds == 0 or len(sel) < 3:
            continue
        md += ["", f"Within the {len(sel)} seeds of {recipe}:", "", "| figure | tuning cost | evaluation cost |", "|---|---|---|"]
        for f in figs + ["tuning"]:
            md.append(f"| {f if f != 'tuning' else 'tuning cost'} | {spearman([r[f] for r in sel], [r['tuning'] for r in sel]):+.2f} | "
                      f"{spearman([r[f] for r in sel], [r['evaluation'] for r in sel]):+.2f} |")
    text = "\n".join(md) + "\n"
    tmp = os.path.join(out, "criterion.md.tmp")
    open(tmp, "w").write(text)
    os.replace(tmp, os.path.join(out, "criterion.md"))
    print(text)


if __name__ == "__main__":
    main()
