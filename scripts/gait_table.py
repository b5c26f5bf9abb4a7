#!/usr/bin/env python3
"""Gait table (docs/gaits.md): `pinnpc sim` for every gait (trot, pace, bound, walk, each with
its own default period and duty) and every controller variant of scripts/cases.py, Kirin with
a 30 kg payload at the torso origin, 0.2 m/s along yaw 2.95 rad, 10 s of gait after the
variant's latest start (OPI ≤ 3 s, then the 0.5 s stand; the RMSE window is the whole gait,
so it is longer than 10 s when the OPI phase ends early): the scenario of
configs/scenarios/cmpc-<gait>-30kg.yaml with the variant's controller.

With --set NAME (tuning, standard or hard of scripts/cases.py) every gait runs that case set
instead (the trot cases' payloads, offsets, speeds, headings and pushes in each gait) and the
table gives each gait's mean over the set and its falls (docs/gaits.md "One model for every
gait"); --model overrides opi-pinnpc's PINN, --estimator the estimator (default: the tables'
ground truth).

Run from the repository root after building:
    /usr/bin/python3 scripts/gait_table.py [--gaits trot,pace,bound,walk]
        [--controllers opi-cmpc,cmpc,acql,opi-pinnpc] [--mass 30] [--jobs 2] [--pinnpc build/pinnpc]
        [--set tuning|standard|hard] [--model M.h5] [--estimator kf|ground_truth] [--out out/gait-table]
The runs are `pinnpc reproduce` campaigns (scripts/cases.py campaign_text; docs/reproduce.md
"Table campaigns"): one in OUT with a case per gait (runs OUT/runs/VARIANT/GAIT), with --set one
per gait in OUT/GAIT (runs OUT/GAIT/runs/VARIANT/CASE); kept: a rerun reuses finished runs —
delete OUT after a rebuild that changes the controllers. Prints a Markdown table (position and
orientation RMSE, per-axis RMSEs, falls) and writes it to OUT/table.md and the figures to
OUT/table.json. Exits 1 if a run fell."""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402

GAITS = ["trot", "pace", "bound", "walk"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pinnpc", default="build/pinnpc")
    ap.add_argument("--out", default="out/gait-table")
    ap.add_argument("--gaits", default=",".join(GAITS))
    ap.add_argument("--controllers", default="opi-cmpc,cmpc,acql,opi-pinnpc")
    ap.add_argument("--mass", type=float, default=30.0, help="payload kg at the torso origin")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--set", choices=sorted(cases.SETS), help="run this case set in every gait (means per gait)")
    ap.add_argument("--model", help="opi-pinnpc's PINN (default: the robot map's)")
    ap.add_argument("--estimator", choices=["kf", "ground_truth"])
    a = ap.parse_args()
    cases.load_controllers(a.pinnpc)  # the registry's variants
    gaits, ctrls = a.gaits.split(","), a.controllers.split(",")
    for g in gaits:
        if g not in GAITS:
            sys.exit(f"error: --gaits: expected names from {', '.join(GAITS)}, got '{g}'")
    for c in ctrls:
        if c not in cases.VARIANTS:
            sys.exit(f"error: --controllers: expected names from {', '.join(cases.VARIANTS)}, got '{c}'")
    if a.set:
        return case_set_table(a, gaits, ctrls)
    gait_cases = [cases.case_text({"name": g, "mass": a.mass, "offset": (0.0, 0.0), "speed": 0.2, "yaw": 2.95, "pushes": []},
                                  scenario=f"gait: {{type: {g}}}") for g in gaits]
    text = cases.campaign_text(f"gait table, {a.mass:g} kg", [(c, cases.controller_text(c, model=a.model)) for c in ctrls],
                               gait_cases, estimator=a.estimator)
    by = cases.run_campaign(a.pinnpc, a.out, text, a.jobs)

    def f3(v):
        return ", ".join(f"{x:.4f}" for x in v)

    lines = ["| gait | controller | fell | rmse_position_m | rmse_orientation_rad | rmse_xyz_m | rmse_rpy_rad | "
             "tracked s |", "|---|---|---|---|---|---|---|---|"]
    rows, ok = [], True
    for g, c in ((g, c) for g in gaits for c in ctrls):
        r = dict(by[(c, g)], case=f"m{a.mass:g}")
        ok &= not r["fell"]
        rows.append({"gait": g, "variant": c, **r})
        lines.append(f"| {g} | {c} | {'yes' if r['fell'] else 'no'} | {r['rmse_position_m']:.4f} | "
                     f"{r['rmse_orientation_rad']:.4f} | {f3(r['rmse_xyz_m'])} | {f3(r['rmse_rpy_rad'])} | "
                     f"{r['tracked_samples'] / 1000.0:.1f} |")
    table = "\n".join(lines) + "\n"
    print(table)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(table)
    with open(os.path.join(a.out, "table.json"), "w") as f:
        json.dump({"mass_kg": a.mass, "rows": rows}, f, indent=1)
    return 0 if ok else 1


def case_set_table(a, gaits, ctrls):
    """Every gait × controller × case of the set: mean position / orientation RMSE (mm / mrad) per
    gait and controller, falls, and each gait's per-case figures in OUT/table.json."""
    by = {}
    for g in gaits:
        text = cases.campaign_text(f"gait table, {g}, {a.set} set",
                                   [(c, cases.controller_text(c, model=a.model)) for c in ctrls], a.set,
                                   estimator=a.estimator, gait=f"{{type: {g}}}")
        runs = cases.run_campaign(a.pinnpc, os.path.join(a.out, g), text, a.jobs)
        for c in ctrls:
            by[(g, c)] = [runs[(c, k["name"])] for k in cases.SETS[a.set]]
    lines = [f"Set `{a.set}` ({len(cases.SETS[a.set])} cases) in each gait, estimator "
             f"`{a.estimator or cases.TABLE_ESTIMATOR}`; mean over the cases, position mm / orientation mrad.", "",
             "| gait | " + " | ".join(ctrls) + " |", "|---|" + "---|" * len(ctrls)]
    ok, rows = True, []
    for g in gaits:
        cells = []
        for c in ctrls:
            rs = by[(g, c)]
            falls = sum(bool(r["fell"]) for r in rs)
            ok &= falls == 0
            pos = sum(r["rmse_position_m"] for r in rs) / len(rs) * 1e3
            ori = sum(r["rmse_orientation_rad"] for r in rs) / len(rs) * 1e3
            cells.append(f"{pos:.2f} / {ori:.2f}" + (f" ({falls} fell)" if falls else ""))
            rows.append({"gait": g, "variant": c, "position_mm": pos, "orientation_mrad": ori, "falls": falls,
                         "cases": rs})
        lines.append(f"| {g} | " + " | ".join(cells) + " |")
    table = "\n".join(lines) + "\n"
    print(table)
    cases.write_table(a.out, "table", table, {"set": a.set, "model": a.model, "estimator": a.estimator, "rows": rows})
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
