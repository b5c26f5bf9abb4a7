#!/usr/bin/env python3
"""Keep gain multipliers where they were when Kirin's tuned defaults move (docs/tuning.md).

A robot map's `tuned_gains` (docs/robots.md) and a campaign controller's `gains:` are
multipliers of a controller's defaults. When a tuning round bakes new multipliers M into
src/control/tuned_defaults.cpp, every such multiplier g written before it would multiply the
new defaults; this rewrites g as g / M (key by key, a key absent from an entry written as 1 / M),
so that each robot and campaign line runs the gains it ran before the round.

    /usr/bin/python3 scripts/rebase_gains.py --summary OUT/summary.json [--variants V,...]
        [--dry-run] FILE...

--summary: scripts/tune.py's summary.json; each variant's best multipliers are the round's M
(step_weight is absolute and not a multiplier: not rebased). FILE: robot maps (*.robot.yaml,
the `tuned_gains:` section, one flow mapping per variant) and campaign files
(configs/reproduce/*.yaml: a controller line `{name: opi-pinnpc, predictor: pinn|srb-rk4, ...,
gains: {...}}` is opi-pinnpc | opi-srb). Each file is written to a temporary file and renamed;
--dry-run prints the changed lines instead.
"""
import argparse
import json
import math
import os
import re
import sys

ENTRY = re.compile(r"^(\s+)([A-Za-z0-9_.-]+): \{([^{}]*)\}\s*$")  # a tuned_gains line
GAINS = re.compile(r"gains: \{([^{}]*)\}")


def parse_flow(text):
    out = {}
    for kv in filter(None, (p.strip() for p in text.split(","))):
        k, v = kv.split(":", 1)
        out[k.strip()] = float(v)
    return out


def flow(gains):
    return ", ".join(f"{k}: {v:.16g}" for k, v in sorted(gains.items()) if not math.isclose(v, 1.0, rel_tol=1e-12))


def rebase(gains, m):
    g = dict(gains)
    for k, mk in m.items():
        if k == "step_weight" or math.isclose(mk, 1.0, rel_tol=1e-12):
            continue
        g[k] = g.get(k, 1.0) / mk
    return g


def campaign_variant(line):
    if "name: opi-pinnpc" not in line:
        return None
    return "opi-srb" if "predictor: srb-rk4" in line else "opi-pinnpc"


def rewrite(path, rounds, dry_run):
    with open(path) as fh:
        lines = fh.read().split("\n")
    in_map = path.endswith(".robot.yaml")
    section = None
    changed = []
    for i, line in enumerate(lines):
        if in_map:
            if re.match(r"^[A-Za-z_]+:", line):
                section = line.split(":", 1)[0]
                continue
            mt = ENTRY.match(line)
            if section != "tuned_gains" or not mt or mt.group(2) not in rounds:
                continue
            new = f"{mt.group(1)}{mt.group(2)}: {{{flow(rebase(parse_flow(mt.group(3)), rounds[mt.group(2)]))}}}"
        else:
            v = campaign_variant(line)
            mt = GAINS.search(line)
            if v not in rounds or not mt:
                continue
            new = line[:mt.start()] + f"gains: {{{flow(rebase(parse_flow(mt.group(1)), rounds[v]))}}}" + line[mt.end():]
        if new != line:
            changed.append((i + 1, line, new))
            lines[i] = new
    if dry_run:
        for n, old, new in changed:
            print(f"{path}:{n}:\n  - {old.strip()}\n  + {new.strip()}")
        return len(changed)
    if changed:
        with open(path + ".tmp", "w") as fh:
            fh.write("\n".join(lines))
        os.replace(path + ".tmp", path)
    print(f"{path}: {len(changed)} line(s) rebased")
    return len(changed)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--summary", required=True)
    ap.add_argument("--variants", default=None, help="default: every variant of the summary")
    ap.add_argument("--dry-run", action="store_true")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    try:
        with open(a.summary) as fh:
            summary = json.load(fh)
    except (OSError, ValueError) as e:
        sys.exit(f"error: --summary: {a.summary}: {e}")
    names = a.variants.split(",") if a.variants else list(summary)
    rounds = {}
    for v in names:
        if v not in summary or "best" not in summary[v]:
            sys.exit(f"error: {a.summary}: no variant '{v}' with a 'best' point")
        if summary[v].get("model"):
            continue  # a --model variant's multipliers are not baked defaults
        rounds[v] = summary[v]["best"]["params"]
    for f in a.files:
        if not os.path.isfile(f):
            sys.exit(f"error: {f}: no such file")
        rewrite(f, rounds, a.dry_run)
    return 0


if __name__ == "__main__":
    sys.exit(main())
