#!/usr/bin/python3
"""The report of `pinnpc reproduce` (docs/reproduce.md): figures, report.md and report.html.

usage: scripts/reproduce_report.py DIR [--command TEXT]

Reads DIR/metrics.json (written by `pinnpc reproduce` once every run of the campaign is in
DIR/runs: the campaign, the runs' figures and the claims; docs/outputs.md), the runs' log.csv
and identification.csv, and the PINN model file it names, and writes, each file atomically:
  DIR/figures/pos_error_<M>kg.png, ori_error_<M>kg.png, error_norm_<M>kg.png (M: the headline
      case's payload), rmse_vs_payload.png, identification.png, losses.png — those the campaign's
      `figures` list;
  DIR/report.md (figures linked) and DIR/report.html (figures inline as base64 PNG, opens offline).
The ablation table is copied from docs/pinn.md ("Model options: the ablation"). --command is the
command line quoted in the report. Needs matplotlib (and h5py for `losses`): Debian's
python3-matplotlib and python3-h5py, run with /usr/bin/python3. Errors: one line on stderr,
exit code 2.
"""
import argparse
import base64
import html
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_rows import fail, read_rows  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PINN_DOC = os.path.join(HERE, "..", "docs", "pinn.md")


def write_atomic(path, data):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    os.replace(tmp, path)


def import_pyplot():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail(f"matplotlib: expected it installed (Debian: python3-matplotlib; run with /usr/bin/python3), got "
             f"ImportError: {e}")
    return plt


