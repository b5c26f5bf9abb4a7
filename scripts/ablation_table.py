#!/usr/bin/env python3
"""The model ablation table (docs/pinn.md, "Model options: the ablation"): for each PINN model file,
its open-loop errors from an `eval-model` directory (one-step and 10-step RMSE of position,
orientation and velocity; the force-response error of B = ∂x(T)/∂u, v and ω rows) beside its
closed loop: opi-pinnpc at its tuned defaults with that model on the 16 standard cases
(scripts/cases.py; mean position / orientation RMSE, falls, median MPC update time); and the
SRB-RK4 predictor's row (eval-model's `srb_identified`, opi-srb in closed loop).

Run from the repository root after building:
    /usr/bin/python3 scripts/ablation_table.py --out DIR [--jobs 2] [--pinnpc build/pinnpc]
        LABEL=MODEL.h5[:EVAL_DIR] ...
EVAL_DIR defaults to MODEL without .h5 plus `-eval` (`pinnpc eval-model --model MODEL.h5 --data
D --out EVAL_DIR`); a missing EVAL_DIR leaves the open-loop cells empty. `LABEL=MODEL.h5:EVAL_DIR@data-only`
reads the eval directory's `nn_data_only` row instead of `pinn` (for the data-only baseline that
`train` writes beside a model, evaluated with it). The closed-loop runs are one `pinnpc reproduce`
campaign in DIR (scripts/cases.py campaign_text, docs/reproduce.md "Table campaigns"; runs
DIR/runs/LABEL/CASE, LABEL of letters, digits, _ + -; the SRB-RK4 row's label srb-rk4), kept: a
rerun reuses them. Prints the Markdown table and writes DIR/ablation.md and DIR/ablation.json."""
import argparse
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402


def open_loop(eval_dir, row):
    path = os.path.join(eval_dir, "metrics.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        j = json.load(f)
    one, ten = j["one_step"][row], j["rollout10"][row]
    fr = j.get("force_response", {}).get(row)  # absent in evaluations written before it existed
    return {"one_step": [one["position_m"], one["orientation_rad"], one["velocity_mps"]],
            "rollout10": [ten["position_m"], ten["orientation_rad"], ten["velocity_mps"]],
            "force_response": [fr["v_rows"], fr["w_rows"]] if fr else [None, None]}


def closed_loop(runs, label):
    """The mean closed-loop figures of controller `label` over the standard cases of the campaign's runs."""
    res = [runs[(label, c["name"])] for c in cases.STANDARD]
    ms = [r["mpc_ms_median"] for r in res if r["mpc_ms_median"] is not None]
    return {"rmse_position_m": statistics.mean(r["rmse_position_m"] for r in res),
            "rmse_orientation_rad": statistics.mean(r["rmse_orientation_rad"] for r in res),
            "fell": sum(1 for r in res if r["fell"]),
            "mpc_ms_median": statistics.median(ms) if ms else None}


def fmt(x, spec=".3g"):
    return "" if x is None else format(x, spec)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pinnpc", default="build/pinnpc")
    ap.add_argument("--out", required=True)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--srb-eval", default=None, help="an eval-model directory whose srb_identified row is the SRB-RK4 row")
    ap.add_argument("models", nargs="+", help="LABEL=MODEL.h5[:EVAL_DIR][@data-only]")
    a = ap.parse_args()
    cases.load_controllers(a.pinnpc)  # the registry's variants: opi-pinnpc's and opi-srb's controller values
    rows, controllers = [], []
    for spec in a.models:
        if "=" not in spec:
            sys.exit(f"error: {spec}: expected LABEL=MODEL.h5[:EVAL_DIR]")
        label, rest = spec.rsplit("=", 1)
        row = "pinn"
        if rest.endswith("@data-only"):
            rest, row = rest[: -len("@data-only")], "nn_data_only"
        model, _, eval_dir = rest.partition(":")
        if not os.path.exists(model):
            sys.exit(f"error: {model}: file not found")
        eval_dir = eval_dir or (model[:-3] if model.endswith(".h5") else model) + "-eval"
        rows.append({"label": label, "model": model, "open_loop": open_loop(eval_dir, row)})
        controllers.append((label, cases.controller_text("opi-pinnpc", model=model)))
    rows.append({"label": "SRB-RK4, identified payload (opi-srb)", "model": None,
                 "open_loop": open_loop(a.srb_eval, "srb_identified") if a.srb_eval else None})
    controllers.append(("srb-rk4", cases.VARIANTS["opi-srb"]))
    runs = cases.run_campaign(a.pinnpc, a.out, cases.campaign_text("model ablation", controllers, "standard"), a.jobs)
    for r, (label, _) in zip(rows, controllers):
        r["closed_loop"] = closed_loop(runs, label)
    head = ("| model | 1-step p (m) | 1-step Θ (rad) | 1-step v (m/s) | 10-step p (m) | 10-step Θ (rad) | "
            "10-step v (m/s) | B err v | B err ω | closed loop pos (mm) | ori (mrad) | fell | mpc_ms median |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    lines = [head]
    for r in rows:
        o, c = r["open_loop"], r["closed_loop"]
        ol = ([fmt(x) for x in o["one_step"] + o["rollout10"]] + [fmt(x, ".3f") for x in o["force_response"]]
              if o else [""] * 8)
        lines.append(f"| {r['label']} | " + " | ".join(ol) + f" | {1e3 * c['rmse_position_m']:.2f} | "
                     f"{1e3 * c['rmse_orientation_rad']:.2f} | {c['fell']} | {fmt(c['mpc_ms_median'], '.3f')} |")
    table = "\n".join(lines) + "\n"
    print(table)
    cases.write_table(a.out, "ablation", table, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
