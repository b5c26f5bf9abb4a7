#!/usr/bin/env bash
# Edges the fuzzing harness found (docs/testing.md "Fuzzing"), one section each: every one is a single line
# "error: …" on stderr with exit code 2, and nothing is written.
# Usage: cli_edges.sh PINNPC_BINARY (run from the repo root).
set -u
PINNPC=$1
work=$(mktemp -d)
trap 'chmod -R u+w "$work" 2>/dev/null; rm -rf "$work"' EXIT
fails=0
base='robot: models/kirin/kirin.xml
controller: stand
duration: 0.01
payload: {mass: 50.0, com_offset: [0.0, 0.0, 0.0]}
gait: {type: stand}'
printf '%s\n' "$base" > "$work/good.yaml"

# expect NAME WANT CMD...: exit 2, exactly one line on stderr equal to WANT, no ESC byte in it.
expect() {
  local name=$1 want=$2
  shift 2
  "$@" > "$work/stdout" 2> "$work/stderr"
  local rc=$?
  local got
  got=$(cat "$work/stderr")
  if [ "$rc" -ne 2 ]; then echo "FAIL $name: exit code $rc, expected 2 ($got)"; fails=$((fails + 1)); return 1; fi
  if [ "$(wc -l < "$work/stderr")" -ne 1 ]; then
    echo "FAIL $name: $(wc -l < "$work/stderr") error lines, expected 1:"; cat "$work/stderr"; fails=$((fails + 1)); return 1
  fi
  if [ "$got" != "$want" ]; then echo "FAIL $name: got '$got', expected '$want'"; fails=$((fails + 1)); return 1; fi
  if LC_ALL=C grep -q $'\x1b' "$work/stderr"; then echo "FAIL $name: raw ESC byte in the error"; fails=$((fails + 1)); return 1; fi
  echo "ok   $name: $got"
}
absent() {  # NAME PATH: the failed command wrote nothing there
  if [ -e "$2" ]; then echo "FAIL $1: $2 was written"; fails=$((fails + 1)); fi
}

# --- an unusable --out (sim and identify check it before running, naming the user's path)
touch "$work/afile"
expect out-regular-file "error: $work/afile: --out: expected a writable directory, got a regular file" \
  "$PINNPC" sim --scenario "$work/good.yaml" --out "$work/afile"
[ -s "$work/afile" ] && { echo "FAIL out-regular-file: the file was written"; fails=$((fails + 1)); }
expect out-under-file "error: $work/afile/run: --out: expected a writable directory, got a path under a regular file ($work/afile)" \
  "$PINNPC" sim --scenario "$work/good.yaml" --out "$work/afile/run"
expect identify-out-regular-file "error: $work/afile: --out: expected a writable directory, got a regular file" \
  "$PINNPC" identify --scenario configs/scenarios/identify-50kg.yaml --out "$work/afile"
if [ "$(id -u)" -ne 0 ]; then  # root writes anywhere: permissions cannot be tested as root
  mkdir -p "$work/ro" && chmod 555 "$work/ro"
  expect out-read-only "error: $work/ro/run: --out: expected a writable directory, got a path that cannot be created in $work/ro (Permission denied)" \
    "$PINNPC" sim --scenario "$work/good.yaml" --out "$work/ro/run"
fi

# --- duplicate keys: an error naming the file, the key path and both lines (not "first wins")
printf '%s\nduration: 5.0\n' "$base" > "$work/dup.yaml"
expect duplicate-key "error: $work/dup.yaml: duration: expected each key once, got it twice (lines 3 and 6)" \
  "$PINNPC" sim --scenario "$work/dup.yaml" --out "$work/out-dup"
absent duplicate-key "$work/out-dup"
printf '%s\n' "${base/mass: 50.0/mass: 50.0, mass: 25.0}" > "$work/dup2.yaml"
expect duplicate-nested-key "error: $work/dup2.yaml: payload.mass: expected each key once, got it twice (line 4)" \
  "$PINNPC" sim --scenario "$work/dup2.yaml" --out "$work/out-dup2"