def save(plt, fig, path):
    tmp = f"{path}.tmp{os.getpid()}"
    fig.savefig(tmp, format="png", dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


# ---------------------------------------------------------------------------------------------
# inputs

def read_csv_columns(path, need):
    rows = read_rows(path)
    missing = [c for c in need if c not in rows[0]]
    if missing:
        fail(f"{path}: header: expected columns {', '.join(missing)}, got a header without them")
    idx = {c: rows[0].index(c) for c in need}
    cols = {c: [] for c in need}
    for n, row in enumerate(rows[1:], start=2):
        for c in need:
            try:
                cols[c].append(float(row[idx[c]]))
            except (ValueError, IndexError):
                fail(f"{path}: line {n}: {c}: expected a number, got '{row[idx[c]] if idx[c] < len(row) else ''}'")
    return cols


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


POS = [("x", "px"), ("y", "py"), ("z", "pz")]
ORI = [("yaw", "yaw"), ("pitch", "pitch"), ("roll", "roll")]


def tracked_errors(path):
    """Per-axis errors (m, rad) and their norms over the tracked phase, times from the trot start
    (empty lists for a run that fell before its trot started)."""
    keys = [k for _, k in POS + ORI]
    cols = read_csv_columns(path, ["t", "tracking"] + keys + ["ref_" + k for k in keys])
    rows = [i for i, on in enumerate(cols["tracking"]) if on > 0.5]  # none: the run fell before the trot
    t0 = cols["t"][rows[0]] if rows else 0.0
    out = {"t": [cols["t"][i] - t0 for i in rows]}
    for _, k in POS:
        out[k] = [cols[k][i] - cols["ref_" + k][i] for i in rows]
    for _, k in ORI:
        out[k] = [wrap(cols[k][i] - cols["ref_" + k][i]) for i in rows]
    out["pos_norm"] = [math.sqrt(sum(out[k][j] ** 2 for _, k in POS)) for j in range(len(rows))]
    out["ori_norm"] = [math.sqrt(sum(out[k][j] ** 2 for _, k in ORI)) for j in range(len(rows))]
    return out


class Report:
    """metrics.json and what the figures and tables need from it."""

    def __init__(self, out_dir):
        self.dir = out_dir
        path = os.path.join(out_dir, "metrics.json")
        try:
            with open(path) as f:
                self.m = json.load(f)
        except (OSError, ValueError) as e:
            fail(f"{path}: expected the metrics.json of `pinnpc reproduce`, got {e}")
        if not self.m.get("complete"):
            fail(f"{path}: complete: expected every run of the campaign (true), got {self.m.get('complete')}")
        self.c = self.m["campaign"]
        self.claims = self.m["claims"]
        self.labels = [k["label"] for k in self.c["controllers"]]
        self.cases = {k["name"]: k for k in self.c["cases"]}
        self.runs = {r["name"]: r for r in self.m["runs"]}
        self.method, self.baseline = self.c["method"], self.c["baseline"]
        self.seeds = self.c.get("seeds", 1)
        self._errors = {}
        self.losses = None  # the model's training figures, once the losses figure is drawn

    def run(self, label, case):
        return self.runs[f"{label}/{case}"]

    def errors(self, label, case):
        key = (label, case)
        if key not in self._errors:
            self._errors[key] = tracked_errors(os.path.join(self.dir, self.run(label, case)["dir"], "log.csv"))
        return self._errors[key]

    def color(self, label):
        return f"C{self.labels.index(label) % 10}"

    def mass_tag(self, case):
        return f"{self.cases[case]['mass_kg']:g}kg"

    def case_label(self, case):
        k = self.cases[case]
        off = k["com_offset_m"]
        text = f"{k['mass_kg']:g} kg"
        if any(abs(v) > 0 for v in off):
            text += f"\n({off[0]:+g}, {off[1]:+g}) m"
        return text


# ---------------------------------------------------------------------------------------------
# figures: each returns (file name, caption)

def style(r, label):
    bold = label in (r.method, r.baseline)
    return {"color": r.color(label), "lw": 1.4 if bold else 0.9, "alpha": 1.0 if bold else 0.8,
            "zorder": 3 if label == r.method else 2 if bold else 1}


def fig_axis_errors(plt, r, axes_spec, unit, scale, name, what, paper_fig):
    case = r.c["headline"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for ax, (axis, key) in zip(axes, axes_spec):
        for label in r.c["compare"]:
            e = r.errors(label, case)
            ax.plot(e["t"], [scale * v for v in e[key]], label=label, **style(r, label))
        ax.axhline(0.0, color="0.4", lw=0.6)
        ax.set_ylabel(f"{axis} error ({unit})")
        ax.grid(True, lw=0.3)
    axes[0].legend(fontsize=8, ncol=len(r.c["compare"]))
    axes[0].set_title(f"{what} tracking errors, {r.case_label(case).replace(chr(10), ' ')} (cf. the paper's {paper_fig})")
    axes[-1].set_xlabel("time since the start of the trot (s)")
    fig.tight_layout()
    file = f"{name}_{r.mass_tag(case)}.png"
    save(plt, fig, os.path.join(r.dir, "figures", file))
    return file, (f"{what} tracking errors ({', '.join(a for a, _ in axes_spec)}) of "
                  f"{' and '.join(r.c['compare'])} over the trot, case {case}; truth minus reference.")


def fig_error_norm(plt, r):
    case, band = r.c["headline"], r.c["convergence"]
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    spec = [("pos_norm", "position", "‖p − p_ref‖ (mm)", band["position_m"], "mm"),
            ("ori_norm", "orientation", "‖Θ − Θ_ref‖ (mrad)", band["orientation_rad"], "mrad")]
    for ax, (key, norm, ylabel, b, unit) in zip(axes, spec):
        for label in r.labels:
            e = r.errors(label, case)
            ax.semilogy(e["t"], [max(1e3 * v, 1e-3) for v in e[key]], label=label, **style(r, label))
            tc = r.run(label, case)["convergence_s"][norm]
            if tc is not None:
                ax.axvline(tc, color=r.color(label), lw=0.8, ls=":")
        ax.axhline(1e3 * b, color="k", lw=0.9, ls="--", label=f"band {1e3 * b:g} {unit}")
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", lw=0.3)
    axes[0].legend(fontsize=7, ncol=4)
    axes[0].set_title(f"Tracking error norms, {r.case_label(case).replace(chr(10), ' ')} (cf. the paper's Fig. 4); "
                      f"dotted: convergence")
    axes[-1].set_xlabel("time since the start of the trot (s)")
    fig.tight_layout()
    file = f"error_norm_{r.mass_tag(case)}.png"
    save(plt, fig, os.path.join(r.dir, "figures", file))
    return file, (f"Position and orientation error norms of every controller, case {case} (log scale); dashed: the "
                  f"convergence band, dotted: each controller's convergence time (docs/reproduce.md).")


def fig_rmse_bars(plt, r):
    cases = r.c["sets"]["paper"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    width = 0.8 / len(r.labels)
    for ax, (key, unit, title) in zip(axes, [("rmse_position_m", "mm", "position RMSE"),
                                             ("rmse_orientation_rad", "mrad", "orientation RMSE")]):
        for j, label in enumerate(r.labels):
            xs = [i + (j - (len(r.labels) - 1) / 2) * width for i in range(len(cases))]
            if r.seeds > 1:  # the mean over the seeds and its 95 % interval
                name = "position" if key == "rmse_position_m" else "orientation"
                e = [r.m["seeds"]["by_case"][c]["controllers"][label][name] for c in cases]
                vals = [1e3 * v["mean"] for v in e]
                err = [[1e3 * (v["mean"] - v["ci95"][0]) for v in e], [1e3 * (v["ci95"][1] - v["mean"]) for v in e]]
                bars = ax.bar(xs, vals, width, label=label, color=r.color(label), yerr=err, capsize=1.5,
                              error_kw={"lw": 0.6})
            else:
                vals = [1e3 * r.run(label, c)[key] for c in cases]
                bars = ax.bar(xs, vals, width, label=label, color=r.color(label))
            for b, c in zip(bars, cases):
                if r.run(label, c)["fell"]:
                    ax.annotate("fell", (b.get_x() + b.get_width() / 2, b.get_height()), ha="center", fontsize=6)
        ax.set_yscale("log")
        ax.set_xticks(range(len(cases)))
        ax.set_xticklabels([r.case_label(c) for c in cases], fontsize=8)
        ax.set_ylabel(f"{title} ({unit})")
        ax.grid(True, axis="y", which="both", lw=0.3)
        ax.set_title(f"{title} over the trot (cf. the paper's Fig. 5)")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save(plt, fig, os.path.join(r.dir, "figures", "rmse_vs_payload.png"))
    seeds = (f" Bars: the mean over {r.seeds} seeds, whiskers its 95 % interval (Student t); \"fell\" marks "
             f"seed 1's falls." if r.seeds > 1 else "")
    return "rmse_vs_payload.png", ("Position and orientation RMSE over the trot for every payload of the paper set "
                                   "and every controller (log scale)." + seeds)


def fig_identification(plt, r):
    case = r.c["identification_case"]
    path = os.path.join(r.dir, "runs", "identify", case, "identification.csv")
    need = ["t", "mass_est", "mass_true", "settled"] + [f"p_{w}_{a}" for w in ("est", "true") for a in "xyz"] + \
           [f"offset_{w}_{a}" for w in ("est", "true") for a in "xy"]
    c = read_csv_columns(path, need)
    settled = next((t for t, s in zip(c["t"], c["settled"]) if s > 0.5), None)
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    axes[0].plot(c["t"], c["mass_est"], color="C0", label="estimate m̂_p")
    axes[0].plot(c["t"], c["mass_true"], color="k", ls="--", lw=1.0, label="truth m_p")
    axes[0].set_ylabel("payload mass (kg)")
    for i, a in enumerate("xyz"):
        axes[1].plot(c["t"], c[f"p_est_{a}"], color=f"C{i}", label=f"p̂_{a} + Ψ_{a}")
        axes[1].plot(c["t"], c[f"p_true_{a}"], color=f"C{i}", ls="--", lw=1.0, label=f"p_{a} (truth)")
    axes[1].set_ylabel("p = I⁻¹ (r_p × m_p g) (rad/s²)")
    for i, a in enumerate("xy"):
        axes[2].plot(c["t"], [1e3 * v for v in c[f"offset_est_{a}"]], color=f"C{i}", label=f"estimate {a}")
        axes[2].plot(c["t"], [1e3 * v for v in c[f"offset_true_{a}"]], color=f"C{i}", ls="--", lw=1.0,
                     label=f"truth {a}")
    axes[2].set_ylabel("CoM offset r_p (mm, torso)")
    axes[2].set_xlabel("time (s), standing identification phase")
    for ax in axes:
        if settled is not None:
            ax.axvline(settled, color="0.5", lw=0.8, ls=":")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, ncol=3)
    axes[0].set_title(f"Online payload identification, case {case} (dotted: settled)")
    fig.tight_layout()
    save(plt, fig, os.path.join(r.dir, "figures", "identification.png"))
    return "identification.png", (f"The OPI phase of case {case} (`pinnpc identify`): m̂_p, the estimate p̂ + Ψ of p "
                                  f"(docs/ident.md) and the CoM offset it implies, against the truth; dotted: the "
                                  f"estimate settled (residual moment error below its threshold).")


def read_history(model):
    try:
        import h5py
    except ImportError as e:
        fail(f"h5py: expected it installed (Debian: python3-h5py; run with /usr/bin/python3), got ImportError: {e}")
    try:
        with h5py.File(model, "r") as f:
            g = f["training"]
            cols = g.attrs["history_columns"]
            cols = (cols.decode() if isinstance(cols, bytes) else str(cols)).split(",")
            info = {"history": g["history"][()], "columns": cols,
                    "physics_weight": float(g.attrs.get("physics_weight", float("nan"))),
                    "best": int(g.attrs.get("best_epoch", -1))}
            for key in ("loss_train_total", "loss_val_total", "loss_train_data", "loss_val_data"):
                info[key] = float(g.attrs.get(key, float("nan")))
    except (OSError, KeyError) as e:
        fail(f"{model}: training/history: expected the training history of a `pinnpc train` model, got {e}")
    return info


def fig_losses(plt, r):
    model = r.c["model"]["file"]
    info = read_history(model)
    hist, col = info["history"], {name: i for i, name in enumerate(info["columns"])}
    weight = info["physics_weight"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    x = list(range(len(hist)))
    for part, color, lw in (("total", "C2", 3.0), ("data", "C0", 1.2), ("physics", "C1", 1.2)):
        for split, ls in (("train", "-"), ("val", "--")):
            name = f"{split}_{part}"
            if name in col and all(v > 0 for v in hist[:, col[name]]):
                ax.semilogy(x, hist[:, col[name]], ls, color=color, lw=lw, alpha=0.45 if part == "total" else 1.0,
                            label=name.replace("_", " "))
    if "phase" in col:
        switch = next((i for i, p in enumerate(hist[:, col["phase"]]) if p == 1), None)
        if switch is not None:
            ax.axvline(switch, color="0.5", lw=0.8, ls=":")
            ax.text(switch, ax.get_ylim()[1], " L-BFGS", va="top", fontsize=8, color="0.4")
    if 0 <= info["best"] < len(hist):
        ax.axvline(info["best"], color="C3", lw=0.8, ls=":", label="weights kept")
    ax.axhline(1e-4, color="k", lw=0.8, ls="-.", label="the paper's final total loss, 1e-4")
    ax.set_xlabel("history row (Adam epochs, then L-BFGS rounds)")
    ax.set_ylabel("normalized loss")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7, ncol=3)
    ax.set_title(f"Training losses of {os.path.basename(model)} (physics weight λ = {weight:g})")
    fig.tight_layout()
    save(plt, fig, os.path.join(r.dir, "figures", "losses.png"))
    r.losses = info
    note = " With λ = 0 the physics loss is monitored, not minimized; total = data." if weight == 0 else ""
    return "losses.png", (f"The training and validation losses of the PINN the runs used ({model}, from its "
                          f"training/history; normalized states).{note}")


def draw_figures(r):
    plt = import_pyplot()
    os.makedirs(os.path.join(r.dir, "figures"), exist_ok=True)
    drawers = {
        "pos_error": lambda: fig_axis_errors(plt, r, POS, "mm", 1e3, "pos_error", "Position", "Fig. 3(a)"),
        "ori_error": lambda: fig_axis_errors(plt, r, ORI, "mrad", 1e3, "ori_error", "Orientation", "Fig. 3(b)"),
        "error_norm": lambda: fig_error_norm(plt, r),
        "rmse_vs_payload": lambda: fig_rmse_bars(plt, r),
        "identification": lambda: fig_identification(plt, r),
        "losses": lambda: fig_losses(plt, r),
    }
    return {name: drawers[name]() for name in r.c["figures"]}


# ---------------------------------------------------------------------------------------------
# the document: a list of blocks, rendered to Markdown and to HTML

def mm(v):
    return "—" if v is None else f"{1e3 * v:.2f}"


def pct(v):
    return "—" if v is None else f"{v:.0f} %"


def secs(v):
    return "not within the band" if v is None else f"{v:.2f} s"


def runs_ref(labels, cases):
    def group(items):
        return items[0] if len(items) == 1 else "{" + ",".join(items) + "}"
    return f"`runs/{group(labels)}/{group(cases)}`"


def verdict(ok, detail=""):
    return ("yes" if ok else "**no**") + (f" ({detail})" if detail else "")


def claim_rows(r):
    cl, m, b = r.claims, r.method, r.baseline
    paper, head = r.c["sets"]["paper"], r.c["headline"]
    gain = cl[f"rmse_gain_vs_{b}_pct"]
    by_case = cl[f"rmse_gain_vs_{b}_pct_by_case"]
    masses = ", ".join(f"{r.cases[c]['mass_kg']:g} kg: {pct(by_case[c]['position'])} / {pct(by_case[c]['orientation'])}"
                       for c in paper)
    rows = []
    for key, word in (("position", "position"), ("orientation", "orientation")):
        g = gain[key]
        detail = "" if g is None else ("larger gain" if g >= 35 else "smaller gain")
        rows.append([f"{m} tracks {word} about 35 % more precisely than {b} over 25–100 kg (abstract, Fig. 5)",
                     "≈ 35 %", f"{pct(g)} (mean of the per-payload gains; position / orientation per payload: {masses})",
                     verdict(g is not None and g > 0, detail), runs_ref([m, b], paper)])
    ax = cl["axes_better_than_baseline"]
    hm, hb = r.run(m, head), r.run(b, head)
    axes = "; ".join(f"{n} {1e3 * hm[k][i]:.2f} vs {1e3 * hb[k][i]:.2f}" for k, names in
                     (("rmse_xyz_m", "xyz"), ("rmse_rpy_rad", ("roll", "pitch", "yaw"))) for i, n in enumerate(names))
    rows.append([f"{m} is more accurate than {b} in each dimension of position and orientation at {head} (Fig. 3)",
                 "6 of 6 axes", f"{ax['position']} of 3 position and {ax['orientation']} of 3 orientation axes "
                 f"(RMSE mm / mrad: {axes})", verdict(ax["position"] + ax["orientation"] == 6),
                 runs_ref([m, b], [head])])
    tm, tb = cl["convergence_time_s"][m], cl["convergence_time_s"][b]
    faster = tm is not None and (tb is None or tm < tb)
    band = r.c["convergence"]
    rows.append([f"{m} converges faster than {b} (Fig. 4)", "faster",
                 f"{secs(tm)} vs {secs(tb)} after the trot starts (band {1e3 * band['position_m']:g} mm and "
                 f"{1e3 * band['orientation_rad']:g} mrad, window {band['window_s']:g} s)", verdict(faster),
                 runs_ref([m, b], [head])])
    rows += claim_rows_model(r, paper)
    return rows


def claim_rows_model(r, paper):
    cl, m = r.claims, r.method
    lost = cl.get("lost_tracking", {}).get(m, 0)  # absent in campaigns summarized before session 23
    rows = []
    pos = [r.run(m, c)["rmse_position_m"] for c in paper]
    ori = [r.run(m, c)["rmse_orientation_rad"] for c in paper]
    rows.append([f"{m} keeps its accuracy across the payloads (25–100 kg)", "adaptive across 25–100 kg",
                 f"position RMSE {mm(min(pos))}–{mm(max(pos))} mm, orientation {mm(min(ori))}–{mm(max(ori))} mrad "
                 f"over {len(paper)} payloads; it fell in {cl['falls'][m]} of {len(r.cases)} cases"
                 + (f", lost tracking (upright, off its reference) in {lost}" if lost else ""),
                 verdict(cl["falls"][m] == 0 and not lost,
                         "no fall" if cl["falls"][m] == 0 and not lost else "it fell" if cl["falls"][m] else "it lost tracking"),
                 runs_ref([m], paper)])
    idn = cl.get("identification")
    if idn:
        ok = idn["mass_error_rel"] is not None and abs(idn["mass_error_rel"]) <= 0.02 and idn["offset_error_xy_m"] <= 0.01
        rows.append(["OPI identifies the payload mass and p = I⁻¹ (r_p × m_p g) (eqs. 14–17)", "converges to the truth",
                     f"m̂_p {idn['mass_est_kg']:.2f} kg (true {idn['mass_true_kg']:g}, error "
                     f"{100 * abs(idn['mass_error_rel']):.2f} %), CoM offset error {1e3 * idn['offset_error_xy_m']:.1f} mm, "
                     f"settled after {secs(idn['converged_s'])}", verdict(ok, "within 2 % and 1 cm"),
                     f"`runs/identify/{idn['case']}`"])
    if r.losses:
        l = r.losses
        rows.append(["The PINN's total loss (data + physics, identified payload inside) converges to 1e-4",
                     "1e-4", f"train {l['loss_train_total']:.2g}, validation {l['loss_val_total']:.2g} at the kept "
                     f"weights (normalized; physics weight λ = {l['physics_weight']:g})",
                     "not comparable (another normalization; see losses.png)", "`figures/losses.png`"])
    ms = cl["mpc_ms_median"].get(m)
    if ms is not None:
        rows.append([f"{m}'s NMPC runs in real time (no loss of computational efficiency)", "real time",
                     f"MPC update median {ms:.2f} ms (budget at 100 Hz: 10 ms; a shared machine)",
                     verdict(ms < 10.0), runs_ref([m], ["*"])])
    return rows


def ablation_blocks(r):
    try:
        with open(PINN_DOC) as f:
            lines = f.read().splitlines()
    except OSError as e:
        fail(f"{PINN_DOC}: {e.strerror}")
    start = next((i for i, l in enumerate(lines) if l.startswith("### Model options: the ablation")), None)
    head = None if start is None else next((i for i in range(start, len(lines)) if lines[i].startswith("| model |")), None)
    if head is None:
        fail(f"{PINN_DOC}: expected a Markdown table '| model | …' under '### Model options: the ablation', got none")
    table = []
    for line in lines[head:]:
        if not line.startswith("|"):
            break
        table.append([cell.strip() for cell in line.strip().strip("|").split("|")])
    note = ("Copied from docs/pinn.md (\"Model options: the ablation\": closed loop on the 16 standard cases, open "
            "loop on the paper dataset's test instances, at the tuned defaults and with the models of the session it "
            "names — its default row is the trot-only model, models/pinn/kirin-trot.h5). It was not measured by this "
            "campaign.")
    if r.c["model"]["retrained"]:
        t = r.claims["rmse_table"][r.method]
        note += (f" **This campaign retrained the model (--retrain): the stored table does not describe it.** The "
                 f"retrained model in closed loop here ({r.method}, trot table cases): {mm(t['position_m'])} mm / "
                 f"{mm(t['orientation_rad'])} mrad, fell in {t['fell']} of {len(r.c['sets']['trot_table'])} cases.")
    return [("h2", "The PINN ablation (stored)"), ("p", note), ("table", table[0], table[2:])]


def gain_blocks(r):
    """The method's gain over every other controller (the baseline's is the claim above)."""
    gains = r.claims["rmse_gain_of_method_pct"]
    rows = [[k, pct(gains[k]["position"]), pct(gains[k]["orientation"])] for k in r.labels if k in gains]
    text = (f"{r.method}'s RMSE gain over every controller: the mean over the paper set "
            f"({', '.join(r.c['sets']['paper'])}) of 100 (1 − RMSE_{r.method} / RMSE_other) per payload, as the "
            f"claim against {r.baseline} above.")
    return [("h3", f"{r.method} against every controller"), ("p", text),
            ("table", ["controller", "position gain", "orientation gain"], rows)]


def table_blocks(r):
    paper, table = r.c["sets"]["paper"], r.c["sets"]["trot_table"]
    rows = []
    for label in r.labels:
        cells = [f"{mm(r.run(label, c)['rmse_position_m'])} / {mm(r.run(label, c)['rmse_orientation_rad'])}"
                 + (" FELL" if r.run(label, c)["fell"] else "") for c in paper]
        p = r.claims["rmse_paper"][label]
        rows.append([label] + cells + [f"**{mm(p['position_m'])} / {mm(p['orientation_rad'])}**"])
    blocks = [("h2", "RMSE per payload (mm / mrad)"),
              ("table", ["controller"] + [r.case_label(c).replace("\n", " ") for c in paper] + ["mean"], rows)]
    rows = []
    for c in table:
        rows.append([c] + [f"{mm(r.run(k, c)['rmse_position_m'])} / {mm(r.run(k, c)['rmse_orientation_rad'])}"
                           + (" FELL" if r.run(k, c)["fell"] else "") for k in r.labels])
    means = r.claims["rmse_table"]
    rows.append(["**mean**"] + [f"**{mm(means[k]['position_m'])} / {mm(means[k]['orientation_rad'])}**"
                                + (f" ({means[k]['fell']} fell)" if means[k]["fell"] else "") for k in r.labels])
    blocks += [("h2", "Trot table (position mm / orientation mrad RMSE over the trot)"),
               ("p", f"{len(table)} cases × {len(r.labels)} controllers, every controller at its tuned defaults "
                     f"(docs/tuning.md); the same scenario for all but the controller line."),
               ("table", ["case"] + r.labels, rows)]
    return blocks


def compute_blocks(r):
    """Every controller's computation (claims.compute): MPC update, real-time factor, where a tick's time goes."""
    comp = r.claims.get("compute") or {}
    if not comp:
        return []

    def num(v, spec):
        return "—" if v is None else format(v, spec)

    rows = []
    for k in r.labels:
        c = comp.get(k)
        if not c:
            continue
        p = c["loop_profile_us"]
        sim = None if p["simulator_measure"] is None else p["simulator_measure"] + p["simulator_step"]
        rows.append([k, num(c["mpc_ms_median"], ".3f"), num(c["mpc_ms_p99"], ".3f"), num(c["realtime_factor"], ".1f"),
                     num(sim, ".1f"), num(p["estimator"], ".1f"),
                     num(None if c["mpc_ms_median"] is None else p["mpc"], ".1f"), num(p["controller_other"], ".1f"),
                     num(p["observer"], ".1f"), num(p["total"], ".1f")])
    text = ("Wall times of this campaign's runs (one core each; `--jobs` runs share the machine, so they are upper "
            "bounds of a quiet machine's): the median over each controller's runs of the run's MPC update median and "
            "p99, of its real-time factor (simulated / wall time of the loop), and of its loop profile, mean µs per "
            "1 kHz tick: the simulator (MuJoCo's two half-steps, sensors and noise), the state estimator, the MPC "
            "(its updates spread over the ticks), the rest of the controller (gait, legs, force QP, identification) "
            "and the observer: the fall check, logging and, in the video run, rendering (metrics.json "
            "`loop_profile_us`, docs/outputs.md).")
    return [("h2", "Computation per controller"), ("p", text),
            ("table", ["controller", "MPC median (ms)", "MPC p99 (ms)", "× real time", "simulator (µs/tick)",
                       "estimator", "MPC", "controller, rest", "logging", "tick total"], rows)]


def interval_cell(e, scale=1e3):
    """'1.23 [1.10, 1.36]' of a {mean, ci95} entry, in mm or mrad."""
    if e is None or e.get("mean") is None:
        return "—"
    if e.get("ci95") is None:
        return f"{scale * e['mean']:.2f}"
    return f"{scale * e['mean']:.2f} [{scale * e['ci95'][0]:.2f}, {scale * e['ci95'][1]:.2f}]"


def paired_cell(p):
    """The method's difference to another controller: Δ [bootstrap interval], ratio, lead."""
    if p["difference"] is None:
        return "—"
    b = p["difference_bootstrap_ci95"]
    lead = {"method": "**leads**", "other": "**trails**", "none": "no lead"}[p["lead"]]
    ci = f" [{1e3 * b[0]:+.2f}, {1e3 * b[1]:+.2f}]" if b else ""
    ratio = f", ×{p['ratio']:.3f}" if p["ratio"] is not None else ""
    return f"{1e3 * p['difference']:+.2f}{ci}{ratio}: {lead}"


def seed_blocks(r):
    """Means over the seeds with their intervals, and the method's paired differences (docs/reproduce.md "Seeds")."""
    st = r.m.get("seeds")
    if r.seeds < 2 or not st:
        return []
    n = r.seeds
    text = (f"Every controller ran every case with {n} seeds. Seed K runs the PINN trained with training seed K "
            f"(the same data and recipe; `{r.c['model']['file']}` is seed 1, its siblings `…-seedK.h5` the others) "
            f"and the scenario seed + K − 1 (sensor noise, identification), for every controller. Intervals: "
            f"{st['intervals']}. The claims above are seed 1's runs. The cases are a fixed design: an interval says "
            f"how far other seeds would move a figure on these cases.")
    blocks = [("h2", f"Over {n} seeds: means, 95 % intervals, and which leads hold"), ("p", text)]
    for set_name, title in (("trot_table", "trot table cases"), ("paper", "paper set")):
        s = st["sets"][set_name]
        rows = [[k, interval_cell(s["controllers"][k]["position"]), interval_cell(s["controllers"][k]["orientation"]),
                 f"{s['controllers'][k]['falls']} of {n * len(s['cases'])}",
                 f"{s['controllers'][k].get('lost_tracking', '—')} of {n * len(s['cases'])}"] for k in r.labels]
        blocks += [("h3", f"Mean RMSE over the {title} ({len(s['cases'])} cases), mean over seeds [95 % interval]"),
                   ("table", ["controller", "position (mm)", "orientation (mrad)", "falls (runs)",
                              "lost tracking (runs)"], rows)]
        rows = [[k, paired_cell(s["method_vs"][k]["position"]), paired_cell(s["method_vs"][k]["orientation"])]
                for k in r.labels if k in s["method_vs"]]
        blocks += [("p", f"{r.method} − other on the {title}: mean paired difference (mm, mrad) [95 % bootstrap "
                         f"interval over seeds], the ratio of the means; a lead is claimed only where the bootstrap "
                         f"and the t-interval of the seeds' differences both exclude zero."),
                   ("table", ["other controller", "position", "orientation"], rows)]
    others = [k for k in r.labels if k != r.method]
    rows = []
    for c in r.c["sets"]["trot_table"]:
        s = st["by_case"][c]["method_vs"]
        short = {"method": "✓", "other": "✗", "none": "·"}
        rows.append([c] + [f"{1e3 * s[k]['position']['difference']:+.2f} {short[s[k]['position']['lead']]} / "
                           f"{1e3 * s[k]['orientation']['difference']:+.2f} {short[s[k]['orientation']['lead']]}"
                           if s[k]["position"]["difference"] is not None else "—" for k in others])
    blocks += [("h3", f"Per case: {r.method} − other (mm / mrad; ✓ lead holds, ✗ the other leads, · neither)"),
               ("table", ["case"] + others, rows)]
    return blocks


def convergence_blocks(r):
    band, cl = r.c["convergence"], r.claims
    head, paper = r.c["headline"], r.c["sets"]["paper"]
    text = (f"Convergence time: from the start of the trot until every {band['window_s']:g} s window of the error "
            f"norm has an RMS within the band — {1e3 * band['position_m']:g} mm for ‖p − p_ref‖, "
            f"{1e3 * band['orientation_rad']:g} mrad for ‖Θ − Θ_ref‖, the same for every controller; \"both\" is the "
            f"later of the two (docs/reproduce.md \"Convergence\"). A run that falls or ends outside the band has "
            f"none (—).")
    cases = paper if head in paper else [head] + paper  # "both" per case, the headline's among them
    rows = []
    for k in r.labels:
        n = cl["convergence_time_by_norm_s"][k]
        both = {c: cl["convergence_time_s_by_case"][k].get(c) for c in paper}
        both[head] = cl["convergence_time_s"][k]
        rows.append([k, fmt_s(n["position"]), fmt_s(n["orientation"])] + [fmt_s(both[c]) for c in cases])
    return [("h2", "Convergence (s after the start of the trot)"), ("p", text),
            ("table", ["controller", f"position, {head}", f"orientation, {head}"] + [f"both, {c}" for c in cases], rows)]


def fmt_s(v):
    return "—" if v is None else f"{v:.2f}"


def runs_blocks(r):
    rate = r.c["log_rate_hz"]
    rows = []
    for run in r.m["runs"]:
        if run["kind"] == "identify":
            i = run["identification"]
            rows.append([f"`{run['dir']}`", "identify", "", "", "", f"m̂_p {i['mass_est_kg']:.2f} kg", "", ""])
            continue
        c = run["convergence_s"]["both"]
        ms = run["mpc_ms_median"]
        sat = run.get("motor_saturation_share")
        rows.append([f"`{run['dir']}`", "sim", "yes" if run["fell"] else "no", mm(run["rmse_position_m"]),
                     mm(run["rmse_orientation_rad"]), fmt_s(c), "—" if ms is None else f"{ms:.2f}",
                     "—" if sat is None else f"{100.0 * sat:.1f}"])
    text = (f"Each run was made by `pinnpc sim --scenario RUN/scenario.yaml --out RUN --log-rate {rate:g}` "
            f"(the video run with `--video RUN/video.mp4`; the identification run by `pinnpc identify --scenario "
            f"RUN/scenario.yaml --out RUN`), RUN the folder below; rerunning that command reproduces its log.csv and "
            f"metrics.json (timing keys aside).")
    return [("h2", "Runs"), ("p", text),
            ("table", ["run", "kind", "fell", "pos RMSE (mm)", "ori RMSE (mrad)", "convergence (s)", "MPC median (ms)",
                       "motors at limit (% of stance)"], rows)]


def document(r, figures, command):
    c = r.c
    model = c["model"]
    blocks = [("h1", c["title"]),
              ("p", f"Made by `{command}` from the campaign `{c['config']}` ({len(r.m['runs'])} runs, "
                    f"{len(r.labels)} controllers × {len(r.cases)} cases). The PINN of {r.method}: `{model['file']}` "
                    f"({'retrained by --retrain' if model['retrained'] else 'the shipped default model'}). "
                    f"Method: **{r.method}**; baseline: **{r.baseline}**. The paper ran Gazebo and a real Kirin; "
                    f"these runs are MuJoCo simulations of a Kirin-like robot (docs/robot.md)."),
              ("h2", "The paper's claims and this campaign's measurement"),
              ("table", ["the paper claims", "paper", "this campaign", "holds here", "made by"], claim_rows(r))]
    blocks += gain_blocks(r)
    for name in c["figures"]:
        file, caption = figures[name]
        blocks += [("h3", file), ("img", f"figures/{file}", caption)]
    blocks += seed_blocks(r) + convergence_blocks(r) + table_blocks(r) + compute_blocks(r) + ablation_blocks(r)
    if c.get("video"):
        v = c["video"]
        blocks += [("h2", "Video"), ("video", v["file"], f"{v['controller']} on case {v['case']} (`runs/"
                                                         f"{v['controller']}/{v['case']}`), simulated time")]
    return blocks + runs_blocks(r)


def inline_md(text):
    return text.replace("\n", " ")


def to_markdown(blocks):
    out = []
    for b in blocks:
        kind = b[0]
        if kind in ("h1", "h2", "h3"):
            out.append("#" * int(kind[1]) + " " + b[1])
        elif kind == "p":
            out.append(b[1])
        elif kind == "table":
            out.append("| " + " | ".join(inline_md(h) for h in b[1]) + " |")
            out.append("|" + "---|" * len(b[1]))
            out += ["| " + " | ".join(inline_md(str(c)) for c in row) + " |" for row in b[2]]
        elif kind == "img":
            out.append(f"![{b[2]}]({b[1]})\n\n{b[2]}")
        elif kind == "video":
            out.append(f"[{b[1]}]({b[1]}): {b[2]}")
        out.append("")
    return "\n".join(out)


def inline_html(text):
    t = html.escape(str(text)).replace("\n", "<br>")
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    return re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", t)


CSS = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}"
       "table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #bbb;padding:3px 6px;"
       "vertical-align:top}th{background:#eee}img{max-width:100%}code{background:#f3f3f3}")


