#!/usr/bin/env python3
"""Does the physics loss help where the paper says it matters? (docs/pinn.md "The physics loss
where it should matter").

Two recipes — ours (configs/pinn/trot.yaml: the residual form over the composite rigid body,
combined selection) and the paper's (configs/pinn/ablation/paper.yaml: a direct network of the
state rate, the paper's 4 x 96 ReLU, validation-loss selection; the short schedule both) — each
trained with physics weights lambda in {0, 0.1, 1} under five data conditions on one dataset:

    n5, n10, n25   that many training payloads (data.split.train_payloads; validation and test
                   parts unchanged), evenly spaced in mass
    all            every training payload (80 of the 100 instances)
    to75           training and validation payloads <= 75 kg only (data.split.train_mass_max);
                   every heavier instance is tested (out of range)

Open loop: `pinnpc eval-model` on each model's test instances (to75: those of 100-150 kg), the
rigid body with the identified payload (srb_identified) beside it. Closed loop: opi-pinnpc with
each model at the shipped gains on the standard and hard case sets, by the C++ campaign engine
(`pinnpc reproduce`, one campaign file per set written into OUT, kf with sensor noise as every
headline table), opi-srb and the shipped default beside them. Finished models, evaluations and
runs are kept (rerun = resume).

    /usr/bin/python3 scripts/physics_loss_study.py --data data/trot.h5 --out OUT
        [--pinnpc build/pinnpc] [--jobs 2] [--seeds 1] [--first-seed 1] [--recipes ours,paper]
        [--conditions n5,n10,n25,all,to75] [--lambdas 0,0.1,1] [--no-closed-loop]

Writes OUT/physics_loss.md (the tables) and OUT/physics_loss.json (every figure).
"""
import argparse
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import yaml

RECIPES = {"ours": "configs/pinn/trot.yaml", "paper": "configs/pinn/ablation/paper.yaml"}
CONDITIONS = {"n5": {"train_payloads": 5}, "n10": {"train_payloads": 10}, "n25": {"train_payloads": 25},
              "all": {}, "to75": {"train_mass_max": 75.0}}
OUT_OF_RANGE_KG = (100.0, 150.0)
FALL_COST = 200.0  # a fallen run's cost, as docs/tuning.md's


def lam_text(lam):
    return f"{lam:g}".replace(".", "p")


def model_name(recipe, cond, lam, seed):
    return f"{recipe}-{cond}-l{lam_text(lam)}" + (f"-s{seed}" if seed > 1 else "")


def run(cmd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"physics_loss_study: {' '.join(cmd)} failed (exit {r.returncode}); log: {log}")


def write_config(out, recipe, cond, lam):
    with open(RECIPES[recipe]) as f:
        cfg = yaml.safe_load(f)
    cfg["loss"]["physics_weight"] = lam
    cfg["data"]["split"].update(CONDITIONS[cond])
    cfg["baseline"] = False
    path = os.path.join(out, "configs", f"{recipe}-{cond}-l{lam_text(lam)}.yaml")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    text = yaml.safe_dump(cfg, sort_keys=False)
    if not os.path.exists(path) or open(path).read() != text:
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
    return path


def train_and_eval(a, recipe, cond, lam, seed):
    name = model_name(recipe, cond, lam, seed)
    model = os.path.join(a.out, "models", name + ".h5")
    os.makedirs(os.path.dirname(model), exist_ok=True)
    if not os.path.exists(model):
        cfg = write_config(a.out, recipe, cond, lam)
        run([a.pinnpc, "train", "--config", cfg, "--data", a.data, "--out", model, "--seed", str(seed)],
            os.path.join(a.out, "models", name + ".log"))
    ev = os.path.join(a.out, "eval", name)
    if not os.path.exists(os.path.join(ev, "metrics.json")):
        cmd = [a.pinnpc, "eval-model", "--model", model, "--baseline", model, "--data", a.data, "--out", ev]
        if cond == "to75":
            cmd += ["--payload-mass", str(OUT_OF_RANGE_KG[0]), str(OUT_OF_RANGE_KG[1])]
        os.makedirs(ev, exist_ok=True)
        run(cmd, os.path.join(a.out, "eval", name + ".log"))
    return name


