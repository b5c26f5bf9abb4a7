#!/usr/bin/python3
"""Seeded fuzzing of the pinnpc CLI against its input/output contract (docs/testing.md).

usage: scripts/fuzz_cli.py --pinnpc build/pinnpc [--seed S] [--count N] [--jobs J] [--work DIR]
                           [--report FILE.json] [--keep]

Each case takes one shipped input -- a scenario, a robot map, a robot's MJCF, a datagen, train,
trials or reproduce config, a PINN model, a dataset, a QPS file -- shortened so that an
accepted run takes a fraction of a second, applies one to three seeded mutations (numbers
replaced by nan, inf, huge, negative or off-by-epsilon values; lines deleted, duplicated or
swapped; unknown keys, YAML aliases and cycles, a second document, complex keys, control bytes,
truncation; HDF5 datasets and attributes overwritten, deleted or the file's bytes flipped; an
output path equal to an input, empty, under a file or on /proc), runs the command that reads it
and checks the contract (docs/testing.md "Fuzzing"):

  - exit code 0, 1 or 2; never a signal, never a hang (60 s);
  - exit 2: one line "error: ..." naming a file or an option, last on stderr;
  - exit 1: an "error: ..." line;
  - exit 0: no NaN or infinity in any JSON or CSV output;
  - a failed command (1 or 2) leaves no output path behind;
  - no temporary name (NAME.tmpNNN) anywhere, no input changed.

The same seed gives the same cases. Exit code 0 iff no case broke the contract; the report
lists each violation with its case folder (kept with --keep or on a violation).
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMEOUT_S = 60
TMP_NAME = re.compile(r"\.tmp[0-9]+")
NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d+)?([eE][-+]?\d+)?(?![\w.])")
NASTY_NUMBERS = ["nan", ".nan", ".inf", "-.inf", "inf", "-1", "0", "1e308", "-1e308", "1e-320", "225.0001",
                 "99999999999", "-0", "0x10", "1_000", "3.", "abc", '""', "[1, 2]", "{a: 1}", "~", "true"]
NASTY_LINES = ["colour: red", "x: &a [*a]", "---\nduration: 5", "? [a, b]\n: 1", "~: 1", "y: &b {k: *b}",
               "\x1b[31mred: 1", "dup: 1\ndup: 2", "<<: *nowhere", "  - {time: 1.0, type: push}", "\t\tz: 1",
               "caf\xe9: 1", "seed: 1"]


def fail(msg):
    sys.stderr.write(f"error: {msg}\n")
    sys.exit(2)


# ---------------------------------------------------------------- the bases (shipped inputs)

def shorten_scenario(text):
    text = re.sub(r"^duration:.*$", "duration: 0.05", text, flags=re.MULTILINE)
    text = re.sub(r"^events:\n(  .*\n|\s*-.*\n)*", "", text, flags=re.MULTILINE)
    return text


def read(path):
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        return f.read()


def scenario_bases():
    names = ["stand-100kg.yaml", "trot-50kg.yaml", "acql-50kg.yaml", "opi-pinnpc-50kg.yaml", "l1-mpc-50kg.yaml",
             "identify-50kg.yaml", "cmpc-walk-30kg.yaml", "acql-50kg-rough.yaml", "opi-srb-50kg.yaml"]
    return [(n, shorten_scenario(read("configs/scenarios/" + n))) for n in names]


def datagen_base():
    t = read("configs/datagen/quick.yaml")
    t = re.sub(r"^instances:.*$", "instances: 1", t, flags=re.MULTILINE)
    t = re.sub(r"^duration:.*$", "duration: 0.3", t, flags=re.MULTILINE)
    t = t.replace("push_margin: 0.5", "push_margin: 0.1").replace("max_time: 3.0", "max_time: 0.5")
    return t


def train_base():
    t = read("configs/pinn/quick.yaml")
    return (t.replace("epochs: 300", "epochs: 1").replace("iterations: 40", "iterations: 1")
            .replace("round: 20", "round: 1"))


TRIALS_BASE = """robot: models/kirin/kirin.xml
trials: 1
seed: 1
controllers: [stand]
duration: 0.05
payload: {mass: [25, 100], com_offset_xy: [-0.05, 0.05]}
reference: {speed: [0.0, 0.3], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}
noise: true
estimator: kf
"""

QPS_BASE = """NAME          FUZZ
ROWS
 N  obj
 L  c1
 G  c2
 E  c3
COLUMNS
    x1        obj       1.0          c1        1.0
    x1        c2        1.0
    x2        obj       -2.0         c1        1.0
    x2        c3        1.0
