#!/usr/bin/env bash
# The shipped standing scenario through the CLI: both files written, fell false, a
# realtime_factor, and the docs/design.md keys that apply; the motors never at their limit (no
# motor_saturation warning, and scripts/motor_saturation.py on the log agrees). Usage:
# cli_stand.sh PINNPC (repo root).
set -eu
PINNPC=$1
out=$(mktemp -d)/stand
trap 'rm -rf "$(dirname "$out")"' EXIT
"$PINNPC" sim --scenario configs/scenarios/stand-100kg.yaml --out "$out" 2> "$out.stderr"
! grep -q "warning: motors" "$out.stderr"
/usr/bin/python3 scripts/motor_saturation.py "$out/log.csv" --limit 350,350,3500 | grep -q " share 0.0000 "
test -s "$out/log.csv"
test -s "$out/metrics.json"
/usr/bin/python3 - "$out" <<'PY'
import csv, json, sys
out = sys.argv[1]
m = json.load(open(out + "/metrics.json"))
for k in ["fell", "rmse_position_m", "rmse_orientation_rad", "rmse_xyz_m", "rmse_rpy_rad", "realtime_factor", "mpc_ms"]:
    assert k in m, "metrics.json lacks " + k
assert m["fell"] is False, "the robot fell"
assert m["realtime_factor"] > 0
assert len(m["rmse_xyz_m"]) == 3 and len(m["rmse_rpy_rad"]) == 3
s = m["motor_saturation"]
assert s["share"] == 0.0 and s["stance_samples"] == 4 * m["tracked_samples"], s
assert s["demand_max"] is None, "stand reports no effort ratio"
rows = list(csv.DictReader(open(out + "/log.csv")))
assert abs(float(rows[-1]["t"]) - 10.0) < 0.01, "log does not reach 10 s"
# After settling (t >= 2 s) the base holds 0.38 m within 1 cm and stays level within 0.02 rad.
late = [r for r in rows if float(r["t"]) >= 2.0]
assert max(abs(float(r["pz"]) - 0.38) for r in late) < 0.01
assert max(max(abs(float(r["roll"])), abs(float(r["pitch"]))) for r in late) < 0.02
print("ok: fell false, realtime_factor %.1f, %d log rows" % (m["realtime_factor"], len(rows)))
PY
