"""The closed-loop case sets and controller variants of the comparisons (docs/tuning.md), and the
table scripts' campaigns on `pinnpc reproduce` (docs/reproduce.md "Table campaigns"). Used by
scripts/tune.py, trot_table.py, gait_table.py, robot_table.py and ablation_table.py; its campaigns of
existing scenario files (rerun_campaign_text) by adopt_variant.py and criterion_study.py.
The variants are the controller registry's (`pinnpc controllers --json`, load_controllers); the
case sets are configs/cases/*.yaml (their one definition: `pinnpc reproduce` and `pinnpc adopt`
embed the same files; docs/reproduce.md "Case sets").

Case sets (payload unknown to every controller but the oracle `cmpc-true`):
  standard  the paper's: 25/50/75/100 kg × CoM offsets (0, 0), (0.05, 0), (0, −0.04),
            (−0.05, 0.03) m, 0.2 m/s along yaw 2.95 rad, no pushes            (16 cases)
  hard      speeds to 0.3 m/s, other headings, one or two 60–150 N pushes, 25–150 kg (10 cases)
  tuning    disjoint from both (other masses, offsets, speeds, headings, pushes)   (8 cases)
A table's runs are one campaign (campaign_text, run_campaign): every controller trots for the
table's time (10 s; the tuning cases 6 s) after its own latest trot start, and a case's pushes
fall at that start plus their time after it (the campaign's `trot_duration`; the start is the
binary's: OPI's max_time for a controller that identifies the payload, then 0.5 s standing)."""
import json
import os
import re
import subprocess
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load_case_set(name):
    """The case set configs/cases/NAME.yaml (the one definition the binary embeds too): a list of
    {name, mass, offset (x, y), speed, yaw, pushes [(s after the trot start, (Fx, Fy) N world, s)]}."""
    with open(os.path.join(ROOT, "configs", "cases", name + ".yaml")) as f:
        cases = yaml.safe_load(f)["cases"]
    return [{"name": c["name"], "mass": float(c["mass"]), "offset": (float(c["com_offset"][0]), float(c["com_offset"][1])),
             "speed": float(c["speed"]), "yaw": float(c["yaw"]),
             "pushes": [(float(p["after_trot_start"]), (float(p["force"][0]), float(p["force"][1])), float(p["duration"]))
                        for p in c.get("pushes", [])]}
            for c in cases]


STANDARD = load_case_set("standard")
HARD = load_case_set("hard")
TUNING = load_case_set("tuning")

SETS = {"standard": STANDARD, "hard": HARD, "tuning": TUNING}

# The shipped robots (docs/robots.md): MJCF, its PINN, mass (kg, payload excluded), standing
# height (m).
ROBOTS = {
    "kirin": ("models/kirin/kirin.xml", "models/pinn/kirin-default.h5", 50.0, 0.38),
    "kirin-light": ("models/kirin-light/kirin-light.xml", "models/kirin-light/kirin-light.pinn.h5", 50.0, 0.38),
    "revolute": ("models/revolute/revolute.xml", "models/revolute/revolute.pinn.h5", 12.453, 0.30),
}
# The trotting payload range of each robot as a multiple of its mass: Kirin's cases go to 150 kg
# (3x); the revolute robot's excited trots fell from 2x (docs/robots.md), its data go to 1.5x.
TROT_PAYLOAD_RATIO = {"kirin": 3.0, "kirin-light": 3.0, "revolute": 1.5}
# s: the speed ramp of the robots' cases other than Kirin's (a step to 0.3 m/s throws the light
# revolute robot under acql; Kirin's sets keep the paper's step).
ROBOT_RAMP_TIME = 0.5


def robot_cases(case_list, robot):
    """A case set scaled to another robot than Kirin (docs/robots.md): payload masses onto the
    robot's trotting payload range (× (r m) / 150 kg, r = TROT_PAYLOAD_RATIO: Kirin's 150 kg is 3x
    its mass), push forces × m / 50 kg, CoM offsets × h / 0.38 m; speeds, headings and times
    unchanged."""
    if robot == "kirin":
        return case_list
    _, _, mass, height = ROBOTS[robot]
    kp, km, kl = TROT_PAYLOAD_RATIO[robot] * mass / 150.0, mass / 50.0, height / 0.38
    return [dict(c, mass=round(c["mass"] * kp, 3), offset=(round(c["offset"][0] * kl, 4), round(c["offset"][1] * kl, 4)),
                 pushes=[(t, (round(f[0] * km, 2), round(f[1] * km, 2)), d) for (t, f, d) in c["pushes"]])
            for c in case_list]

