#!/usr/bin/env python3
"""The MPC's time per controller over a campaign's runs (`pinnpc reproduce` or `trials` folders):
from every run's metrics.json `mpc_ms` and `realtime_factor`, per controller the median over runs
of each run's median and p99 update time, the worst run's p99, the median real-time factor, the
fallbacks (`mpc_solves.fallback`) and the median µs per tick of the controller outside the MPC
(`loop_profile_us.controller_other`: the force QP, PID, legs) — docs/mpc.md "Closed loop, both
backends". Controllers without an MPC (acql) get their real-time factor and tick only.

    /usr/bin/python3 scripts/mpc_times.py DIR [DIR ...]"""
import glob
import json
import os
import statistics
import sys


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for d in sys.argv[1:]:
        runs = os.path.join(d, "runs")
        if not os.path.isdir(runs):
            sys.exit(f"mpc_times: {d}: no runs/ folder (a reproduce or trials output)")
        per = {}
        for f in glob.glob(os.path.join(runs, "**", "metrics.json"), recursive=True):
            m = json.load(open(f))
            rel = os.path.relpath(f, runs).split(os.sep)
            label = rel[1] if rel[0].startswith("seed") and len(rel) > 3 else rel[0]
            per.setdefault(label, []).append(m)
        print(f"{d}\n| controller | runs | median ms | p99 ms, median run | p99 ms, worst run | real-time factor | "
              "fallbacks | rest of the controller µs/tick |")
        print("|---|---|---|---|---|---|---|---|")
        for label in sorted(per):
            ms = per[label]
            rtf = statistics.median(m["realtime_factor"] for m in ms)
            other = [m["loop_profile_us"]["controller_other"] for m in ms if "loop_profile_us" in m]
            rest = f"{statistics.median(other):.1f}" if other else "—"
            mpc = [m for m in ms if m.get("mpc_ms") and m["mpc_ms"].get("count")]
            if not mpc:
                print(f"| {label} | {len(ms)} | — | — | — | {rtf:.1f} | — | {rest} |")
                continue
            print(f"| {label} | {len(ms)} | {statistics.median(m['mpc_ms']['median'] for m in mpc):.3f} | "
                  f"{statistics.median(m['mpc_ms']['p99'] for m in mpc):.3f} | {max(m['mpc_ms']['p99'] for m in mpc):.3f} | "
                  f"{rtf:.1f} | {sum(m.get('mpc_solves', {}).get('fallback', 0) for m in mpc)} | {rest} |")


if __name__ == "__main__":
    main()
