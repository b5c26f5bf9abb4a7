#!/usr/bin/python3
"""Tracking errors of a `pinnpc sim` run, like the paper's Fig. 3.

usage: scripts/plot_run.py LOG.csv OUT.png

Reads LOG.csv (docs/outputs.md) and draws two panels of three subplots over time:
(a) position errors x, y, z (m) and (b) orientation errors yaw, pitch, roll (rad), each the
truth minus the controller's reference (angles wrapped to (-pi, pi]). The tracked phase
(column `tracking` = 1, the RMSE window) is shaded. Needs matplotlib (Debian:
python3-matplotlib; run with /usr/bin/python3).
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_rows import fail, read_columns  # noqa: E402


LOG_COLUMNS = ["t", "tracking", "px", "py", "pz", "roll", "pitch", "yaw",
            "ref_px", "ref_py", "ref_pz", "ref_roll", "ref_pitch", "ref_yaw"]


def read_log(path):
    return read_columns(path, LOG_COLUMNS)


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def tracked_spans(t, tracking):
    spans, start = [], None
    for ti, on in zip(t, tracking):
        if on > 0.5 and start is None:
            start = ti
        elif on <= 0.5 and start is not None:
            spans.append((start, ti))
            start = None
    if start is not None:
        spans.append((start, t[-1]))
    return spans


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        sys.exit(2)
    log_path, out_path = argv[1], argv[2]
    cols = read_log(log_path)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("matplotlib: expected it installed (Debian: python3-matplotlib, run with /usr/bin/python3), got ImportError")

    t = cols["t"]
    pos = [("x", "px"), ("y", "py"), ("z", "pz")]
    ori = [("yaw", "yaw"), ("pitch", "pitch"), ("roll", "roll")]
    spans = tracked_spans(t, cols["tracking"])

    fig, axes = plt.subplots(3, 2, figsize=(11, 7), sharex=True)
    for col, (items, unit, wrap_it, title) in enumerate([
            (pos, "m", False, "(a) position tracking error"),
            (ori, "rad", True, "(b) orientation tracking error")]):
        for row, (label, key) in enumerate(items):
            ax = axes[row][col]
            err = [a - r for a, r in zip(cols[key], cols["ref_" + key])]
            if wrap_it:
                err = [wrap(e) for e in err]
            for s, e in spans:
                ax.axvspan(s, e, color="0.92", zorder=0)
            ax.plot(t, err, lw=0.9, color="C0")
            ax.axhline(0.0, color="0.4", lw=0.6)
            ax.set_ylabel(f"{label} error ({unit})")
            ax.grid(True, lw=0.3)
            if row == 0:
                ax.set_title(title)
            if row == 2:
                ax.set_xlabel("time (s)")
    fig.suptitle(f"{log_path}  (shaded: tracked phase)", fontsize=9)
    fig.tight_layout()
    try:
        fig.savefig(out_path, dpi=120)
    except OSError as e:
        fail(f"{out_path}: {e.strerror}")


if __name__ == "__main__":
    main(sys.argv)
