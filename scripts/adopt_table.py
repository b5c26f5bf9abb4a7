#!/usr/bin/env python3
"""docs/robots.md's tables from `pinnpc adopt` folders (their metrics.json): per robot, every
controller's mean position / orientation RMSE over the evaluation cases with the default
estimator kf (and the truth), falls, and the targets of docs/adopt.md.

With `adopt --seeds N` folders, a third table: every controller's kf mean over the seeds with its
95 % interval, and opi-pinnpc's ratio to OPI + cMPC and to opi-srb over the seeds with its interval
and which one leads (evaluation.json `seeds`).

Usage: /usr/bin/python3 scripts/adopt_table.py DIR [DIR ...]"""
import json
import os
import sys

ORDER = ["acql", "cmpc", "opi-cmpc", "opi-srb", "opi-pinnpc", "l1-mpc"]


def cell(e):
    s = f"{e['rmse_position_m'] * 1e3:.2f} / {e['rmse_orientation_rad'] * 1e3:.2f}"
    s += f" ({e['falls']} fell)" if e["falls"] else ""
    return s + (f" ({e['lost_tracking']} lost)" if e.get("lost_tracking") else "")


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: adopt_table.py DIR [DIR ...]")
    rows, targets, seeds = [], [], []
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
        sb = m["evaluation"].get("seeds")
        if sb:
            cs, vs = sb["set"]["controllers"], sb["set"]["method_vs"]

            def ci(e):
                lo, hi = (e["ci95"] or [float("nan")] * 2)
                return f"{e['mean'] * 1e3:.2f} [{lo * 1e3:.2f}, {hi * 1e3:.2f}]"

            def ratio(base, q):
                p = vs[base][q]
                lo, hi = p["ratio_bootstrap_ci95"] or [float("nan")] * 2
                return f"{p['ratio']:.3f} [{lo:.3f}, {hi:.3f}] {p['lead']}"

            for v in ORDER:
                e = cs[v]
                seeds.append(f"| {name} ({sb['count']} seeds) | {v} | {ci(e['position'])} | {ci(e['orientation'])} | {e['falls']} | "
                             + (" | ".join(ratio(v, q) for q in ("position", "orientation")) if v != "opi-pinnpc" else "— | —") + " |")
        r1, r2 = checks["opi-pinnpc_over_opi-cmpc"], checks["opi-pinnpc_over_opi-srb"]
        if "seeds" in checks:  # the ratios over the seeds
            r1 = {k: checks["seeds"]["ratios"]["opi-pinnpc_over_opi-cmpc"][q]["ratio"]
                  for k, q in (("rmse_position_m", "position"), ("rmse_orientation_rad", "orientation"))}
            r2 = {k: checks["seeds"]["ratios"]["opi-pinnpc_over_opi-srb"][q]["ratio"]
                  for k, q in (("rmse_position_m", "position"), ("rmse_orientation_rad", "orientation"))}
        kfgt = checks["kf_over_ground_truth_position_max"]
        targets.append(f"| {name} | {m['robot']['mass_kg']:.2f} | {b:.3g} | {checks.get('seeds', {}).get('falls_kf', checks['falls_kf'])} | "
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
    if seeds:
        print()
        print("| robot | controller | kf pos (mm) [95 %] | kf ori (mrad) [95 %] | falls | opi-pinnpc / it, pos [95 %] lead "
              "| opi-pinnpc / it, ori [95 %] lead |")
        print("|---|---|---|---|---|---|---|")
        print("\n".join(seeds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
