#!/usr/bin/env python3
"""The report of `pinnpc adopt` (docs/adopt.md): reads DIR/metrics.json and writes DIR/report.md,
DIR/report.html and DIR/figures/*.png — the robot's measured properties, the estimator's
calibration, the trotting payload bound, the dataset's labels, the tuning, every controller's
table on the evaluation cases (kf and the truth) and the acceptance checks, each said plainly.

Usage: /usr/bin/python3 scripts/adopt_report.py DIR [--command "pinnpc adopt ..."]"""
import argparse
import html
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NAMES = {"acql": "acql (the paper's baseline)", "cmpc": "cmpc (no payload)", "opi-cmpc": "OPI + cMPC",
         "opi-srb": "opi-srb (NMPC, rigid body)", "opi-pinnpc": "opi-pinnpc (NMPC, the robot's PINN)",
         "l1-mpc": "l1-mpc (L1 adaptive, no identification)"}


def fmt(v, digits=3):
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return f"{v:.{digits}g}"
    return str(v)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(fmt(c) if not isinstance(c, str) else c for c in r) + " |" for r in rows]
    return "\n".join(out)


def figure_rmse(m, path):
    means = m["summary"]["means"]
    names = list(means)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, key, unit, scale in ((axes[0], "rmse_position_m", "mm", 1e3), (axes[1], "rmse_orientation_rad", "mrad", 1e3)):
        x = range(len(names))
        ax.bar([i - 0.2 for i in x], [means[n]["kf"][key] * scale for n in names], 0.4, label="kf (default)")
        if all("ground_truth" in means[n] for n in names):
            ax.bar([i + 0.2 for i in x], [means[n]["ground_truth"][key] * scale for n in names], 0.4, label="ground truth")
        ax.set_xticks(list(x))
        ax.set_xticklabels(names, rotation=30, ha="right")
        ax.set_ylabel(f"mean {key.split('_')[1]} RMSE ({unit})")
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend()
    fig.suptitle(f"{len(m['evaluation']['cases'])} evaluation cases")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure_bound(m, path):
    runs = m["bound"]["runs"]
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ok = [r for r in runs if not r["fell"]]
    bad = [r for r in runs if r["fell"]]
    ax.plot([r["payload_kg"] for r in ok], [r["rmse_position_m"] * 1e3 for r in ok], "o-", label="trotted")
    if bad:
        ax.plot([r["payload_kg"] for r in bad], [0.0] * len(bad), "rx", ms=10, label="fell")
    ax.set_xlabel("payload (kg)")
    ax.set_ylabel("position RMSE (mm)")
    ax.set_title("trotting payload bound (OPI + cMPC, 0.3 m/s)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure_tuning(m, path):
    fig, ax = plt.subplots(figsize=(6, 3.4))
    for name, t in m["tuning"].items():
        best, hist = [], t["history"]
        for h in hist:
            best.append(min(best[-1], h["cost"]) if best else h["cost"])
        ax.plot(range(1, len(best) + 1), best, "o-", label=name)
    ax.set_xlabel("evaluation")
    ax.set_ylabel("best cost (mm + mrad; fall 200)")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def short(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return "[" + ", ".join(short(x) for x in v) + "]"
    if isinstance(v, dict):
        return ", ".join(f"{k} {short(x)}" for k, x in v.items())
    return fmt(v)


def figure_rows(d):
    """A stage's figures as rows; lists of records (the survey's stand runs) are left to its JSON."""
    return [[k, short(v)] for k, v in d.items() if not (isinstance(v, list) and v and isinstance(v[0], dict))]


def section_robot(m):
    r = m["robot"]
    lines = ["## The robot", "", table(["property", "value"], [
        ["MJCF", r["mjcf"]], ["map written", r["map"]], ["mass (kg)", r["mass_kg"]],
        ["standing height (m)", r["stand_height_m"]], ["knee", r["knee"]]])]
    if "map_files" in m and m["map_files"].get("backup"):
        lines += ["", f"The old map was kept as `{m['map_files']['backup']}`."]
    s = m.get("survey")
    if s:
        lines += ["", "### Measured (survey)", "", table(["figure", "value"], figure_rows(s))]
    c = m.get("calibration")
    if c:
        lines += ["", "### The estimator's calibration", "", table(["figure", "value"], figure_rows(c))]
    return lines


def section_bound_data(m):
    b = m["bound"]
    lines = ["## Trotting payload bound", "",
             f"OPI + cMPC trotting at 0.3 m/s with payloads up to {fmt(b['payload_cap_kg'])} kg (the standing bound): "
             f"it trots with up to **{fmt(b['payload_trot_max_kg'])} kg**.", ""]
    if not b["can_carry"]:
        lines += ["**The robot cannot carry a payload under its motor limits**: it trots with none and falls with the "
                  "smallest tried. Its cases run without a payload.", ""]
    lines += [table(["payload (kg)", "fell", "motors at their limit (% of stance samples)", "carried", "pos RMSE (mm)",
                     "ori RMSE (mrad)"],
                    [[r["payload_kg"], r["fell"], 100 * r.get("saturation_share", 0.0), r.get("carried", not r["fell"]),
                      r["rmse_position_m"] * 1e3, r["rmse_orientation_rad"] * 1e3] for r in b["runs"]]), "",
              "A payload is carried when the trot does not fall and the motors are at their limit in at most "
              f"{100 * b.get('saturation_share_max', 0.05):.0f} % of the stance samples.", "", "![bound](figures/bound.png)", ""]
    lab = m.get("labels")
    if lab:
        lines += ["## The dataset's payload labels", "",
                  f"{lab['instances']} instances, mean payload {fmt(lab['mean_payload_kg'])} kg: identified − true mean "
                  f"{fmt(lab['mean_error_kg'])} kg (bound {fmt(lab['mean_error_bound_kg'])}), max |error| "
                  f"{fmt(lab['max_abs_error_kg'])} kg, CoM offset error ≤ {fmt(lab['max_offset_error_m'] * 1e3)} mm.", ""]
    return lines


def section_pinn(m):
    tr = m.get("train")
    if not tr or "candidates" not in tr:
        return []
    rows = []
    for k, c in enumerate(tr["candidates"]):
        p = c.get("training", {}).get("pinn", {})
        rows.append([os.path.basename(c["model"]), "yes" if c["force_inputs"] else "no", p.get("best_epoch", "—"),
                     p.get("epochs_adam", "—"), c["tuning_cost"], "**chosen**" if k == tr["chosen"] else ""])
    return ["## The PINN: candidates chosen in closed loop", "",
            "opi-pinnpc at its fitted defaults on the tuning cases with each candidate (mean of pos mm + ori mrad; "
            "a fall costs 200); the lower is installed. The choice's extra runs come out of opi-pinnpc's tuning budget.", "",
            table(["model", "force inputs", "kept epoch", "Adam epochs", "tuning cost", ""], rows), ""]


def section_tuning(m):
    def budget(t):
        sb = t.get("search_budget", t["budget"])
        return str(t["budget"]) if sb == t["budget"] else f"{t['budget']} ({t['budget'] - sb} to the PINN's choice)"
    def earlier(t):
        # the search's second point when it was the earlier map's gains (docs/adopt.md "The map")
        prev = {k: v for k, v in t.get("previous_gains", {}).items() if abs(v - 1.0) > 1e-9}
        hist = t.get("history", [])
        if not prev or len(hist) < 2:
            return "—"
        second = hist[1]["params"]
        same = all(abs(second.get(k, 1.0) - prev.get(k, 1.0)) < 1e-9 for k in set(second) | set(prev))
        return hist[1]["cost"] if same else "—"
    rows = [[n, budget(t), t["default_cost"], earlier(t), t["best_cost"],
             ", ".join(f"{k} {fmt(v)}" for k, v in t["best"].items()) or "defaults"] for n, t in m["tuning"].items()]
    return ["## Tuning (the same budget for every controller)", "",
            "Each search starts at the robot's fitted defaults and, on a re-adoption, evaluates the controller's gains "
            "in the robot's earlier map next (—: none, or the same as the defaults); it walks from the better.", "",
            table(["controller", "budget", "cost, fitted defaults", "cost, earlier map's gains", "cost, tuned", "multipliers"],
                  rows), "",
            "![tuning](figures/tuning.png)", ""]


def section_evaluation(m):
    means = m["summary"]["means"]
    checks = m["summary"]["checks"]
    def pair(e):
        return f"{e['rmse_position_m'] * 1e3:.2f} / {e['rmse_orientation_rad'] * 1e3:.2f}" if e else "—"

    lines = ["## Evaluation", "", f"{len(m['evaluation']['cases'])} cases, disjoint from the tuning cases; "
             "mean over the cases, pos mm / ori mrad; motors: the mean share of stance samples at the effort limit"
             + (" (--quick: the default estimator only)" if m["quick"] else "") + ".", "",
             table(["controller", "kf: pos / ori", "kf falls", "motors (%)", "truth: pos / ori", "truth falls", "kf / truth (pos)"],
                   [[NAMES.get(n, n), pair(e["kf"]), e["kf"]["falls"], 100 * e["kf"].get("motor_saturation_share", 0.0),
                     pair(e.get("ground_truth")), e.get("ground_truth", {}).get("falls"),
                     checks["kf_over_ground_truth_position"].get(n)] for n, e in means.items()]),
             "", "![rmse](figures/rmse.png)", "", "### The targets (docs/adopt.md)", ""]
    worst = checks["kf_over_ground_truth_position_max"]
    seeds = checks.get("seeds")
    if seeds is None:
        t = [["no fall with kf", "0", str(checks["falls_kf"]), checks["falls_kf"] == 0],
             ["kf / truth position, worst controller", "≤ 1.3", fmt(worst), "not measured (--quick)" if worst is None else worst <= 1.3]]
        for base in ("opi-cmpc", "opi-srb"):
            r = checks[f"opi-pinnpc_over_{base}"]
            for key, label in (("rmse_position_m", "position"), ("rmse_orientation_rad", "orientation")):
                t.append([f"opi-pinnpc / {base}, {label}", "≤ 0.9", fmt(r[key]), r[key] <= 0.9])
        lines += [table(["target", "bound", "measured", "met"], t), ""]
    else:
        n = seeds["count"]
        lines += [f"Over {n} seeds (kf; the ratios of the means over the seeds, with the 95 % bootstrap interval "
                  "over seeds; a lead holds when the bootstrap and t intervals of the difference both exclude 0):", ""]
        t = [[f"no fall with kf, {n} seeds", "0", str(seeds["falls_kf"]), "", seeds["falls_kf"] == 0],
             ["kf / truth position, worst controller (seed 1)", "≤ 1.3", fmt(worst), "",
              "not measured (--quick)" if worst is None else worst <= 1.3]]
        for base in ("opi-cmpc", "opi-srb"):
            for q in ("position", "orientation"):
                r = seeds["ratios"][f"opi-pinnpc_over_{base}"][q]
                ci = r["ratio_ci95"]
                t.append([f"opi-pinnpc / {base}, {q}", "≤ 0.9", fmt(r["ratio"]),
                          f"[{fmt(ci[0])}, {fmt(ci[1])}] lead: {r['lead']}" if ci else "—",
                          r["ratio"] is not None and r["ratio"] <= 0.9])
        lines += [table(["target", "bound", "measured", "95 % interval", "met"], t), "",
                  f"Every ratio's interval below 0.9 as well: {checks.get('targets_met_at_95')}.", ""]
        st = m["evaluation"]["seeds"]["set"]["controllers"]
        def ci(e):
            if e["ci95"] is None:
                return f"{e['mean'] * 1e3:.2f}" if e["mean"] is not None else "—"
            return f"{e['mean'] * 1e3:.2f} [{e['ci95'][0] * 1e3:.2f}, {e['ci95'][1] * 1e3:.2f}]"
        lines += [table(["controller", f"kf pos (mm), mean of {n} seeds [95 %]", "kf ori (mrad) [95 %]", "falls",
                         "lost tracking (runs)"],
                        [[NAMES.get(k, k), ci(e["position"]), ci(e["orientation"]), e["falls"], e.get("lost_tracking", "—")]
                         for k, e in st.items()]), ""]
    lines += ["Per case (kf" + (", seed 1" if seeds else "") + "):", "", table(["case", "payload (kg)"] + list(means),
              [[c["name"], c["payload_kg"]] + [
                  ("FELL " if m["evaluation"]["controllers"][n]["kf"][i]["fell"] else "") +
                  f"{m['evaluation']['controllers'][n]['kf'][i]['rmse_position_m'] * 1e3:.2f} / "
                  f"{m['evaluation']['controllers'][n]['kf'][i]['rmse_orientation_rad'] * 1e3:.2f}" for n in means]
               for i, c in enumerate(m["evaluation"]["cases"])]), ""]
    return lines


def markdown_to_html(md, title):
    body, in_table = [], False
    for line in md.splitlines():
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if all(set(c) <= {"-"} for c in cells):
                continue
            if not in_table:
                body.append("<table>")
                in_table = True
                body.append("<tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in cells) + "</tr>")
            else:
                body.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in cells) + "</tr>")
            continue
        if in_table:
            body.append("</table>")
            in_table = False
        if line.startswith("!["):
            src = line[line.index("(") + 1:-1]
            body.append(f'<p><img src="{html.escape(src)}" style="max-width:100%"></p>')
        elif line.startswith("#"):
            level = len(line) - len(line.lstrip("#"))
            body.append(f"<h{level}>{html.escape(line[level:].strip())}</h{level}>")
        elif line.strip():
            body.append(f"<p>{html.escape(line)}</p>")
    if in_table:
        body.append("</table>")
    style = "body{font-family:sans-serif;max-width:1100px;margin:2em auto}table{border-collapse:collapse}" \
            "td,th{border:1px solid #ccc;padding:2px 6px;font-size:13px}"
    return f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>" \
           f"<style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"


def write_atomic(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--command", default="")
    a = ap.parse_args()
    with open(os.path.join(a.dir, "metrics.json")) as f:
        m = json.load(f)
    figs = os.path.join(a.dir, "figures")
    os.makedirs(figs, exist_ok=True)
    figure_rmse(m, os.path.join(figs, "rmse.png"))
    figure_bound(m, os.path.join(figs, "bound.png"))
    if m.get("tuning"):
        figure_tuning(m, os.path.join(figs, "tuning.png"))
    title = f"pinnpc adopt: {os.path.basename(m['robot']['mjcf'])}"
    lines = [f"# {title}", "", f"Command: `{a.command}`" if a.command else "",
             f"Wall time {m['wall_time_s'] / 60:.1f} min{' (--quick)' if m['quick'] else ''}; tuning budget {m['budget']}.", ""]
    lines += section_robot(m) + [""] + section_bound_data(m)
    if m.get("tuning"):
        lines += section_pinn(m) + section_tuning(m)
    lines += section_evaluation(m)
    if os.path.exists(os.path.join(a.dir, "video", "opi-pinnpc.mp4")):
        lines += ["## Video", "", "opi-pinnpc on the fourth evaluation case: [video/opi-pinnpc.mp4](video/opi-pinnpc.mp4)", ""]
    md = "\n".join(lines) + "\n"
    write_atomic(os.path.join(a.dir, "report.md"), md)
    page = markdown_to_html(md, title)
    if os.path.exists(os.path.join(a.dir, "video", "opi-pinnpc.mp4")):
        page = page.replace("</body>", '<video controls width="720" src="video/opi-pinnpc.mp4"></video>\n</body>')
    write_atomic(os.path.join(a.dir, "report.html"), page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