def campaign_text(set_name, models, default_model):
    ctl = {"opi-srb": "{name: opi-pinnpc, predictor: srb-rk4}",
           "default": "{name: opi-pinnpc, predictor: pinn, model: %s}" % default_model}
    for name, path in models:
        ctl[name] = "{name: opi-pinnpc, predictor: pinn, model: %s}" % path
    lines = ["# Written by scripts/physics_loss_study.py: every model of the study in opi-pinnpc at the",
             f"# shipped gains on the {set_name} set (configs/reproduce/paper.yaml's scenario).",
             f'title: "physics-loss study, {set_name} set"', "method: default", "baseline: opi-srb",
             "controllers:"] + [f"  {k}: {v}" for k, v in ctl.items()]
    with open("configs/reproduce/paper.yaml") as f:
        paper = yaml.safe_load(f)
    scen = yaml.safe_dump({"scenario": paper["scenario"]}, sort_keys=False, default_flow_style=None)
    case_set = yaml.safe_load(open(f"configs/cases/{set_name}.yaml"))["cases"]
    first = case_set[0]["name"]
    lines += scen.rstrip().split("\n")
    lines += [f"cases: {{set: {set_name}, trot_start: 3.5}}", f"sets: {{paper: [{first}]}}",
              f"headline: {first}", "figures: []", "log_rate_hz: 50"]
    return "\n".join(lines) + "\n"


def closed_loop(a, names):
    models = [(n, os.path.abspath(os.path.join(a.out, "models", n + ".h5"))) for n in names]
    default_model = os.path.abspath("models/pinn/kirin-trot.h5")  # the trot model: the recipes' own data
    for set_name in ("standard", "hard"):
        path = os.path.join(a.out, f"campaign-{set_name}.yaml")
        text = campaign_text(set_name, models, default_model)
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
        run([a.pinnpc, "reproduce", "--config", path, "--jobs", str(a.jobs), "--no-progress",
             "--out", os.path.join(a.out, "closed", set_name)], os.path.join(a.out, f"closed-{set_name}.log"))


def run_metrics(a, set_name, label):
    d = os.path.join(a.out, "closed", set_name, "runs", label)
    out = {}
    for case in sorted(os.listdir(d)) if os.path.isdir(d) else []:
        m = os.path.join(d, case, "metrics.json")
        if os.path.exists(m):
            j = json.load(open(m))
            out[case] = {"mass": j["payload_mass_kg"], "fell": bool(j["fell"]),
                         "pos_mm": 1e3 * j["rmse_position_m"], "ori_mrad": 1e3 * j["rmse_orientation_rad"]}
    return out


def summarize(runs, mass_range=None):
    rows = [r for r in runs.values() if mass_range is None or mass_range[0] <= r["mass"] <= mass_range[1]]
    if not rows:
        return None
    n = len(rows)
    return {"cases": n, "falls": sum(r["fell"] for r in rows),
            "pos_mm": sum(r["pos_mm"] for r in rows) / n, "ori_mrad": sum(r["ori_mrad"] for r in rows) / n,
            "cost": sum(FALL_COST if r["fell"] else r["pos_mm"] + r["ori_mrad"] for r in rows) / n}


def open_loop(a, name):
    j = json.load(open(os.path.join(a.out, "eval", name, "metrics.json")))
    tr = json.load(open(os.path.join(a.out, "models", name + ".metrics.json")))
    pick = lambda key, pred: {k: j[key][pred][k] for k in ("position_m", "orientation_rad", "velocity_mps")}
    return {"pinn_1": pick("one_step", "pinn"), "pinn_10": pick("rollout10", "pinn"),
            "srb_1": pick("one_step", "srb_identified"), "srb_10": pick("rollout10", "srb_identified"),
            "B_v": j["force_response"]["pinn"]["v_rows"], "B_w": j["force_response"]["pinn"]["w_rows"],
            "test_instances": len(j["instances"]), "train_pairs": tr["pairs"]["train"],
            "best_epoch": tr["pinn"].get("best_epoch"), "seconds": tr["pinn"]["seconds"],
            "train_loss": tr["pinn"]["loss"]}


def fmt(v, spec=".2f"):
    return "—" if v is None else format(v, spec)


