#!/usr/bin/env bash
# A table's campaign (`report: false`, `trot_duration`; docs/reproduce.md "Table campaigns") on
# pinnpc reproduce: each controller's runs last its own latest trot start + trot_duration, with
# the case's push at that start + its time after it; DIR/metrics.json holds the runs and no
# claims, and no report is drawn; a rerun keeps every run; a report key is bad input (exit 2, one
# line, nothing written).
# Usage: cli_reproduce_table.sh PINNPC (repo root).
set -u
PINNPC=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }

cat > "$work/table.yaml" <<'YAML'
title: "a table"
report: false
trot_duration: 0.4
log_rate_hz: 10
controllers:
  acql: acql
  cmpc: {name: cmpc, mass_model: nominal}
scenario:
  robot: models/kirin/kirin.xml
  seed: 1
  identification: {enabled: true, max_time: 0.5}
  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}
  estimator: ground_truth
cases:
  - {name: k1, mass: 30.0, pushes: [{after_trot_start: 0.1, force: [0, 50], duration: 0.1}]}
YAML

if "$PINNPC" reproduce --config "$work/table.yaml" --jobs 2 --no-progress --out "$work/out" > /dev/null 2> "$work/stderr"; then
  echo "ok   table campaign ran"
else
  fail "table campaign: exit code $?: $(tail -n 2 "$work/stderr")"
fi
/usr/bin/python3 - "$work/out" <<'PY' || fails=$((fails + 1))
import json, os, sys, yaml
out = sys.argv[1]
m = json.load(open(f"{out}/metrics.json"))
assert m["complete"] is True and m["claims"] is None, (m["complete"], m["claims"])
assert [r["name"] for r in m["runs"]] == ["acql/k1", "cmpc/k1"], [r["name"] for r in m["runs"]]
assert m["campaign"]["report"] is False and m["campaign"]["trot_duration_s"] == 0.4, m["campaign"]
for label, start in (("acql", 1.0), ("cmpc", 0.5)):  # acql: OPI <= 0.5 s, then 0.5 s standing
    s = yaml.safe_load(open(f"{out}/runs/{label}/k1/scenario.yaml"))
    assert abs(s["duration"] - (start + 0.4)) < 1e-12, (label, s["duration"])
    assert [e["time"] for e in s["events"]] == [start + 0.1], (label, s["events"])
    r = json.load(open(f"{out}/runs/{label}/k1/metrics.json"))
    assert abs(r["sim_time_s"] - (start + 0.4)) < 2e-3, (label, r["sim_time_s"])
for name in ("report.md", "report.html", "figures"):
    assert not os.path.exists(f"{out}/{name}"), name
print("ok   each controller's own duration and push time; metrics.json without claims; no report")
PY

"$PINNPC" reproduce --config "$work/table.yaml" --jobs 2 --no-progress --out "$work/out" > /dev/null 2> "$work/stderr2"
grep -q "2 finished runs kept" "$work/stderr2" && echo "ok   a rerun keeps every run" || fail "rerun: $(cat "$work/stderr2")"

printf 'method: acql\n' >> "$work/table.yaml"
"$PINNPC" reproduce --config "$work/table.yaml" --out "$work/bad" > /dev/null 2> "$work/stderr3"
rc=$?
if [ "$rc" -ne 2 ] || [ "$(wc -l < "$work/stderr3")" -ne 1 ] || [ -e "$work/bad" ] ||
   ! grep -qF "error: $work/table.yaml: method: expected no method with report: false (no report)" "$work/stderr3"; then
  fail "a report key in a table campaign: exit code $rc: $(cat "$work/stderr3")"
else
  echo "ok   a report key in a table campaign: $(cat "$work/stderr3")"
fi

[ "$fails" -eq 0 ] && echo "all passed" || { echo "$fails failed"; exit 1; }
