#!/usr/bin/python3
"""Continuous identification through a payload change during the trot, from `pinnpc sim` logs.

usage: scripts/plot_payload_change.py OUT.png LOG.csv [LOG.csv ...]

Each LOG.csv is the log.csv of a `pinnpc sim` run with a payload event (docs/outputs.md); its
column is titled with the run's folder name. Three panels per run over time: (a) the payload
mass estimate m̂_p (`mass_est`) and the truth (`mass_true`), with the ±5 % band around the truth
after the change, (b) the CoM offset estimate x, y (`offset_est_*`) and its truth
(`offset_true_*`), (c) the position tracking error ‖p − p_ref‖ over the tracked rows. The change
is the first row where the true payload (mass or offset) differs from the previous row.

Prints one line per run: the change time, the time after it from which |m̂_p − m_p| ≤ 5 % m_p
holds to the end of the log ("within 5 % after"), the time after it from which the offset error
stays ≤ 5 mm, the position / orientation RMSE over the tracked rows before the change, over the
2 s after it and from it to the end, and the final mass error. Needs matplotlib (Debian:
python3-matplotlib; run with /usr/bin/python3).
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_rows import fail, read_columns  # noqa: E402

NEED = ["t", "tracking", "px", "py", "pz", "roll", "pitch", "yaw", "ref_px", "ref_py", "ref_pz", "ref_roll",
        "ref_pitch", "ref_yaw", "mass_est", "mass_true", "offset_est_x", "offset_est_y", "offset_true_x",
        "offset_true_y"]


def read(path):
    return read_columns(path, NEED)


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def analyse(c, path):
    t = c["t"]
    n = len(t)
    change = next((i for i in range(1, n) if c["mass_true"][i] != c["mass_true"][i - 1]
                   or c["offset_true_x"][i] != c["offset_true_x"][i - 1]
                   or c["offset_true_y"][i] != c["offset_true_y"][i - 1]), None)
    if change is None:
        fail(f"{path}: expected a payload change (mass_true or offset_true_* changing), got a constant payload")
    tc = t[change]
    pos = [math.sqrt(sum((c[a][i] - c["ref_" + a][i]) ** 2 for a in ("px", "py", "pz"))) for i in range(n)]
    ori = [math.sqrt(sum(wrap(c[a][i] - c["ref_" + a][i]) ** 2 for a in ("roll", "pitch", "yaw"))) for i in range(n)]

    def rmse(e, lo, hi):
        v = [e[i] ** 2 for i in range(n) if lo <= t[i] < hi and c["tracking"][i] > 0.5]
        return math.sqrt(sum(v) / len(v)) if v else float("nan")

    def settle(bad):
        last = None
        for i in range(change, n):
            if bad(i):
                last = i
        if last is None:
            return 0.0
        return None if last == n - 1 else t[last + 1] - tc

    m_in = settle(lambda i: abs(c["mass_est"][i] - c["mass_true"][i]) > 0.05 * c["mass_true"][i])
    o_in = settle(lambda i: math.hypot(c["offset_est_x"][i] - c["offset_true_x"][i],
                                       c["offset_est_y"][i] - c["offset_true_y"][i]) > 0.005)
    return {
        "change": tc, "mass_within_s": m_in, "offset_within_s": o_in,
        "rmse_before": (rmse(pos, 0.0, tc), rmse(ori, 0.0, tc)),
        "rmse_2s": (rmse(pos, tc, tc + 2.0), rmse(ori, tc, tc + 2.0)),
        "rmse_after": (rmse(pos, tc, math.inf), rmse(ori, tc, math.inf)),
        "mass_final": (c["mass_est"][-1], c["mass_true"][-1]), "pos": pos,
    }


def fmt_s(v):
    return "never" if v is None else f"{v:.3f} s"


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        sys.exit(2)
    out, paths = argv[1], argv[2:]
    runs = []
    for p in paths:
        c = read(p)
        a = analyse(c, p)
        name = os.path.basename(os.path.dirname(os.path.abspath(p)))
        runs.append((name, c, a))
        me, mt = a["mass_final"]
        print(f"{name}: change at {a['change']:.3f} s; mass within 5 % after {fmt_s(a['mass_within_s'])}; "
              f"offset within 5 mm after {fmt_s(a['offset_within_s'])}; RMSE pos/ori before "
              f"{1e3 * a['rmse_before'][0]:.2f} mm / {1e3 * a['rmse_before'][1]:.2f} mrad, 2 s after "
              f"{1e3 * a['rmse_2s'][0]:.2f} / {1e3 * a['rmse_2s'][1]:.2f}, after {1e3 * a['rmse_after'][0]:.2f} / "
              f"{1e3 * a['rmse_after'][1]:.2f}; final m̂_p {me:.2f} kg (true {mt:g}, {100 * (me - mt) / mt:+.2f} %)")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("matplotlib: expected it installed (Debian: python3-matplotlib, run with /usr/bin/python3), got ImportError")
    fig, axes = plt.subplots(3, len(runs), figsize=(4.2 * len(runs), 8.5), sharex="col", squeeze=False)
    for j, (name, c, a) in enumerate(runs):
        t, tc = c["t"], a["change"]
        ax = axes[0][j]
        ax.plot(t, c["mass_est"], color="C0", lw=1.0, label="m̂_p")
        ax.plot(t, c["mass_true"], color="k", ls="--", lw=1.0, label="m_p (truth)")
        after = [i for i in range(len(t)) if t[i] >= tc]
        ax.fill_between([t[i] for i in after], [0.95 * c["mass_true"][i] for i in after],
                        [1.05 * c["mass_true"][i] for i in after], color="0.85", label="±5 %")
        ax.set_title(f"{name}\nmass within 5 % {fmt_s(a['mass_within_s'])} after the change", fontsize=8)
        ax.set_ylabel("payload mass (kg)")
        ax = axes[1][j]
        for k, x in enumerate("xy"):
            ax.plot(t, [1e3 * v for v in c[f"offset_est_{x}"]], color=f"C{k}", lw=1.0, label=f"estimate {x}")
            ax.plot(t, [1e3 * v for v in c[f"offset_true_{x}"]], color=f"C{k}", ls="--", lw=1.0, label=f"truth {x}")
        ax.set_ylabel("CoM offset (mm, torso frame)")
        ax = axes[2][j]
        tr = [i for i in range(len(t)) if c["tracking"][i] > 0.5]
        ax.plot([t[i] for i in tr], [1e3 * a["pos"][i] for i in tr], color="C3", lw=0.8)
        ax.set_ylabel("‖p − p_ref‖ (mm)")
        ax.set_xlabel("time (s)")
        ax.set_title(f"RMSE before {1e3 * a['rmse_before'][0]:.2f} mm, after {1e3 * a['rmse_after'][0]:.2f} mm",
                     fontsize=8)
        for ax in (axes[0][j], axes[1][j], axes[2][j]):
            ax.axvline(tc, color="0.5", lw=0.8, ls=":")
            ax.grid(True, lw=0.3)
        axes[0][j].legend(fontsize=7)
        axes[1][j].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    tmp = out + ".tmp.png"
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, out)
    except OSError as e:
        fail(f"{out}: {e.strerror}")


if __name__ == "__main__":
    main(sys.argv)