def tables(a, names, rec):
    md = ["# The physics loss where the paper says it matters", "",
          f"Written by `scripts/physics_loss_study.py` (data {a.data}, training seeds {a.first_seed}..{a.seeds}).", ""]
    md += ["## Open loop (test instances; to75: its 100-150 kg instances)", "",
           "| recipe | data | λ | train pairs | 1-step p (mm) | 1-step Θ (mrad) | 1-step v (mm/s) | 10-step p (mm) | "
           "10-step Θ (mrad) | 10-step v (mm/s) | B err v | B err ω | srb 10-step p / Θ / v |", "|" + "---|" * 13]
    for n in names:
        o = rec[n]["open"]
        p1, p10, s10 = o["pinn_1"], o["pinn_10"], o["srb_10"]
        md.append(f"| {rec[n]['recipe']} | {rec[n]['cond']} | {rec[n]['lambda']:g} | {o['train_pairs']} | "
                  f"{1e3 * p1['position_m']:.3f} | {1e3 * p1['orientation_rad']:.3f} | {1e3 * p1['velocity_mps']:.2f} | "
                  f"{1e3 * p10['position_m']:.2f} | {1e3 * p10['orientation_rad']:.2f} | {1e3 * p10['velocity_mps']:.1f} | "
                  f"{o['B_v']:.3f} | {o['B_w']:.3f} | {1e3 * s10['position_m']:.2f} / {1e3 * s10['orientation_rad']:.2f}"
                  f" / {1e3 * s10['velocity_mps']:.1f} |")
    md += ["", "## Closed loop (opi-pinnpc at the shipped gains, kf + noise; mean RMSE over the cases, "
           f"cost = pos + ori, a fall {FALL_COST:g})", "",
           "| controller | standard pos / ori (falls) | hard pos / ori (falls) | cases >= 100 kg pos / ori (falls) |",
           "|---|---|---|---|"]
    for label in ["opi-srb", "default"] + names:
        c = rec.get(label, {}).get("closed") or {}
        cells = []
        for key in ("standard", "hard", "heavy"):
            s = c.get(key)
            cells.append("—" if s is None else f"{s['pos_mm']:.2f} / {s['ori_mrad']:.2f} ({s['falls']}/{s['cases']})")
        md.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(md) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--pinnpc", default="build/pinnpc")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=1, help="training seeds first-seed..seeds (seed K > 1: models NAME-sK)")
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--recipes", default="ours,paper")
    ap.add_argument("--conditions", default="n5,n10,n25,all,to75")
    ap.add_argument("--lambdas", default="0,0.1,1")
    ap.add_argument("--no-closed-loop", action="store_true")
    a = ap.parse_args()
    for f, what in ((a.data, "--data"), (a.pinnpc, "--pinnpc")):
        if not os.path.exists(f):
            sys.exit(f"physics_loss_study: {what}: no such file '{f}'")
    recipes, conds = a.recipes.split(","), a.conditions.split(",")
    for r in recipes:
        if r not in RECIPES:
            sys.exit(f"physics_loss_study: --recipes: unknown recipe '{r}' (expected {', '.join(RECIPES)})")
    for c in conds:
        if c not in CONDITIONS:
            sys.exit(f"physics_loss_study: --conditions: unknown condition '{c}' (expected {', '.join(CONDITIONS)})")
    lambdas = [float(x) for x in a.lambdas.split(",")]
    os.makedirs(a.out, exist_ok=True)
    if not 1 <= a.first_seed <= a.seeds:
        sys.exit(f"physics_loss_study: --first-seed: expected 1..--seeds ({a.seeds}), got {a.first_seed}")
    jobs = [(r, c, l, s) for s in range(a.first_seed, a.seeds + 1) for r in recipes for c in conds for l in lambdas]
    with ThreadPoolExecutor(max_workers=a.jobs) as ex:
        names = list(ex.map(lambda t: train_and_eval(a, *t), jobs))
    print(f"physics_loss_study: {len(names)} models trained and evaluated", file=sys.stderr)
    if not a.no_closed_loop:
        closed_loop(a, names)
    rec = {}
    for (r, c, l, s), n in zip(jobs, names):
        rec[n] = {"recipe": r, "cond": c, "lambda": l, "seed": s, "open": open_loop(a, n)}
    for label in ["opi-srb", "default"] + names:
        std, hard = run_metrics(a, "standard", label), run_metrics(a, "hard", label)
        both = {**{"s/" + k: v for k, v in std.items()}, **{"h/" + k: v for k, v in hard.items()}}
        rec.setdefault(label, {})["closed"] = {"standard": summarize(std), "hard": summarize(hard),
                                               "heavy": summarize(both, OUT_OF_RANGE_KG)}
    with open(os.path.join(a.out, "physics_loss.json.tmp"), "w") as f:
        json.dump(rec, f, indent=1)
    os.replace(os.path.join(a.out, "physics_loss.json.tmp"), os.path.join(a.out, "physics_loss.json"))
    md = tables(a, names, rec)
    with open(os.path.join(a.out, "physics_loss.md"), "w") as f:
        f.write(md)
    print(md)


if __name__ == "__main__":
    main()
