#!/usr/bin/env bash
# pinnpc trials end to end: a tiny campaign (2 trials x 1 controller, 4.6 s, every draw exercised:
# a push, a payload change, noise, the KF, 3 cm rough ground); a rerun runs nothing; the same
# config again, as two shards into another folder, gives the same trials.csv bytes; metrics.json's
# numbers match the CSV; bad configs fail with one line naming the file and the key, exit 2,
# nothing written. Usage: cli_trials.sh PINNPC (repo root).
set -u
PINNPC=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
cfg="$work/tiny.yaml"
cat > "$cfg" <<'YAML'
robot: models/kirin/kirin.xml
trials: 2
seed: 7
controllers: [acql]
duration: 4.6
payload: {mass: [25, 100], com_offset_xy: [-0.04, 0.04]}
reference: {speed: [0.1, 0.2], yaw: [-3.14, 3.14], height: 0.38, pitch: -0.05}
pushes: {count: [1, 1], force: [50, 100], duration: [0.1, 0.2]}
payload_change: {probability: 1.0, mass: [0, 50]}
event_window: [3.5, 4.2]
noise: true
estimator: kf
terrain: {type: rough, height: 0.03}
YAML

"$PINNPC" trials --config "$cfg" --out "$work/a" --jobs 2 --no-progress > /dev/null 2> "$work/stderr-a" ||
  fail "run: $(tail -n 3 "$work/stderr-a")"
cp "$work/a/metrics.json" "$work/first-metrics.json"
"$PINNPC" trials --config "$cfg" --out "$work/a" --jobs 2 --no-progress > /dev/null 2> "$work/stderr-rerun" || fail "rerun"
grep -q "trials: 2 runs: 2 finished runs kept in $work/a/runs, 0 to run" "$work/stderr-rerun" && echo "ok   a rerun keeps both runs" ||
  fail "rerun: $(head -n 1 "$work/stderr-rerun")"
for i in 0 1; do
  "$PINNPC" trials --config "$cfg" --out "$work/sh" --jobs 1 --shard "$i/2" --no-progress > /dev/null 2> "$work/stderr-sh$i" ||
    fail "shard $i/2: $(tail -n 2 "$work/stderr-sh$i")"
  grep -q "trials: shard $i/2: 1 of the 2 runs" "$work/stderr-sh$i" || fail "shard $i/2 does not say its runs"
done
if cmp -s "$work/a/trials.csv" "$work/sh/trials.csv"; then
  echo "ok   the same config again (shards 0/2 and 1/2 into another folder): the same trials.csv bytes"
else fail "trials.csv differs between two runs of the same config"; diff "$work/a/trials.csv" "$work/sh/trials.csv" | head; fi

/usr/bin/python3 - "$work" <<'PY' || fails=$((fails + 1))
import csv, json, math, sys
w = sys.argv[1]
rows = list(csv.DictReader(open(f"{w}/a/trials.csv")))
assert len(rows) == 2 and [r["trial"] for r in rows] == ["0", "1"] and all(r["controller"] == "acql" for r in rows), rows
for r in rows:
    assert 25 <= float(r["payload_mass_kg"]) <= 100, r
    assert all(abs(float(r[k])) <= 0.04 for k in ("com_offset_x_m", "com_offset_y_m")), r
    assert 0.1 <= float(r["speed_mps"]) <= 0.2 and abs(float(r["yaw_rad"])) <= 3.14, r
    assert r["pushes"] == "1" and 3.5 <= float(r["push1_time_s"]) <= 4.2, r
    assert 50 - 0.01 <= math.hypot(float(r["push1_fx_n"]), float(r["push1_fy_n"])) <= 100 + 0.01, r
    assert r["payload_change"] == "1" and 0 <= float(r["change_mass_kg"]) <= 50, r
    run = json.load(open(f"{w}/a/runs/c0-acql/t000{r['trial']}/metrics.json"))
    assert float(r["rmse_position_m"]) == float(f"{run['rmse_position_m']:.9g}") and r["fell"] == str(int(run["fell"])), (r, run)
    assert r["mass_error_kg"] != "", r  # acql identifies: the end-of-run error against the changed payload
    scen = open(f"{w}/a/runs/c0-acql/t000{r['trial']}/scenario.yaml").read()
    assert "identification: {continuous: true}" in scen and "terrain: {type: rough, height: 0.03, seed: " + r["seed"] + "}" in scen, scen
    assert "noise: {joint_torque: 0.02" in scen and "estimator: kf" in scen, scen