printf '%s\nevents:\n  - {time: 0.005, type: push, force: [0, 10, 0], duration: 0.1, time: 0.001}\n' "$base" > "$work/dup3.yaml"
expect duplicate-event-key "error: $work/dup3.yaml: events[0].time: expected each key once, got it twice (line 7)" \
  "$PINNPC" sim --scenario "$work/dup3.yaml" --out "$work/out-dup3"
printf 'instances: 2\ninstances: 3\n' > "$work/dupdata.yaml"
expect duplicate-datagen-key "error: $work/dupdata.yaml: instances: expected each key once, got it twice (lines 1 and 2)" \
  "$PINNPC" datagen --config "$work/dupdata.yaml" --out "$work/dup.h5"
absent duplicate-datagen-key "$work/dup.h5"

# --- the MJCF's <option timestep> must be the simulation step (1 ms), not silently replaced
sed 's/timestep="0.001"/timestep="0.002"/' models/kirin/kirin.xml > "$work/kirin-2ms.xml"
printf '%s\n' "${base/models\/kirin\/kirin.xml/$work/kirin-2ms.xml}" > "$work/ts.yaml"
expect mjcf-timestep "error: $work/kirin-2ms.xml: option.timestep: expected 0.001 s (the simulation and control step), got 0.002 (MuJoCo's default)" \
  "$PINNPC" sim --scenario "$work/ts.yaml" --out "$work/out-ts"
absent mjcf-timestep "$work/out-ts"
sed 's/timestep="0.001"/timestep="0.0005"/' models/kirin/kirin.xml > "$work/kirin-halfms.xml"
printf '%s\n' "${base/models\/kirin\/kirin.xml/$work/kirin-halfms.xml}" > "$work/ts2.yaml"
expect mjcf-timestep-fine "error: $work/kirin-halfms.xml: option.timestep: expected 0.001 s (the simulation and control step), got 0.0005" \
  "$PINNPC" sim --scenario "$work/ts2.yaml" --out "$work/out-ts2"

# --- a robot that breaks the conventions (docs/robots.md): the MJCF and the missing part
grep -v 'name="RH_foot"' models/kirin/kirin.xml > "$work/nofoot.xml"
printf '%s\n' "${base/models\/kirin\/kirin.xml/$work/nofoot.xml}" > "$work/nofoot.yaml"
expect robot-missing-foot "error: $work/nofoot.xml: expected foot geom of leg RH 'RH_foot' in the model, not found" \
  "$PINNPC" sim --scenario "$work/nofoot.yaml" --out "$work/out-nofoot"
absent robot-missing-foot "$work/out-nofoot"
grep -v '<site name="imu"\|name="imu_' models/kirin/kirin.xml > "$work/noimu.xml"
printf '%s\n' "${base/models\/kirin\/kirin.xml/$work/noimu.xml}" > "$work/noimu.yaml"
expect robot-no-imu "error: $work/noimu.xml: expected IMU site 'imu' in the model, not found" \
  "$PINNPC" sim --scenario "$work/noimu.yaml" --out "$work/out-noimu"
cp models/revolute/revolute.xml "$work/rev.xml"
printf 'payload_mass_max: [1, 2]\n' > "$work/rev.robot.yaml"
printf '%s\n' "${base/models\/kirin\/kirin.xml/$work/rev.xml}" > "$work/rev.yaml"
expect robot-bad-map "error: $work/rev.robot.yaml: payload_mass_max: expected a number, got a list" \
  "$PINNPC" sim --scenario "$work/rev.yaml" --out "$work/out-rev"
# the payload bound is the robot's (revolute: 25 kg)
printf '%s\n' "${base/models\/kirin\/kirin.xml/models/revolute/revolute.xml}" > "$work/rev-heavy.yaml"
expect robot-payload-bound "error: $work/rev-heavy.yaml: payload.mass: expected a number in [0, 25], got 50" \
  "$PINNPC" sim --scenario "$work/rev-heavy.yaml" --out "$work/out-rev-heavy"
absent robot-payload-bound "$work/out-rev-heavy"

