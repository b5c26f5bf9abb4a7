#!/usr/bin/env python3
"""Tables of docs/robustness.md from `pinnpc trials` folders (their trials.csv).

  /usr/bin/python3 scripts/robustness_table.py [--ideal DIR_IDEAL] [--common] DIR [DIR ...]
  /usr/bin/python3 scripts/robustness_table.py --ideal DIR_IDEAL --summary DIR [DIR ...]   (one table)

For each folder: every controller's falls, median and p90 position / orientation RMSE over the
trials it did not fall in, and its degradation against the ideal folder (the same trials with
every factor off): the ratio of the medians over the trials where neither run fell. Prints
Markdown. The folders' configs must draw the same trials (the realism draws come after the
others, docs/robustness.md), which the script checks on the payload mass and heading columns.
"""
import argparse
import csv
import os
import re
import sys

LABELS = {
    "acql": "acql",
    "{name: cmpc, mass_model: identified}": "OPI + cMPC",
    "{name: opi-pinnpc, predictor: srb-rk4}": "opi-srb",
    "{name: opi-pinnpc, predictor: pinn}": "opi-pinnpc",
    "l1-mpc": "l1-mpc",
    "{name: cmpc, mass_model: nominal}": "cmpc (nominal)",
}


def canon(name):
    """The controller's NAME without a `friction:` option (its label then says the pyramid's μ)."""
    m = re.search(r", friction: ([0-9.]+)", name)
    return (name.replace(m.group(0), ""), m.group(1)) if m else (name, None)


def label(name):
    base, mu = canon(name)
    base = re.sub(r"^\{name: ([a-z0-9-]+)\}$", r"\1", base)  # {name: acql} is acql
    return LABELS.get(base, base) + (f" (pyramid μ {mu})" if mu else "")


def load(folder):
    path = os.path.join(folder, "trials.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: expected trial rows, got none")
    runs = {}
    for r in rows:
        runs[(r["controller"], int(r["trial"]))] = r
    return runs


def median(v):
    v = sorted(v)
    if not v:
        return float("nan")
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def p90(v):
    v = sorted(v)
    if not v:
        return float("nan")
    pos = 0.9 * (len(v) - 1)
    i = int(pos)
    return v[i] + (pos - i) * (v[i + 1] - v[i]) if i + 1 < len(v) else v[i]


def fell(r):
    return r["fell"] == "1"


def table(name, runs, ideal):
    names = sorted({k[0] for k in runs}, key=lambda c: (list(LABELS).index(canon(c)[0]) if canon(c)[0] in LABELS else 99, c))
    ctrls = names
    print(f"\n### {name}\n")
    print("| controller | trials | fell | position RMSE median / p90 (mm) | orientation RMSE median / p90 (mrad) "
          "| ratio to ideal, position / orientation (trials) |")
    print("|---|---|---|---|---|---|")
    for c in ctrls:
        mine = {t: r for (k, t), r in runs.items() if k == c}
        ok = [r for r in mine.values() if not fell(r)]
        pos = [1e3 * float(r["rmse_position_m"]) for r in ok]
        ori = [1e3 * float(r["rmse_orientation_rad"]) for r in ok]
        ratio = ""
        if ideal is not None:
            base = canon(c)[0]
            base = "acql" if base == "{name: acql}" else "l1-mpc" if base == "{name: l1-mpc}" else base
            paired = [(r, ideal[(base, t)]) for t, r in mine.items()
                      if (base, t) in ideal and not fell(r) and not fell(ideal[(base, t)])]
            for t, r in mine.items():
                i = ideal.get((base, t))
                if i is not None and (i["payload_mass_kg"] != r["payload_mass_kg"] or i["yaw_rad"] != r["yaw_rad"]):
                    sys.exit(f"{name}: trial {t} is not the ideal folder's trial {t} (another draw)")
            if paired:
                rp = median([float(a["rmse_position_m"]) for a, _ in paired]) / median([float(b["rmse_position_m"]) for _, b in paired])
                ro = median([float(a["rmse_orientation_rad"]) for a, _ in paired]) / median(
                    [float(b["rmse_orientation_rad"]) for _, b in paired])
                ratio = f"{rp:.2f} / {ro:.2f} ({len(paired)})"
        falls = sum(fell(r) for r in mine.values())
        print(f"| {label(c)} | {len(mine)} | {falls} | {median(pos):.2f} / {p90(pos):.2f} | "
              f"{median(ori):.2f} / {p90(ori):.2f} | {ratio} |")


