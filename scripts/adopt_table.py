#!/usr/bin/env python3
"""docs/robots.md's tables from `pinnpc adopt` folders (their metrics.json): per robot, every
controller's mean position / orientation RMSE over the evaluation cases with the default
estimator kf (and the truth), falls, and the targets of docs/adopt.md.

Usage: /usr/bin/python3 scripts/adopt_table.py DIR [DIR ...]"""
import json
import os
import sys

ORDER = ["acql", "cmpc", "opi-cmpc", "opi-srb", "opi-pinnpc", "l1-mpc"]


def cell(e):
    s = f"{e['rmse_position_m'] * 1e3:.2f} / {e['rmse_orientation_rad'] * 1e3:.2f}"
    return s + (f" ({e['falls']} fell)" if e["falls"] else "")


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: adopt_table.py DIR [DIR ...]")
    rows, targets = [], []
    for d in sys.argv[1:]:
        with open(os.path.join(d, "metrics.json")) as f:
            m = json.load(f)
        name = os.path.splitext(os.path.basename(m["robot"]["mjcf"]))[0]
        means, checks = m["summary"]["means"], m["summary"]["checks"]
        b = m["bound"]["payload_trot_max_kg"]
        for est in ("kf", "ground_truth"):
            if est not in means["opi-pinnpc"]:
                continue
            rows.append(f"| {name} | {est} | " + " | ".join(cell(means[v][est]) for v in ORDER) + " |")
        r1, r2 = checks["opi-pinnpc_over_opi-cmpc"], checks["opi-pinnpc_over_opi-srb"]
        kfgt = checks["kf_over_ground_truth_position_max"]
        targets.append(f"| {name} | {m['robot']['mass_kg']:.2f} | {b:.3g} | {checks['falls_kf']} | "
                       f"{'—' if kfgt is None else f'{kfgt:.2f}'} | {r1['rmse_position_m']:.2f} / {r1['rmse_orientation_rad']:.2f} | "
                       f"{r2['rmse_position_m']:.2f} / {r2['rmse_orientation_rad']:.2f} | "
                       f"{'yes' if checks['all_targets_met'] else 'no'} | {m['wall_time_s'] / 60:.1f}{' (quick)' if m['quick'] else ''} |")
    print("| robot | estimator | " + " | ".join(ORDER) + " |")
    print("|---|---|" + "---|" * len(ORDER))
    print("\n".join(rows))
    print()
    print("| robot | mass (kg) | trotting bound (kg) | falls (kf) | kf / truth pos, worst | opi-pinnpc / OPI + cMPC pos / ori "
          "| opi-pinnpc / opi-srb pos / ori | all targets | wall (min) |")
    print("|---|---|---|---|---|---|---|---|---|")
    print("\n".join(targets))
    return 0


if __name__ == "__main__":
    sys.exit(main())
