#!/usr/bin/python3
"""Payload estimate against the truth over time, from a `pinnpc identify` run.

usage: scripts/plot_identification.py IDENTIFICATION.csv OUT.png

Reads IDENTIFICATION.csv (docs/ident.md) and draws three panels over time: (a) the payload
mass estimate m̂_p and the true m_p (kg), (b) the three components of the estimate p̂ + Ψ of
p = I⁻¹ (r_p × m_p g) and their truth (rad/s², world), (c) the CoM offset estimate (x, y)
and its truth (m, torso frame). The time the estimate settled (column `settled` turning 1)
is marked. Needs matplotlib (Debian: python3-matplotlib; run with /usr/bin/python3).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_rows import fail, read_columns  # noqa: E402

NEED = ["t", "mass_est", "mass_true", "p_est_x", "p_est_y", "p_est_z", "p_true_x", "p_true_y", "p_true_z",
        "offset_est_x", "offset_est_y", "offset_true_x", "offset_true_y", "settled"]




def read(path):
    return read_columns(path, NEED)


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        sys.exit(2)
    path, out = argv[1], argv[2]
    c = read(path)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("matplotlib: expected it installed (Debian: python3-matplotlib, run with /usr/bin/python3), got ImportError")
    t = c["t"]
    settled = next((ti for ti, s in zip(t, c["settled"]) if s > 0.5), None)
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    ax = axes[0]
    ax.plot(t, c["mass_est"], color="C0", label="estimate m̂_p")
    ax.plot(t, c["mass_true"], color="k", ls="--", lw=1.0, label="truth m_p")
    ax.set_ylabel("payload mass (kg)")
    ax.set_title("(a) payload mass")
    ax = axes[1]
    for i, a in enumerate("xyz"):
        ax.plot(t, c[f"p_est_{a}"], color=f"C{i}", label=f"p̂_{a} + Ψ_{a}")
        ax.plot(t, c[f"p_true_{a}"], color=f"C{i}", ls="--", lw=1.0, label=f"p_{a} (truth)")
    ax.set_ylabel("p (rad/s², world)")
    ax.set_title("(b) payload angular acceleration p = I⁻¹ (r_p × m_p g)")
    ax = axes[2]
    for i, a in enumerate("xy"):
        ax.plot(t, c[f"offset_est_{a}"], color=f"C{i}", label=f"estimate {a}")
        ax.plot(t, c[f"offset_true_{a}"], color=f"C{i}", ls="--", lw=1.0, label=f"truth {a}")
    ax.set_ylabel("CoM offset (m, torso frame)")
    ax.set_title("(c) payload CoM offset")
    ax.set_xlabel("time (s)")
    for ax in axes:
        if settled is not None:
            ax.axvline(settled, color="0.5", lw=0.8, ls=":")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, ncol=3)
    title = path + (f"  (settled at {settled:.2f} s)" if settled is not None else "  (did not settle)")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=120)
    except OSError as e:
        fail(f"{out}: {e.strerror}")


if __name__ == "__main__":
    main(sys.argv)
