#!/usr/bin/env bash
# pinnpc adopt: its input errors (one line, exit 2, nothing written), then its first three stages
# on a copy of the revolute robot (--quick --stop-after bound): the old map kept as a backup, the
# new map with the estimator's calibration and the payload bound, the stages' files, a rerun
# that keeps them.
# Usage: cli_adopt.sh PINNPC_BINARY (run from the repo root).
set -u
PINNPC=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }

expect2() {  # NAME CMD...: exit 2 and one line on stderr
  local name=$1
  shift
  "$@" > "$work/stdout" 2> "$work/stderr"
  local rc=$?
  if [ "$rc" -ne 2 ] || [ "$(wc -l < "$work/stderr")" -ne 1 ]; then
    fail "$name: exit $rc, $(wc -l < "$work/stderr") lines:"; cat "$work/stderr"; return
  fi
  echo "ok   $name: $(cat "$work/stderr")"
}
expect2 no-robot "$PINNPC" adopt --robot "$work/none.xml" --out "$work/o1"
expect2 no-out "$PINNPC" adopt --robot models/revolute/revolute.xml
expect2 bad-stage "$PINNPC" adopt --robot models/revolute/revolute.xml --out "$work/o2" --stop-after nothing
expect2 bad-jobs "$PINNPC" adopt --robot models/revolute/revolute.xml --out "$work/o3" --jobs 0
expect2 bad-shard "$PINNPC" adopt --robot models/revolute/revolute.xml --out "$work/o4" --shard 2/2
for d in o1 o2 o3 o4; do [ -e "$work/$d" ] && fail "$d was written"; done

# the robot folder copied as a user would (the map names ../pinn/revolute.h5, which is not there:
# a sim refuses such a map, adopt replaces its PINN), so that the shipped one is not touched
mkdir -p "$work/robot"
cp models/revolute/revolute.xml "$work/robot/r.xml"
cp models/revolute/revolute.robot.yaml "$work/robot/r.robot.yaml"
if ! "$PINNPC" adopt --robot "$work/robot/r.xml" --out "$work/adopt" --quick --jobs 2 --stop-after bound --no-progress \
    2> "$work/adopt.log"; then
  fail "adopt --stop-after bound:"; cat "$work/adopt.log"
fi
for f in map.json survey.json calibration.json bound.json; do
  [ -s "$work/adopt/$f" ] || fail "adopt did not write $f"
done
[ -s "$work/robot/r.robot.yaml.bak" ] || fail "the old map was not kept as r.robot.yaml.bak"
cmp -s models/revolute/revolute.robot.yaml "$work/robot/r.robot.yaml.bak" || fail "the backup is not the old map"
grep -q '^pinn:' "$work/robot/r.robot.yaml" && fail "the new map kept the old map's missing PINN"
grep -q '^estimator:' "$work/robot/r.robot.yaml" || fail "the new map has no estimator calibration"
grep -q '^payload_mass_max:' "$work/robot/r.robot.yaml" || fail "the new map has no payload bound"
grep -q '^tuned_gains:' "$work/robot/r.robot.yaml" && grep -A1 '^tuned_gains:' "$work/robot/r.robot.yaml" | grep -q acql \
  && fail "the new map kept the old tuned gains"
/usr/bin/python3 - "$work/adopt/bound.json" <<'PY' || fail "bound.json"
import json, sys
b = json.load(open(sys.argv[1]))
assert b["can_trot"] and b["payload_trot_max_kg"] > 0, b
assert b["runs"][0]["payload_kg"] == 0 and not b["runs"][0]["fell"], b["runs"][0]
print(f"ok   bound: trots with up to {b['payload_trot_max_kg']} kg")
PY
# a rerun keeps every stage
before=$(stat -c %Y "$work/adopt/calibration.json")
"$PINNPC" adopt --robot "$work/robot/r.xml" --out "$work/adopt" --quick --jobs 2 --stop-after bound --no-progress \
  2> "$work/rerun.log" || fail "rerun"
[ "$(stat -c %Y "$work/adopt/calibration.json")" = "$before" ] || fail "the rerun redid the calibration"
[ -e "$work/robot/r.robot.yaml.bak.1" ] && fail "the rerun made a second backup"
echo "failures: $fails"
[ "$fails" -eq 0 ]