def to_html(blocks, out_dir):
    out = ["<!DOCTYPE html>", "<html><head><meta charset=\"utf-8\">",
           f"<title>{html.escape(blocks[0][1])}</title><style>{CSS}</style></head><body>"]
    for b in blocks:
        kind = b[0]
        if kind in ("h1", "h2", "h3"):
            out.append(f"<{kind}>{inline_html(b[1])}</{kind}>")
        elif kind == "p":
            out.append(f"<p>{inline_html(b[1])}</p>")
        elif kind == "table":
            out.append("<table><tr>" + "".join(f"<th>{inline_html(h)}</th>" for h in b[1]) + "</tr>")
            out += ["<tr>" + "".join(f"<td>{inline_html(c)}</td>" for c in row) + "</tr>" for row in b[2]]
            out.append("</table>")
        elif kind == "img":
            with open(os.path.join(out_dir, b[1]), "rb") as f:
                data = base64.b64encode(f.read()).decode()
            out.append(f"<figure><img alt=\"{html.escape(b[1])}\" src=\"data:image/png;base64,{data}\">"
                       f"<figcaption>{inline_html(b[2])}</figcaption></figure>")
        elif kind == "video":
            out.append(f"<p><video controls width=\"640\" src=\"{html.escape(b[1])}\"></video><br>"
                       f"<a href=\"{html.escape(b[1])}\">{html.escape(b[1])}</a>: {inline_html(b[2])}</p>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--command", default="pinnpc reproduce")
    a = ap.parse_args(argv[1:])
    r = Report(a.dir)
    figures = draw_figures(r)
    blocks = document(r, figures, a.command)
    write_atomic(os.path.join(a.dir, "report.md"), to_markdown(blocks))
    write_atomic(os.path.join(a.dir, "report.html"), to_html(blocks, a.dir))
    print(f"reproduce_report: wrote {a.dir}/report.md, {a.dir}/report.html and {len(figures)} figures")


if __name__ == "__main__":
    main(sys.argv)
