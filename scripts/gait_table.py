#!/usr/bin/env python3
"""Gait table (docs/gaits.md): `pinnpc sim` for every gait (trot, pace, bound, walk, each with
its own default period and duty) and every controller variant of scripts/cases.py, Kirin with
a 30 kg payload at the torso origin, 0.2 m/s along yaw 2.95 rad, 10 s of gait after the
variant's latest start (OPI ≤ 3 s, then the 0.5 s stand; the RMSE window is the whole gait,
so it is longer than 10 s when the OPI phase ends early): the scenario of
configs/scenarios/cmpc-<gait>-30kg.yaml with the variant's controller.

Run from the repository root after building:
    /usr/bin/python3 scripts/gait_table.py [--gaits trot,pace,bound,walk]
        [--controllers opi-cmpc,cmpc,acql,opi-pinnpc] [--mass 30] [--jobs 2] [--pinnpc build/pinnpc]
        [--out out/gait-table]
Writes one output folder per run under OUT (kept: a rerun reuses finished runs — delete OUT
after a rebuild that changes the controllers), prints a Markdown table (position and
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
    a = ap.parse_args()
    gaits, ctrls = a.gaits.split(","), a.controllers.split(",")
    for g in gaits:
        if g not in GAITS:
            sys.exit(f"error: --gaits: expected names from {', '.join(GAITS)}, got '{g}'")
    for c in ctrls:
        if c not in cases.VARIANTS:
            sys.exit(f"error: --controllers: expected names from {', '.join(cases.VARIANTS)}, got '{c}'")
    case = {"name": f"m{a.mass:g}", "mass": a.mass, "offset": (0.0, 0.0), "speed": 0.2, "yaw": 2.95, "pushes": []}
    tasks = [dict(pinnpc=a.pinnpc, out_dir=os.path.join(a.out, c, g), variant=c, case=case,
                  gait=f"{{type: {g}}}") for g in gaits for c in ctrls]
    results = cases.run_many(a.jobs, tasks)

    def f3(v):
        return ", ".join(f"{x:.4f}" for x in v)

    lines = ["| gait | controller | fell | rmse_position_m | rmse_orientation_rad | rmse_xyz_m | rmse_rpy_rad | "
             "tracked s |", "|---|---|---|---|---|---|---|---|"]
    rows, ok = [], True
    for t, r in zip(tasks, results):
        g = t["gait"][7:-1]
        ok &= not r["fell"]
        rows.append({"gait": g, "variant": t["variant"], **r})
        lines.append(f"| {g} | {t['variant']} | {'yes' if r['fell'] else 'no'} | {r['rmse_position_m']:.4f} | "
                     f"{r['rmse_orientation_rad']:.4f} | {f3(r['rmse_xyz_m'])} | {f3(r['rmse_rpy_rad'])} | "
                     f"{r['tracked_samples'] / 1000.0:.1f} |")
    table = "\n".join(lines) + "\n"
    print(table)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(table)
    with open(os.path.join(a.out, "table.json"), "w") as f:
        json.dump({"mass_kg": a.mass, "rows": rows}, f, indent=1)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
