#!/usr/bin/env python3
"""metrics.json's motor_saturation share (docs/outputs.md) recomputed from a run's log.csv, for
runs of builds that did not write it: the stance leg-samples (stance_* = 1) of the tracked phase
(tracking = 1; every row if none) with some joint's |tau_*| >= (1 - 1e-9) x its limit.
Exact at --log-rate 1000 (every tick logged).

    /usr/bin/python3 scripts/motor_saturation.py RUN/log.csv --limit 33.5
    /usr/bin/python3 scripts/motor_saturation.py RUN/log.csv --limit 350,350,3500   # HAA, HFE, KFE
"""
import argparse

from csv_rows import fail, read_columns

LEGS = ["LF", "RF", "LH", "RH"]
JOINTS = ["HAA", "HFE", "KFE"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log", help="log.csv of pinnpc sim")
    ap.add_argument("--limit", required=True, help="effort limit, N·m | N: one for every joint or HAA,HFE,KFE")
    a = ap.parse_args()
    try:
        lim = [float(v) for v in a.limit.split(",")]
    except ValueError:
        fail(f"--limit: expected numbers, got {a.limit}")
    lim = lim * 3 if len(lim) == 1 else lim
    if len(lim) != 3:
        fail(f"--limit: expected 1 or 3 values, got {len(lim)}")
    need = ["tracking"] + [f"stance_{l}" for l in LEGS] + [f"tau_{l}_{j}" for l in LEGS for j in JOINTS]
    c = read_columns(a.log, need)
    rows = [i for i, t in enumerate(c["tracking"]) if t == 1.0] or range(len(c["tracking"]))
    n = at_any = 0
    per = [0, 0, 0]
    for i in rows:
        for leg in LEGS:
            if c["stance_" + leg][i] != 1.0:
                continue
            n += 1
            at = [abs(c[f"tau_{leg}_{j}"][i]) >= (1 - 1e-9) * lim[k] for k, j in enumerate(JOINTS)]
            at_any += any(at)
            per = [p + x for p, x in zip(per, at)]
    share = lambda k: k / n if n else 0.0
    print(f"stance_samples {n} share {share(at_any):.4f} " +
          " ".join(f"{j} {share(per[k]):.4f}" for k, j in enumerate(JOINTS)))


if __name__ == "__main__":
    main()