RHS
    rhs       c1        4.0          c2        0.5
    rhs       c3        1.0
RANGES
    rng       c1        6.0
BOUNDS
 UP bnd       x1        3.0
 LO bnd       x2        -1.0
QUADOBJ
    x1        x1        2.0
    x1        x2        0.5
    x2        x2        1.0
ENDATA
"""


# ---------------------------------------------------------------- mutations

def mutate_text(text, rng):
    """One to three mutations of a text file (YAML, QPS, MJCF)."""
    for _ in range(rng.randint(1, 3)):
        lines = text.split("\n")
        op = rng.randrange(9)
        nums = list(NUMBER.finditer(text))
        if op <= 2 and nums:
            m = rng.choice(nums)
            text = text[:m.start()] + rng.choice(NASTY_NUMBERS) + text[m.end():]
        elif op == 3 and len(lines) > 1:
            del lines[rng.randrange(len(lines))]
            text = "\n".join(lines)
        elif op == 4:
            i = rng.randrange(len(lines))
            lines.insert(i, lines[i])
            text = "\n".join(lines)
        elif op == 5 and len(lines) > 2:
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
            text = "\n".join(lines)
        elif op == 6:
            lines.insert(rng.randrange(len(lines) + 1), rng.choice(NASTY_LINES))
            text = "\n".join(lines)
        elif op == 7:
            text = text[:rng.randrange(len(text) + 1)]
        else:  # a value replaced by another kind
            m = re.compile(r": ([^\n{}\[\],#]+)").search(text, rng.randrange(len(text) + 1))
            if m:
                text = text[:m.start(1)] + rng.choice(["[1, 2]", "{a: 1}", "''", "*x", "&y 3", "|\n  x"]) + text[m.end(1):]
    return text


def mutate_mjcf(text, rng):
    """Attribute values of the MJCF: numbers and names."""
    for _ in range(rng.randint(1, 2)):
        attrs = list(re.finditer(r'(\w+)="([^"]*)"', text))
        m = rng.choice(attrs)
        value = rng.choice(["0", "-1", "nan", "1e308", "0 0 0", "", "torso", "LF_HAA", "plane", "box", "0.1 0 0",
                            "1 2", m.group(2) + " 1"])
        text = text[:m.start(2)] + value + text[m.end(2):]
    return text


def mutate_h5(path, rng):
    """An HDF5 file (model or dataset) edited with h5py, or its bytes damaged."""
    import h5py
    import numpy as np
    op = rng.randrange(6)
    if op == 5:
        with open(path, "r+b") as f:
            size = os.path.getsize(path)
            if rng.random() < 0.5:
                f.truncate(rng.randrange(size))
            else:
                for _ in range(rng.randint(1, 16)):
                    f.seek(rng.randrange(size))
                    f.write(bytes([rng.randrange(256)]))
        return
    with h5py.File(path, "r+") as f:
        datasets, groups = [], [f]
        f.visititems(lambda n, o: (datasets if isinstance(o, h5py.Dataset) else groups).append(o))
        if op <= 1 and datasets:
            d = rng.choice(datasets)
            if d.dtype.kind == "f" and d.size:
                a = d[...]
                flat = a.reshape(-1)
                k = rng.randrange(flat.size)
                flat[k] = rng.choice([np.nan, np.inf, -np.inf, 1e308, -1e300, 0.0])
                if rng.random() < 0.3:
                    flat[:] = flat[k]
                d[...] = a
            elif d.size:
                a = d[...]
                a.reshape(-1)[rng.randrange(a.size)] = rng.choice([-1, 0, 2 ** 40, 7])
                d[...] = a
        elif op == 2 and datasets:
            del f[rng.choice(datasets).name]
        else:
            g = rng.choice(groups)
            names = list(g.attrs.keys())
            if not names:
                return
            name = rng.choice(names)
            if op == 3:
                del g.attrs[name]
            else:
                g.attrs[name] = rng.choice([np.nan, -1, 0, 7, 1e308, "other", np.array([1.0, 2.0])])


# ---------------------------------------------------------------- one case

class Case:
    """One command with its inputs (hashed), its outputs (checked) and its kind."""

    def __init__(self, index, kind, folder):
        self.index, self.kind, self.folder = index, kind, folder
        self.argv, self.inputs, self.outputs, self.mutated = [], [], [], []


def write(path, text):
    with open(path, "w", encoding="utf-8", errors="surrogateescape") as f:
        f.write(text)


def out_path(case, rng, default, inputs):
    """Usually a fresh path; sometimes one of the nasty ones."""
    r = rng.random()
    if r < 0.04 and inputs:
        return rng.choice(inputs)
    if r < 0.06:
        return ""
    if r < 0.08:
        return "/proc/fuzz-out"
    if r < 0.10:
        under = os.path.join(case.folder, "afile")
        write(under, "x\n")
        return os.path.join(under, "sub")
    return os.path.join(case.folder, default)


def make_case(index, seed, ctx):
    rng = random.Random(seed * 1000003 + index)
    folder = os.path.join(ctx["work"], f"case-{index:05d}")
    os.makedirs(folder)
    kinds = ["scenario"] * 30 + ["identify"] * 5 + ["robot_map"] * 8 + ["mjcf"] * 8 + ["datagen"] * 8 + \
            ["train"] * 3 + ["trials"] * 5 + ["reproduce"] * 4 + ["model"] * 10 + ["dataset"] * 9 + ["qps"] * 10
    kind = rng.choice(kinds)
    case = Case(index, kind, folder)
    p = ctx["pinnpc"]
    if kind in ("scenario", "identify"):
        name, text = rng.choice(ctx["scenarios"])
        f = os.path.join(folder, name)
        write(f, mutate_text(text, rng))
        case.inputs = [f]
        out = out_path(case, rng, "out", case.inputs)
        case.argv = [p, "sim" if kind == "scenario" else "identify", "--scenario", f, "--out", out]
        case.outputs = [out]
    elif kind in ("robot_map", "mjcf"):
        robot = rng.choice(["revolute", "kirin-light", "kirin"])
        xml = read(f"models/{robot}/{robot}.xml")
        mxml = os.path.join(folder, f"{robot}.xml")
        write(mxml, mutate_mjcf(xml, rng) if kind == "mjcf" else xml)
        map_src = os.path.join(ROOT, f"models/{robot}/{robot}.robot.yaml")
        map_text = read(f"models/{robot}/{robot}.robot.yaml") if os.path.exists(map_src) else "payload_mass_max: 100\n"
        mmap = os.path.join(folder, f"{robot}.robot.yaml")
        write(mmap, mutate_text(map_text, rng) if kind == "robot_map" else map_text)
        f = os.path.join(folder, "scenario.yaml")
        ctrl = rng.choice(["stand", "acql", "cmpc", "l1-mpc", "{name: opi-pinnpc, predictor: srb-rk4}"])
        write(f, f"robot: {mxml}\ncontroller: {ctrl}\nduration: 0.05\npayload: {{mass: 5.0}}\n")
        case.inputs = [f, mxml, mmap]
        out = os.path.join(folder, "out")
        case.argv = [p, "sim", "--scenario", f, "--out", out]
        case.outputs = [out]
    elif kind == "datagen":
        f = os.path.join(folder, "datagen.yaml")
        write(f, mutate_text(ctx["datagen"], rng))
        case.inputs = [f]
        out = out_path(case, rng, "d.h5", case.inputs)
        metrics = os.path.join(folder, "d.metrics.json") if rng.random() < 0.8 else f
        case.argv = [p, "datagen", "--config", f, "--out", out, "--metrics", metrics, "--threads", "1", "--no-progress"]
        case.outputs = [out, metrics]
    elif kind == "train":
        f = os.path.join(folder, "train.yaml")
        write(f, mutate_text(ctx["train"], rng))
        case.inputs = [f, ctx["dataset"]]
        out = out_path(case, rng, "m.h5", case.inputs)
        case.argv = [p, "train", "--config", f, "--data", ctx["dataset"], "--out", out]
        case.outputs = [out]
    elif kind == "trials":
        f = os.path.join(folder, "trials.yaml")
        write(f, mutate_text(TRIALS_BASE, rng))
        case.inputs = [f]
        out = out_path(case, rng, "trials", case.inputs)
        case.argv = [p, "trials", "--config", f, "--out", out, "--jobs", "1", "--no-progress"]
        case.outputs = [out]
        case.campaign = True
    elif kind == "reproduce":
        f = os.path.join(folder, "campaign.yaml")
        write(f, mutate_text(read("configs/reproduce/quick.yaml"), rng))
        case.inputs = [f]
        out = out_path(case, rng, "repro", case.inputs)
        # A shard with no run in it: the campaign is parsed and checked, nothing is simulated.
        case.argv = [p, "reproduce", "--config", f, "--out", out, "--shard", "999/1000", "--no-progress"]
        case.outputs = [out]
        case.campaign = True
    elif kind == "model":
        m = os.path.join(folder, "model.h5")
        shutil.copy(ctx["model"], m)
        shutil.copy(ctx["model_data_only"], os.path.join(folder, "model.data-only.h5"))
        mutate_h5(m, rng)
        case.mutated = [m]
        if rng.random() < 0.5:
            f = os.path.join(folder, "scenario.yaml")
            write(f, f"robot: models/kirin/kirin.xml\ncontroller: {{name: opi-pinnpc, model: {m}}}\nduration: 0.05\n"
                     "payload: {mass: 50.0}\n")
            out = os.path.join(folder, "out")
            case.argv = [p, "sim", "--scenario", f, "--out", out]
            case.inputs = [f, m]
        else:
            out = os.path.join(folder, "eval")
            case.argv = [p, "eval-model", "--model", m, "--data", ctx["dataset"], "--out", out, "--stride", "20"]
            case.inputs = [m, ctx["dataset"]]
        case.outputs = [out]
    elif kind == "dataset":
        d = os.path.join(folder, "data.h5")
        shutil.copy(ctx["dataset"], d)
        mutate_h5(d, rng)
        case.mutated = [d]
        case.inputs = [d]
        verb = rng.randrange(3)
        if verb == 0:
            out = os.path.join(folder, "check")
            case.argv = [p, "data", "check", d, "--out", out]
        elif verb == 1:
            out = os.path.join(folder, "eval")
            case.argv = [p, "eval-model", "--model", ctx["model"], "--data", d, "--out", out, "--stride", "20"]
        else:
            out = os.path.join(folder, "merged.h5")
            case.argv = [p, "data", "merge", d, "--out", out]
        case.outputs = [out]
    else:  # qps
        f = os.path.join(folder, "p.qps")
        write(f, mutate_text(QPS_BASE, rng))
        case.inputs = [f]
        out = out_path(case, rng, "qp", case.inputs)
        case.argv = [p, "qp", "solve", f, "--out", out]
        case.outputs = [out]
    return case


# ---------------------------------------------------------------- the contract

def digest(path):
    if not os.path.isfile(path):
        return None
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def non_finite_in(path):
    """The first non-finite number of a JSON or CSV output, or None."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError:
        return None
    if path.endswith(".json"):
        def refuse(token):
            raise ValueError(token)
        try:
            json.loads(text, parse_constant=refuse)
        except ValueError as e:
            return f"{e} in {path}"
    elif path.endswith(".csv"):
        # NaN never; an infinity only where the format documents one (identification.csv's `e`:
        # inf until a window has passed, docs/ident.md).
        lines = text.splitlines()
        header = lines[0].split(",") if lines else []
        allowed = {"e"} if os.path.basename(path) == "identification.csv" else set()
        for row in lines[1:]:
            for name, cell in zip(header, row.split(",")):
                v = cell.strip().lower()
                if v in ("nan", "-nan", "+nan") or (v in ("inf", "-inf", "+inf", "infinity") and name not in allowed):
                    return f"{cell} ({name}) in {path}"
    return None