assert rows[0]["payload_mass_kg"] != rows[1]["payload_mass_kg"], rows  # each trial its own draw
m = json.load(open(f"{w}/a/metrics.json"))
c = m["controllers"]["acql"]
assert m["complete"] is True and m["trials"] == 2 and c["trials"] == 2, m
assert c["fell"] == sum(r["fell"] == "1" for r in rows), (c, rows)
assert abs(m["lost_tracking_m"] - 0.1) < 1e-12, m  # Kirin's default: 0.1 m x 0.38 m / 0.38 m
assert c["lost_tracking"] == sum(r["fell"] == "0" and float(r["max_position_error_m"]) > m["lost_tracking_m"] for r in rows), (c, rows)
ok = sorted(float(r["rmse_position_m"]) for r in rows if r["fell"] == "0")
if ok:
    assert abs(c["rmse_position_m"]["max"] - ok[-1]) < 1e-9 * max(1, ok[-1]), (c, ok)
    median = ok[0] if len(ok) == 1 else 0.5 * (ok[0] + ok[1])
    assert abs(c["rmse_position_m"]["median"] - median) < 1e-9 * max(1, median), (c, ok)
assert m["runs_ran"] == 0 and m["runs_kept"] == 2, m  # a's last invocation: the rerun
mb = json.load(open(f"{w}/first-metrics.json"))
assert mb["wall_time_s"] > 0 and mb["jobs"] == 2 and mb["runs_ran"] == 2 and mb["controllers"] == m["controllers"], mb
print(f"ok   trials.csv rows within the ranges and equal to the runs' metrics; metrics.json: {c['trials']} trials, {c['fell']} fell, "
      f"rmse_position_m {c['rmse_position_m']}")
PY

check() {  # name, config text, expected error text (after "error: FILE: ")
  local name=$1 text=$2 want=$3
  local f="$work/bad-$name.yaml" out="$work/out-$name"
  printf '%s\n' "$text" > "$f"
  "$PINNPC" trials --config "$f" --out "$out" > /dev/null 2> "$work/stderr"
  local rc=$?
  if [ "$rc" -ne 2 ]; then fail "$name: exit code $rc, expected 2: $(cat "$work/stderr")"; return; fi
  if [ "$(wc -l < "$work/stderr")" -ne 1 ]; then fail "$name: more than one error line"; cat "$work/stderr"; return; fi
  if ! grep -qF -- "error: $f: $want" "$work/stderr"; then fail "$name: got '$(cat "$work/stderr")', expected 'error: $f: $want'"; return; fi
  if [ -e "$out" ]; then fail "$name: --out was created"; return; fi
  echo "ok   $name: $(cat "$work/stderr")"
}
base=$(cat "$cfg")
check unknown-key "$base
colour: red" "colour: unknown key"
check trials-count "${base/trials: 2/trials: 0}" "trials: expected a number of trials in [1, 100000], got 0"
check mass-range "${base/mass: \[25, 100\]/mass: [25, 300]}" "payload.mass: expected a range inside [0, 225], got [25, 300]"
check mass-order "${base/mass: \[25, 100\]/mass: [100, 25]}" "payload.mass: expected [lo, hi] with lo <= hi, got [100, 25]"
check range-shape "${base/speed: \[0.1, 0.2\]/speed: [0.1, 0.2, 0.3]}" "reference.speed: expected"
check controller "${base/controllers: \[acql\]/controllers: [acql, pid9000]}" "controllers[1]: expected one of stand | cmpc | acql | opi-pinnpc | l1-mpc, got 'pid9000'"
check controller-twice "${base/controllers: \[acql\]/controllers: [acql, acql]}" "controllers[1]: expected each controller once, got 'acql' twice"
check controller-option "${base/controllers: \[acql\]/controllers: [{name: opi-pinnpc, predictor: lstm\}]}" "controllers[0].predictor: expected pinn or srb-rk4, got 'lstm'"
check push-count "${base/count: \[1, 1\]/count: [0.5, 1]}" "pushes.count: expected integers, got [0.5, 1]"
check probability "${base/probability: 1.0/probability: 2}" "payload_change.probability: expected a number in [0, 1], got 2"
check noise "${base/noise: true/noise: loud}" "noise: expected true or false, got 'loud'"
check estimator "${base/estimator: kf/estimator: ekf}" "estimator: expected kf or ground_truth, got 'ekf'"
check terrain "${base/height: 0.03\}/height: 0.5\}}" "terrain.height: expected a number in [1e-06, 0.1], got 0.5"
check terrain-type "${base/type: rough, height: 0.03/type: hills}" "terrain.type: expected flat, rough or slope, got 'hills'"
check window "${base/event_window: \[3.5, 4.2\]/event_window: [3.5, 9]}" "event_window: expected a range inside [0, 4.6], got [3.5, 9]"
check robot "${base/models\/kirin\/kirin.xml/models/kirin/nope.xml}" "robot: file not found: models/kirin/nope.xml"
"$PINNPC" trials --config "$cfg" --out "$work/x" --jobs 0 > /dev/null 2> "$work/stderr"
[ $? -eq 2 ] && grep -qF "error: --jobs: expected a number of jobs in [1, 256], got 0" "$work/stderr" && echo "ok   --jobs 0" ||
  fail "--jobs 0: $(cat "$work/stderr")"

[ "$fails" -eq 0 ] && echo "all trials checks passed" || { echo "$fails failed"; exit 1; }
