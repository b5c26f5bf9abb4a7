#!/usr/bin/python3
"""Figures of the PINN: training loss curves, and the prediction errors of eval-model.

usage: scripts/plot_losses.py M.losses.csv [OUT.png]
       scripts/plot_losses.py --eval DIR [OUT.png]

The first form reads the loss curves `pinnpc train` writes beside a model (M.losses.csv,
docs/pinn.md) and draws, per network (pinn, nn_data_only), the normalized data, physics and
total losses of the training (solid) and validation (dashed) sets against the history row
(Adam epochs, then L-BFGS rounds; the switch is marked). Default OUT: M.losses.png.

The second form reads DIR/summary.csv and DIR/rollout_steps.csv of `pinnpc eval-model` and
draws the one-step and rollout RMSE of position, orientation and velocity per predictor
(bars) and the RMSE along the rollout (lines). Default OUT: DIR/errors.png.
Needs matplotlib (Debian: python3-matplotlib; run with /usr/bin/python3).
"""
import csv
import os
import sys


def fail(msg):
    print(f"error: {msg}", file=sys.stderr)
    sys.exit(2)


def read_csv(path, required):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: expected a header and rows, got none")
    missing = [c for c in required if c not in rows[0]]
    if missing:
        fail(f"{path}: expected columns {', '.join(missing)}, got {', '.join(rows[0].keys())}")
    return rows


def number(path, row, key):
    try:
        return float(row[key])
    except (TypeError, ValueError):
        fail(f"{path}: {key}: expected a number, got '{row[key]}'")


def plot_losses(path, out):
    cols = ["model", "epoch", "phase", "train_data", "train_physics", "train_total", "val_data",
            "val_physics", "val_total"]
    rows = read_csv(path, cols)
    models = []
    for r in rows:
        if r["model"] not in models:
            models.append(r["model"])
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(models), figsize=(6.5 * len(models), 4.2), squeeze=False)
    colors = {"data": "tab:blue", "physics": "tab:orange", "total": "tab:green"}
    for ax, name in zip(axes[0], models):
        sel = [r for r in rows if r["model"] == name]
        x = [number(path, r, "epoch") for r in sel]
        for part, color in colors.items():
            for split, style in (("train", "-"), ("val", "--")):
                y = [number(path, r, f"{split}_{part}") for r in sel]
                if all(v > 0 for v in y):
                    ax.semilogy(x, y, style, color=color, lw=1.2, label=f"{split} {part}")
        switch = [number(path, r, "epoch") for r in sel if number(path, r, "phase") == 1]
        if switch:
            ax.axvline(switch[0], color="0.5", lw=0.8, ls=":")
            ax.text(switch[0], ax.get_ylim()[1], " L-BFGS", va="top", fontsize=8, color="0.4")
        ax.set_title(name)
        ax.set_xlabel("epoch (Adam), then L-BFGS round")
        ax.set_ylabel("normalized loss")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot_losses: wrote {out}")


def plot_eval(directory, out):
    summary_path = os.path.join(directory, "summary.csv")
    steps_path = os.path.join(directory, "rollout_steps.csv")
    quantities = [("position_m", "position RMSE (m)"), ("orientation_rad", "orientation RMSE (rad)"),
                  ("velocity_mps", "velocity RMSE (m/s)")]
    summary = read_csv(summary_path, ["metric", "predictor"] + [q for q, _ in quantities])
    steps = read_csv(steps_path, ["step", "time_s", "predictor"] + [q for q, _ in quantities])
    predictors = []
    for r in summary:
        if r["predictor"] not in predictors:
            predictors.append(r["predictor"])
    metrics = []
    for r in summary:
        if r["metric"] not in metrics:
            metrics.append(r["metric"])
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 3, figsize=(14, 7.5))
    width = 0.8 / len(metrics)
    for j, (q, label) in enumerate(quantities):
        ax = axes[0][j]
        for m_i, metric in enumerate(metrics):
            vals = []
            for p in predictors:
                match = [r for r in summary if r["metric"] == metric and r["predictor"] == p]
                vals.append(number(summary_path, match[0], q) if match else 0.0)
            xs = [i + (m_i - (len(metrics) - 1) / 2) * width for i in range(len(predictors))]
            ax.bar(xs, vals, width, label=metric)
        ax.set_xticks(range(len(predictors)))
        ax.set_xticklabels(predictors, rotation=20, fontsize=8)
        ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.grid(True, axis="y", which="both", alpha=0.3)
        ax.legend(fontsize=8)
        ax = axes[1][j]
        for p in predictors:
            sel = [r for r in steps if r["predictor"] == p]
            ax.semilogy([number(steps_path, r, "time_s") for r in sel], [number(steps_path, r, q) for r in sel],
                        "o-", ms=3, lw=1.2, label=p)
        ax.set_xlabel("prediction horizon (s)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("eval-model: one-step and open-loop rollout errors on the test instances")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot_losses: wrote {out}")


def main(argv):
    if len(argv) >= 2 and argv[1] == "--eval":
        if len(argv) not in (3, 4):
            fail("usage: plot_losses.py --eval DIR [OUT.png]")
        plot_eval(argv[2], argv[3] if len(argv) == 4 else os.path.join(argv[2], "errors.png"))
        return
    if len(argv) not in (2, 3):
        fail("usage: plot_losses.py M.losses.csv [OUT.png] | plot_losses.py --eval DIR [OUT.png]")
    path = argv[1]
    out = argv[2] if len(argv) == 3 else (path[:-4] if path.endswith(".csv") else path) + ".png"
    plot_losses(path, out)


if __name__ == "__main__":
    main(sys.argv)