def outputs_of(path):
    if not path or not os.path.exists(path):
        return []
    if os.path.isfile(path):
        return [path]
    found = []
    for d, _, files in os.walk(path):
        found += [os.path.join(d, f) for f in files]
    return found


def run_case(case):
    before = {f: digest(f) for f in case.inputs if f not in case.mutated}
    before.update({f: digest(f) for f in case.mutated})
    existed = {o: os.path.exists(o) for o in case.outputs if o}
    t0 = time.monotonic()
    try:
        r = subprocess.run(case.argv, stdin=subprocess.DEVNULL, capture_output=True, timeout=TIMEOUT_S, cwd=ROOT)
        rc, err = r.returncode, r.stderr.decode("utf-8", "replace")
    except subprocess.TimeoutExpired:
        rc, err = None, ""
    case.seconds = time.monotonic() - t0
    case.rc = rc
    problems = []
    lines = [l for l in err.splitlines() if l.strip()]
    errors = [l for l in lines if l.startswith("error: ")]
    if rc is None:
        problems.append(f"hang (over {TIMEOUT_S} s)")
    elif rc < 0:
        problems.append(f"ended by signal {-rc}")
    elif rc not in (0, 1, 2):
        problems.append(f"exit code {rc}")
    if rc == 2:
        if len(errors) != 1 or lines[-1] != errors[0]:
            problems.append(f"expected one 'error:' line last on stderr, got {lines[-3:]}")
        elif not (case.folder in errors[0] or "--" in errors[0] or "/proc" in errors[0] or
                  any(os.path.basename(i) in errors[0] for i in case.inputs)):
            problems.append(f"the error names no file or option: {errors[0]}")
    if rc == 1 and not errors:
        problems.append(f"exit 1 without an 'error:' line: {lines[-3:]}")
    if rc in (1, 2) and not getattr(case, "campaign", False) or rc == 2:
        for o in case.outputs:
            if o and not existed.get(o) and os.path.exists(o) and o not in case.inputs:
                problems.append(f"a failed command left {o}")
    if rc == 0:
        for o in case.outputs:
            for f in outputs_of(o):
                bad = non_finite_in(f)
                if bad:
                    problems.append("non-finite output: " + bad)
    for d, dirs, files in os.walk(case.folder):
        for n in dirs + files:
            if TMP_NAME.search(n):
                problems.append(f"a temporary name left: {os.path.join(d, n)}")
    if any(TMP_NAME.search(l) for l in errors):
        problems.append(f"a temporary name in the error: {errors}")
    for f, h in before.items():
        if digest(f) != h:
            problems.append(f"an input changed: {f}")
    case.problems = problems
    case.error = errors[-1] if errors else ""
    return case


