#!/usr/bin/env python3
"""The shipped robots' table (docs/robots.md): for each robot, `pinnpc sim` of
  stand   the stand controller with a payload of twice the robot's mass, 10 s
  trot    0.3 m/s (reached over a 0.5 s ramp at the trot start: a step to 0.3 m/s throws the
          light revolute robot under acql, docs/robots.md) with a payload of the robot's mass,
          unknown to the controllers (identified),
          at three CoM offsets (0, 0), (+0.05 k, 0), (−0.05 k, +0.03 k) m (k = the robot's
          standing height / Kirin's 0.38 m), 10 s of trot after each controller's start phase,
          every controller with its tuned defaults fitted to the robot (control/robot_scale.hpp),
          opi-pinnpc predicting with the robot's own PINN.
Run from the repository root after building (and after training the robots' PINNs, docs/robots.md):
    /usr/bin/python3 scripts/robot_table.py [--robots kirin,kirin-light,revolute]
        [--controllers acql,cmpc,opi-cmpc,opi-srb,opi-pinnpc] [--jobs 2] [--out out/robots]
The runs are `pinnpc reproduce` campaigns (scripts/cases.py campaign_text; docs/reproduce.md
"Table campaigns"), two per robot: OUT/ROBOT/trot (runs OUT/ROBOT/trot/runs/VARIANT/CASE) and
OUT/ROBOT/stand (OUT/ROBOT/stand/runs/stand/mM); a rerun reuses finished runs. Prints the
Markdown tables and writes them to OUT/table.md and the figures to OUT/table.json. Exits 1 if a
run fell."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402

ROBOTS = cases.ROBOTS


RAMP_TIME = cases.ROBOT_RAMP_TIME  # s


def trot_cases(mass, height):
    k = height / 0.38
    offsets = [(0.0, 0.0), (round(0.05 * k, 4), 0.0), (round(-0.05 * k, 4), round(0.03 * k, 4))]
    return [{"name": f"m{mass:g}_x{x:+.4f}_y{y:+.4f}", "mass": mass, "offset": (x, y), "speed": 0.3, "yaw": 2.95,
             "pushes": []} for (x, y) in offsets]


def run_stand(a, out_dir, robot, mass):
    """The stand controller 10 s under `mass` kg at the torso origin, the scenario default estimator."""
    text = ("# written by scripts/robot_table.py\n"
            f"title: \"stand, {mass} kg\"\nreport: false\nlog_rate_hz: {cases.TABLE_LOG_RATE_HZ}\n"
            "controllers:\n  stand: stand\n"
            f"scenario:\n  robot: {robot}\n  duration: 10.0\n  seed: 1\n"
            "  reference: {speed: 0.0, pitch: 0.0, yaw: 2.95}\n  gait: {type: stand}\n"
            f"cases:\n  - {{name: m{mass:g}, mass: {mass}, com_offset: [0.0, 0.0, 0.0]}}\n")
    j = cases.run_campaign(a.pinnpc, out_dir, text, 1)[("stand", f"m{mass:g}")]
    return {"fell": j["fell"], "rmse_position_m": j["rmse_position_m"], "rmse_orientation_rad": j["rmse_orientation_rad"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pinnpc", default="build/pinnpc")
    ap.add_argument("--out", default="out/robots")
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--controllers", default="acql,cmpc,opi-cmpc,opi-srb,opi-pinnpc")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    cases.load_controllers(a.pinnpc)  # the registry's variants
    robots = a.robots.split(",")
    ctrls = a.controllers.split(",")
    for r in robots:
        if r not in ROBOTS:
            sys.exit(f"error: --robots: expected names from {', '.join(ROBOTS)}, got '{r}'")
    for c in ctrls:
        if c not in cases.VARIANTS:
            sys.exit(f"error: --controllers: expected names from {', '.join(cases.VARIANTS)}, got '{c}'")
    by = {}
    for r in robots:
        mjcf, model, mass, height = ROBOTS[r]
        text = cases.campaign_text(f"robot table, {r}", [(c, cases.controller_text(c, model=model)) for c in ctrls],
                                   [cases.case_text(k, mjcf, RAMP_TIME) for k in trot_cases(mass, height)],
                                   robot=mjcf, ramp_time=RAMP_TIME)
        for (c, k), x in cases.run_campaign(a.pinnpc, os.path.join(a.out, r, "trot"), text, a.jobs).items():
            by[(mjcf, c, k)] = x
    stands = {r: run_stand(a, os.path.join(a.out, r, "stand"), ROBOTS[r][0], round(2 * ROBOTS[r][2], 3))
              for r in robots}
    fell = any(x["fell"] for x in by.values()) or any(s["fell"] for s in stands.values())

    out = {"stand": stands, "trot": {}}
    lines = ["Stand, payload 2× the robot's mass, 10 s: position RMSE (mm) / orientation RMSE (mrad)", "",
             "| robot | payload (kg) | fell | pos (mm) | ori (mrad) |", "|---|---|---|---|---|"]
    for r in robots:
        s = stands[r]
        lines.append(f"| {r} | {round(2 * ROBOTS[r][2], 3)} | {'yes' if s['fell'] else 'no'} | "
                     f"{1e3 * s['rmse_position_m']:.2f} | {1e3 * s['rmse_orientation_rad']:.2f} |")
    lines += ["", f"Trot 0.3 m/s ({RAMP_TIME} s ramp), payload 1× the robot's mass (identified), 10 s: pos (mm) / ori (mrad)", "",
              "| robot | case | " + " | ".join(ctrls) + " |", "|---|---|" + "---|" * len(ctrls)]
    for r in robots:
        mjcf = ROBOTS[r][0]
        cs = trot_cases(ROBOTS[r][2], ROBOTS[r][3])
        out["trot"][r] = {}
        for case in cs + [None]:
            cells = []
            for c in ctrls:
                xs = [by[(mjcf, c, k["name"])] for k in cs] if case is None else [by[(mjcf, c, case["name"])]]
                p = sum(x["rmse_position_m"] for x in xs) / len(xs)
                o = sum(x["rmse_orientation_rad"] for x in xs) / len(xs)
                f = sum(x["fell"] for x in xs)
                cells.append(f"{1e3 * p:.2f} / {1e3 * o:.2f}" + (f" ({f} fell)" if f else ""))
                if case is None:
                    out["trot"][r][c] = {"rmse_position_m": p, "rmse_orientation_rad": o, "fell": f,
                                         "cases": {k["name"]: by[(mjcf, c, k["name"])] for k in cs}}
            name = "**mean**" if case is None else case["name"]
            lines.append(f"| {r} | {name} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    print(text)
    cases.write_table(a.out, "table", text, out)
    sys.exit(1 if fell else 0)


if __name__ == "__main__":
    main()
