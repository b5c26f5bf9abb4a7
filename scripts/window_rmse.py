#!/usr/bin/env python3
"""RMSE over a later window of the trot, from the log.csv files scripts/trot_table.py leaves
(docs/tuning.md "The start of the trot"): for each controller folder under OUT/SET, the mean
over its cases of the position / orientation RMSE over the whole tracked phase and over the
tracked phase after its first SKIP seconds. The logs are written at 10 Hz by
scripts/cases.py, so these RMSEs are sampled more coarsely than metrics.json's (1 kHz).

    /usr/bin/python3 scripts/window_rmse.py out/eval/standard [--skip 3] [--match PREFIX]

Works on a `pinnpc reproduce` folder's runs/ too (ROOT = DIR/runs; its logs are at the campaign's
log_rate_hz); --match keeps the cases whose folder name starts with PREFIX (e.g. pace_)."""
import argparse
import csv
import glob
import math
import os
import sys


def rmse(path, skip):
    rows = [r for r in csv.DictReader(open(path)) if r["tracking"] == "1"]
    t0 = float(rows[0]["t"])
    sp = so = 0.0
    n = 0
    for r in rows:
        if float(r["t"]) - t0 < skip:
            continue
        sp += sum((float(r[k]) - float(r["ref_" + k])) ** 2 for k in ("px", "py", "pz"))
        e = [(float(r[k]) - float(r["ref_" + k]) + math.pi) % (2 * math.pi) - math.pi for k in ("roll", "pitch", "yaw")]
        so += sum(x * x for x in e)
        n += 1
    return math.sqrt(sp / n), math.sqrt(so / n)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root")
    ap.add_argument("--skip", type=float, default=3.0, help="s of trot left out at its start")
    ap.add_argument("--match", default="", help="only the cases whose folder name starts with this")
    a = ap.parse_args()
    print(f"| controller | whole trot (mm / mrad) | after the first {a.skip:g} s (mm / mrad) | runs |\n|---|---|---|---|")
    for d in sorted(glob.glob(os.path.join(a.root, "*", ""))):
        files = sorted(f for f in glob.glob(os.path.join(d, "*", "log.csv"))
                       if os.path.basename(os.path.dirname(f)).startswith(a.match))
        if not files:
            continue
        whole = [rmse(f, 0.0) for f in files]
        late = [rmse(f, a.skip) for f in files]
        m = lambda v, i: 1e3 * sum(x[i] for x in v) / len(v)  # noqa: E731
        print(f"| {os.path.basename(d.rstrip('/'))} | {m(whole, 0):.2f} / {m(whole, 1):.2f} | "
              f"{m(late, 0):.2f} / {m(late, 1):.2f} | {len(files)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