# ---------------------------------------------------------------- main

def prepare(ctx):
    """The small dataset and model the data and model cases read (made once per work folder)."""
    p = ctx["pinnpc"]
    base = os.path.join(ctx["work"], "base")
    os.makedirs(base, exist_ok=True)
    dg = os.path.join(base, "datagen.yaml")
    write(dg, re.sub(r"^instances:.*$", "instances: 12", datagen_base(), flags=re.MULTILINE))
    ctx["dataset"] = os.path.join(base, "data.h5")
    tr = os.path.join(base, "train.yaml")
    write(tr, train_base())
    ctx["model"] = os.path.join(base, "model.h5")
    ctx["model_data_only"] = os.path.join(base, "model.data-only.h5")
    for argv in ([p, "datagen", "--config", dg, "--out", ctx["dataset"], "--no-progress"],
                 [p, "train", "--config", tr, "--data", ctx["dataset"], "--out", ctx["model"]]):
        r = subprocess.run(argv, capture_output=True, cwd=ROOT)
        if r.returncode != 0:
            fail(f"preparing the fuzz inputs: {' '.join(argv)}: {r.stderr.decode()[-300:]}")
    for f in os.listdir(base):  # read-only: a case that wrote into them would fail loudly
        os.chmod(os.path.join(base, f), 0o444)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pinnpc", required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=520)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--work", help="work folder (default: a fresh temporary one, removed unless --keep or a violation)")
    ap.add_argument("--report", help="JSON report of every case")
    ap.add_argument("--keep", action="store_true")
    a = ap.parse_args()
    if not os.access(a.pinnpc, os.X_OK):
        fail(f"{a.pinnpc}: --pinnpc: expected the pinnpc binary, got no executable")
    if a.count < 1 or a.jobs < 1:
        fail("--count, --jobs: expected integers >= 1")
    t0 = time.monotonic()
    work = a.work or tempfile.mkdtemp(prefix="pinnpc-fuzz-")
    os.makedirs(work, exist_ok=True)
    ctx = {"pinnpc": os.path.abspath(a.pinnpc), "work": work, "scenarios": scenario_bases(),
           "datagen": datagen_base(), "train": train_base()}
    prepare(ctx)
    cases = [make_case(i, a.seed, ctx) for i in range(a.count)]
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        done = list(pool.map(run_case, cases))
    wall = time.monotonic() - t0
    bad = [c for c in done if c.problems]
    by_kind, by_rc = {}, {}
    for c in done:
        by_kind[c.kind] = by_kind.get(c.kind, 0) + 1
        by_rc[str(c.rc)] = by_rc.get(str(c.rc), 0) + 1
    for c in bad:
        print(f"VIOLATION case {c.index} ({c.kind}): {'; '.join(c.problems)}\n  {' '.join(c.argv)}\n  {c.error}")
    print(f"fuzz_cli: seed {a.seed}: {len(done)} mutated inputs ({', '.join(f'{k} {v}' for k, v in sorted(by_kind.items()))}); "
          f"exit codes {dict(sorted(by_rc.items()))}; {len(bad)} contract violations; {wall:.0f} s on {a.jobs} jobs")
    if a.report:
        with open(a.report, "w") as f:
            json.dump({"seed": a.seed, "inputs": len(done), "violations": len(bad), "wall_time_s": wall,
                       "exit_codes": by_rc, "kinds": by_kind,
                       "cases": [{"index": c.index, "kind": c.kind, "argv": c.argv, "exit_code": c.rc,
                                  "error": c.error, "seconds": c.seconds, "problems": c.problems} for c in done]},
                      f, indent=1)
    if not bad and not a.keep and not a.work:
        shutil.rmtree(work, ignore_errors=True)
    elif bad:
        print(f"fuzz_cli: the cases are in {work}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