def common_table(name, runs, skip):
    """Medians over the trials that no controller (but those in `skip`) fell in: the same trials for all."""
    names = sorted({k[0] for k in runs}, key=lambda c: (list(LABELS).index(canon(c)[0]) if canon(c)[0] in LABELS else 99, c))
    kept = [c for c in names if LABELS.get(canon(c)[0], c) not in skip]
    trials = sorted({t for _, t in runs})
    common = [t for t in trials if all((c, t) in runs and not fell(runs[(c, t)]) for c in kept)]
    print(f"\n{name}: over the {len(common)} of {len(trials)} trials none of " + ", ".join(label(c) for c in kept) + " fell in\n")
    print("| controller | position RMSE median / p90 (mm) | orientation RMSE median / p90 (mrad) |")
    print("|---|---|---|")
    for c in kept:
        pos = [1e3 * float(runs[(c, t)]["rmse_position_m"]) for t in common]
        ori = [1e3 * float(runs[(c, t)]["rmse_orientation_rad"]) for t in common]
        print(f"| {label(c)} | {median(pos):.2f} / {p90(pos):.2f} | {median(ori):.2f} / {p90(ori):.2f} |")


def ratios(runs, ideal, c):
    """(position ratio, orientation ratio, paired trials, falls) of controller c against the ideal runs."""
    base = canon(c)[0]
    base = "acql" if base == "{name: acql}" else "l1-mpc" if base == "{name: l1-mpc}" else base
    mine = {t: r for (k, t), r in runs.items() if k == c}
    paired = [(r, ideal[(base, t)]) for t, r in mine.items() if (base, t) in ideal and not fell(r) and not fell(ideal[(base, t)])]
    falls = sum(fell(r) for r in mine.values())
    if not paired:
        return float("nan"), float("nan"), 0, falls
    rp = median([float(a["rmse_position_m"]) for a, _ in paired]) / median([float(b["rmse_position_m"]) for _, b in paired])
    ro = median([float(a["rmse_orientation_rad"]) for a, _ in paired]) / median([float(b["rmse_orientation_rad"]) for _, b in paired])
    return rp, ro, len(paired), falls


def summary_table(folders, ideal):
    """One row per folder (a factor), one column per controller: its ratios to the ideal, (falls)."""
    first = load(folders[0])
    names = sorted({canon(k[0])[0] for k in first}, key=lambda c: (list(LABELS).index(c) if c in LABELS else 99, c))
    print("| factor | " + " | ".join(LABELS.get(n, n) for n in names) + " |")
    print("|---|" + "---|" * len(names))
    for d in folders:
        runs = load(d)
        cells = []
        for n in names:
            c = next((k[0] for k in runs if canon(k[0])[0] == n or canon(k[0])[0] == "{name: " + n + "}"), None)
            if c is None:
                cells.append("")
                continue
            rp, ro, _, falls = ratios(runs, ideal, c)
            cells.append(f"{rp:.2f} / {ro:.2f}" + (f" ({falls} fell)" if falls else ""))
        print(f"| {os.path.basename(os.path.normpath(d))} | " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ideal", help="the ideal twin's trials folder (ratios divide by it)")
    ap.add_argument("--common", action="store_true",
                    help="also the medians over the trials no controller fell in (but cmpc (nominal), l1-mpc, acql)")
    ap.add_argument("--summary", action="store_true",
                    help="one table: a row per folder, each controller's position / orientation ratio to --ideal (falls)")
    ap.add_argument("folders", nargs="+")
    a = ap.parse_args()
    ideal = load(a.ideal) if a.ideal else None
    if a.summary:
        if ideal is None:
            sys.exit("--summary needs --ideal")
        summary_table(a.folders, ideal)
        return
    for d in a.folders:
        runs = load(d)
        table(os.path.basename(os.path.normpath(d)), runs, ideal)
        if a.common:
            common_table(os.path.basename(os.path.normpath(d)), runs, {"cmpc (nominal)", "l1-mpc", "acql"})


if __name__ == "__main__":
    main()