# The controller variants, read from `pinnpc controllers --json` (the controller registry,
# src/experiments/scenario/controller_registry.hpp) by load_controllers(PINNPC), which every script calls
# with its --pinnpc before it uses them:
#   VARIANTS      variant → its scenario controller mapping without gains (flow YAML)
#   TUNED_PARAMS  variant → what the tuning searches: the gain multipliers its controller takes
#                 (src/control/gain_multipliers.hpp), and the proximal step weight (absolute,
#                 1/N²) where the controller takes `step_weight`
#   PINN_VARIANTS the variants that predict with a PINN (controller.model)
# Besides the registry's variants, VARIANTS has the composite's parts of every variant of the
# controller with a `composite:` option (ablation; docs/opi-pinnpc.md): the NMPC's forces alone
# (VARIANT-nmpc) and their wrench through the force QP (VARIANT-nmpc-qp); the registry's
# variants are the full composite (nmpc+pid+qp).
VARIANTS = {}
TUNED_PARAMS = {}
PINN_VARIANTS = set()
ABLATION_COMPOSITES = ("nmpc", "nmpc+qp")


def load_controllers(pinnpc):
    """Fills VARIANTS, TUNED_PARAMS and PINN_VARIANTS from `PINNPC controllers --json`."""
    try:
        out = subprocess.run([pinnpc, "controllers", "--json"], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        raise SystemExit(f"error: {pinnpc} controllers --json: {e}")
    j = json.loads(out)
    controllers = {c["name"]: c for c in j["controllers"]}
    VARIANTS.clear()
    TUNED_PARAMS.clear()
    PINN_VARIANTS.clear()
    for v in j["variants"]:
        options = {o["name"]: o for o in controllers[v["controller"]]["options"]}
        VARIANTS[v["name"]] = v["scenario"]
        TUNED_PARAMS[v["name"]] = v["gains"] + (["step_weight"] if "step_weight" in options else [])
        if v["uses_pinn"]:
            PINN_VARIANTS.add(v["name"])
        if "composite" in options:
            for composite in ABLATION_COMPOSITES:
                assert composite in options["composite"]["values"], (composite, options["composite"])
                name = v["name"] + "-" + composite.replace("+", "-")
                VARIANTS[name] = v["scenario"][:-1] + f", composite: {composite}}}"
                if v["uses_pinn"]:
                    PINN_VARIANTS.add(name)


NOISE_ON = {"joint_torque": 0.02, "joint_velocity": 0.02, "imu_gyro": 0.0055, "imu_acc": 0.04,
            "imu_orientation": 0.001}


def controller_text(variant, params=None, model=None):
    """The variant's scenario `controller:` value (flow YAML) with the PINN `model` (PINN variants
    only), the proximal `step_weight` and the `gains:` multipliers of `params`."""
    base = VARIANTS[variant]
    extra = []
    if model and variant in PINN_VARIANTS:
        extra.append(f"model: {model}")
    params = params or {}
    if "step_weight" in params:
        extra.append(f"step_weight: {params['step_weight']:.6g}")
    gains = {k: v for k, v in params.items() if k != "step_weight"}
    if gains:
        extra.append("gains: {" + ", ".join(f"{k}: {v:.6g}" for k, v in sorted(gains.items())) + "}")
    return base[:-1] + "".join(", " + e for e in extra) + "}"


TROT = "{type: trot, period: 0.4, duty: 0.5}"

# The estimator of the tables' runs unless a script is told another (--estimator): the
# simulator's base truth, with which every table in docs/ (tuning.md, opi-pinnpc.md, gaits.md,
# robots.md, …) was measured. The scenario default is the Kalman filter (`kf`, docs/estimator.md:
# within 1.03-1.20x of these tables' tracking on the standard cases); the tables were not rerun
# with it.
TABLE_ESTIMATOR = "ground_truth"


KIRIN = "models/kirin/kirin.xml"
TABLE_LOG_RATE_HZ = 10  # log.csv rows per second of the tables' runs


def reference_text(speed, yaw, robot=KIRIN, ramp_time=None):
    """A trot reference (flow YAML): Kirin at its 0.38 m, another robot at its own standing height
    (docs/robots.md); ramp_time: s, the speed's ramp at the trot start (None: a step)."""
    height = "height: 0.38, " if robot == KIRIN else ""
    ramp = f", ramp_time: {ramp_time}" if ramp_time is not None else ""
    return f"{{speed: {speed}, {height}pitch: -0.05, yaw: {yaw}{ramp}}}"


def case_text(case, robot=KIRIN, ramp_time=None, scenario=None):
    """A campaign case (flow YAML) of a case dict (load_case_set's keys): its payload, its reference
    (its speed and heading), its pushes after the trot start, and `scenario` (more scenario keys,
    flow YAML, e.g. "gait: {type: pace}")."""
    keys = [f"reference: {reference_text(case['speed'], case['yaw'], robot, ramp_time)}"] + ([scenario] if scenario else [])
    pushes = ", ".join(f"{{after_trot_start: {t}, force: [{f[0]}, {f[1]}], duration: {d}}}" for (t, f, d) in case["pushes"])
    return (f"{{name: {case['name']}, mass: {case['mass']}, com_offset: [{case['offset'][0]}, {case['offset'][1]}, 0.0], "
            f"scenario: {{{', '.join(keys)}}}" + (f", pushes: [{pushes}]" if pushes else "") + "}")


def campaign_text(title, controllers, cases, trot_s=10.0, noise=False, estimator=None, gait=TROT, robot=KIRIN,
                  ramp_time=None):
    """A table's campaign file (docs/reproduce.md "Table campaigns"): `controllers` [(label, controller
    value)], `cases` a case set's name (`cases: {set: NAME}`) or a list of case_text strings; every run
    trots trot_s after its own trot start, on `robot` with the trot reference (reference_text), `gait`,
    the estimator (None: TABLE_ESTIMATOR) and with noise=True docs/ident.md's sensor noise."""
    lines = [f"title: {json.dumps(title)}", "report: false", f"trot_duration: {trot_s}",
             f"log_rate_hz: {TABLE_LOG_RATE_HZ}", "controllers:"]
    lines += [f"  {label}: {value}" for label, value in controllers]
    lines += ["scenario:", f"  robot: {robot}", "  seed: 1", "  identification: {enabled: true, max_time: 3.0}",
              f"  reference: {reference_text(0.2, 2.95, robot, ramp_time)}", f"  gait: {gait}",
              f"  estimator: {estimator or TABLE_ESTIMATOR}"]
    if noise:
        lines.append("  noise: {" + ", ".join(f"{k}: {v}" for k, v in NOISE_ON.items()) + "}")
    if isinstance(cases, str):
        lines.append(f"cases: {{set: {cases}}}")
    else:
        lines += ["cases:"] + [f"  - {c}" for c in cases]
    return "# written by scripts/cases.py (campaign_text)\n" + "\n".join(lines) + "\n"


# log.csv rows per second of `pinnpc sim` (its --log-rate default): the rate of the runs that rerun
# scenario files (rerun_campaign_text), so their logs are those of `pinnpc sim` of the file.
SIM_LOG_RATE_HZ = 200
# A scalar written plain in the campaign (else as a JSON string): numbers, names, paths.
_PLAIN_SCALAR = re.compile(r"-?[A-Za-z0-9_./][A-Za-z0-9_.+/-]*\Z")


def _flow(value):
    """A scenario value read with yaml.BaseLoader (every scalar as written) as flow YAML."""
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_flow(k)}: {_flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    return value if _PLAIN_SCALAR.match(value) else json.dumps(value)


def _read_scenario(path):
    """A scenario file's keys, every scalar as written (a string; the binary parses them)."""
    try:
        with open(path) as f:
            s = yaml.load(f, Loader=yaml.BaseLoader)
    except OSError as e:
        raise SystemExit(f"error: {path}: {e.strerror}")
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise SystemExit(f"error: {path}: expected YAML, got a syntax error" + (f" at line {mark.line + 1}" if mark else ""))
    if not isinstance(s, dict):
        raise SystemExit(f"error: {path}: expected a mapping of scenario keys")
    for key in ("robot", "payload"):
        if key not in s:
            raise SystemExit(f"error: {path}: {key}: required key is missing (a campaign case needs it)")
    if not isinstance(s["payload"], dict):
        raise SystemExit(f"error: {path}: payload: expected a mapping {{mass, com_offset}}")
    return s


def _resolve_robot(robot, scenario_file):
    """The scenario's robot as an absolute path, found as the binary finds it: the working
    directory, then the scenario file's folder and its parents."""
    if os.path.isabs(robot) or os.path.exists(robot):
        return os.path.abspath(robot)
    d = os.path.dirname(os.path.abspath(scenario_file))
    while True:
        if os.path.exists(os.path.join(d, robot)):
            return os.path.join(d, robot)
        if os.path.dirname(d) == d:
            return robot  # not found: the binary names it
        d = os.path.dirname(d)


def rerun_campaign_text(title, controllers, scenarios, robot=None):
    """A campaign that runs existing scenario files again with other controllers (e.g. an
    adoption's runs): `controllers` [(label, controller value)], `scenarios` [(case name, scenario
    file)] of one robot. The shared `scenario` keys are the ones every file gives alike, each case is
    its file's payload with the keys that differ as its `scenario`, every file's `controller` is
    left out; no trot_duration: every run keeps its file's duration and event times, and logs at
    `pinnpc sim`'s rate. `robot`: every run on this MJCF instead (the files' robots are not
    compared). Run `pinnpc reproduce` of it: each run is `pinnpc sim` of its file with the controller
    (and `robot`) replaced."""
    files = [(name, path, _read_scenario(path)) for name, path in scenarios]
    if not files:
        raise SystemExit("error: rerun_campaign_text: expected at least one scenario file")
    first = _resolve_robot(files[0][2]["robot"], files[0][1])
    for _, path, s in files[1:] if robot is None else []:
        if _resolve_robot(s["robot"], path) != first:
            raise SystemExit(f"error: {path}: robot: expected {files[0][1]}'s robot {first} (one robot per campaign), "
                             f"got {s['robot']}")
    keys = [k for k in files[0][2] if k not in ("robot", "controller", "payload")]
    shared = [k for k in keys if all(k in s and s[k] == files[0][2][k] for _, _, s in files)]
    lines = [f"title: {json.dumps(title)}", "report: false", f"log_rate_hz: {SIM_LOG_RATE_HZ}", "controllers:"]
    lines += [f"  {label}: {value}" for label, value in controllers]
    lines += ["scenario:", f"  robot: {_flow(os.path.abspath(robot) if robot else first)}"]
    lines += [f"  {k}: {_flow(files[0][2][k])}" for k in shared]
    lines.append("cases:")
    for name, _, s in files:
        own = {k: v for k, v in s.items() if k not in ("robot", "controller", "payload") and k not in shared}
        case = {"name": name, **s["payload"]}
        lines.append("  - " + _flow(case)[:-1] + (f", scenario: {_flow(own)}" if own else "") + "}")
    return "# written by scripts/cases.py (rerun_campaign_text)\n" + "\n".join(lines) + "\n"


def run_metrics(run_dir, case_name):
    """The figures the tables compare, from a run's metrics.json (`pinnpc sim`'s, docs/outputs.md)."""
    with open(os.path.join(run_dir, "metrics.json")) as f:
        j = json.load(f)
    return {"case": case_name, "fell": j["fell"], "rmse_position_m": j["rmse_position_m"],
            "rmse_orientation_rad": j["rmse_orientation_rad"], "rmse_xyz_m": j["rmse_xyz_m"],
            "rmse_rpy_rad": j["rmse_rpy_rad"], "tracked_samples": j["tracked_samples"], "mpc_ms_median": (j.get("mpc_ms") or {}).get("median"),
            "estimator_rmse_position_m": j.get("estimator_rmse_position_m"),
            "estimator_rmse_velocity_mps": j.get("estimator_rmse_velocity_mps"),
            "estimator_rmse_orientation_rad": j.get("estimator_rmse_orientation_rad")}


def run_campaign(pinnpc, out_dir, text, jobs):
    """Writes the campaign `text` to OUT/table-campaign.yaml and runs it: `PINNPC reproduce --config
    it --out OUT --jobs N` (finished runs kept: a rerun runs what is missing or stale). Exits with
    its code and its error line on failure. Returns {(label, case): run_metrics} of its runs."""
    os.makedirs(out_dir, exist_ok=True)
    config = os.path.join(out_dir, "table-campaign.yaml")
    with open(config + ".tmp", "w") as f:
        f.write(text)
    os.replace(config + ".tmp", config)
    r = subprocess.run([pinnpc, "reproduce", "--config", config, "--out", out_dir, "--jobs", str(jobs), "--no-progress"],
                       stdout=subprocess.DEVNULL)
    if r.returncode != 0:
        sys.exit(r.returncode)
    with open(os.path.join(out_dir, "metrics.json")) as f:
        runs = json.load(f)["runs"]
    return {(e["controller"], e["case"]): run_metrics(os.path.join(out_dir, e["dir"]), e["case"]) for e in runs
            if e["kind"] == "sim"}


def write_table(out_dir, name, text, data):
    """Writes a table script's Markdown (OUT/NAME.md) and figures (OUT/NAME.json)."""
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name + ".md"), "w") as f:
        f.write(text)
    with open(os.path.join(out_dir, name + ".json"), "w") as f:
        json.dump(data, f, indent=1)


def cost(results):
    """The tuning objective: mean over the cases of (position RMSE in mm + orientation RMSE in
    mrad); a fall costs 200 (a fallen run's RMSE says little)."""
    c = 0.0
    for r in results:
        c += 200.0 if r["fell"] else 1000.0 * (r["rmse_position_m"] + r["rmse_orientation_rad"])
    return c / len(results)