# --- CLI11 usage errors: one line, exit 2 (no "Run with --help" hint line)
expect usage-missing-option "error: --out is required" "$PINNPC" sim --scenario "$work/good.yaml"
expect usage-unknown-option "error: The following arguments were not expected: red --colour" \
  "$PINNPC" sim --scenario "$work/good.yaml" --out "$work/out-u" --colour red
expect usage-no-command "error: A subcommand is required" "$PINNPC"
expect usage-bad-number "error: Could not convert: --log-rate = fast" \
  "$PINNPC" sim --scenario "$work/good.yaml" --out "$work/out-u" --log-rate fast
absent usage "$work/out-u"
"$PINNPC" --help > "$work/help" 2>&1 && grep -q "Subcommands:" "$work/help" || { echo "FAIL --help: $(head -3 "$work/help")"; fails=$((fails + 1)); }

# --- terminal escapes in the input are escaped (\x1b) in the echoed value
printf '%s\n' "${base/controller: stand/controller: \"\\e[31mred\"}" > "$work/esc.yaml"
expect escape-yaml-value "error: $work/esc.yaml: controller: expected one of stand | cmpc | acql | opi-pinnpc | l1-mpc, got '\\x1b[31mred'" \
  "$PINNPC" sim --scenario "$work/esc.yaml" --out "$work/out-esc"
printf '%s\n' "$base" > "$work/esc2.yaml"
printf 'col\x1b]0;owned\x07our: red\n' >> "$work/esc2.yaml"
expect escape-yaml-key "error: $work/esc2.yaml: col\\x1b]0;owned\\x07our: unknown key" \
  "$PINNPC" sim --scenario "$work/esc2.yaml" --out "$work/out-esc2"
printf 'NAME          ESC\nROWS\n N  obj\n L  r1\nCOLUMNS\n    x  obj  1.0  r\x1b[2J1  1.0\nENDATA\n' > "$work/esc.qps"
expect escape-qps "error: $work/esc.qps:6: expected a row defined in ROWS, got 'r\\x1b[2J1'" \
  "$PINNPC" qp solve "$work/esc.qps" --out "$work/out-esc-qp"

# --- NaN in RHS, RANGES, BOUNDS: FILE:LINE like the COLUMNS and QUADOBJ sections
qps_head='NAME          NANS
ROWS
 N  obj
 L  r1
COLUMNS
    x  obj  1.0  r1  1.0'
printf '%s\nRHS\n    rhs  r1  nan\nENDATA\n' "$qps_head" > "$work/nan_rhs.qps"
expect nan-rhs "error: $work/nan_rhs.qps:8: expected a number, got 'nan'" \
  "$PINNPC" qp solve "$work/nan_rhs.qps" --out "$work/out-nan1"
printf '%s\nRHS\n    rhs  r1  1.0\nRANGES\n    rng  r1  NaN\nENDATA\n' "$qps_head" > "$work/nan_ranges.qps"
expect nan-ranges "error: $work/nan_ranges.qps:10: expected a number, got 'NaN'" \
  "$PINNPC" qp solve "$work/nan_ranges.qps" --out "$work/out-nan2"
printf '%s\nBOUNDS\n UP bnd  x  -nan\nENDATA\n' "$qps_head" > "$work/nan_bounds.qps"
expect nan-bounds "error: $work/nan_bounds.qps:8: expected a number, got '-nan'" \
  "$PINNPC" qp solve "$work/nan_bounds.qps" --out "$work/out-nan3"
absent nan "$work/out-nan1"; absent nan "$work/out-nan2"; absent nan "$work/out-nan3"

# --- a good run still writes its files into a fresh directory
if "$PINNPC" sim --scenario "$work/good.yaml" --out "$work/new/run" > /dev/null && [ -s "$work/new/run/metrics.json" ]; then
  echo "ok   good: wrote $work/new/run/metrics.json"
else
  echo "FAIL good: no metrics.json"; fails=$((fails + 1))
fi

[ "$fails" -eq 0 ] && echo "all passed" || echo "$fails failed"
exit "$fails"
