#!/usr/bin/env bash
# pinnpc adopt: its input errors (one line, exit 2, nothing written), then its first three stages
# on a copy of the revolute robot (--quick --stop-after bound): the old map kept as a backup, the
# new map with the estimator's calibration and the payload bound, the stages' files, a rerun
# that keeps them; then the rest of the quick adoption resumed from there (every controller
# trots without a fall, the PINN chosen by its tuning cost, the new map used by a scenario).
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
expect2 bad-seeds "$PINNPC" adopt --robot models/revolute/revolute.xml --out "$work/o5" --seeds 0
for d in o1 o2 o3 o4 o5; do [ -e "$work/$d" ] && fail "$d was written"; done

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
# the old map's tuned gains are kept in map.json as every search's second start (docs/adopt.md)
/usr/bin/python3 - "$work/adopt/map.json" models/revolute/revolute.robot.yaml <<'PY' || fail "map.json previous_tuned_gains"
import json, re, sys
prev = json.load(open(sys.argv[1]))["previous_tuned_gains"]
text = open(sys.argv[2]).read().split("tuned_gains:", 1)[1]
names = re.findall(r"^  ([a-z0-9-]+): [{]", text, re.M)
assert names and sorted(prev) == sorted(names), (sorted(prev), names)
assert all(v > 0 for g in prev.values() for v in g.values()), prev
print(f"ok   map.json keeps the old map's gains of {len(prev)} controllers")
PY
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

# the adoption resumed to its end (--quick, no video): a robot that trots with every controller,
# its map naming its calibration, gains and chosen PINN, which a scenario then gets by default
if ! "$PINNPC" adopt --robot "$work/robot/r.xml" --out "$work/adopt" --quick --jobs 2 --no-video --no-progress \
    2> "$work/full.log"; then
  fail "adopt --quick to the end:"; tail -5 "$work/full.log"
fi
for f in train.json tune.json evaluation.json metrics.json report.md report.html; do
  [ -s "$work/adopt/$f" ] || fail "adopt did not write $f"
done
/usr/bin/python3 - "$work/adopt" <<'PY' || fail "the adoption's figures"
import json, os, sys
d = sys.argv[1]
m = json.load(open(os.path.join(d, "metrics.json")))
bad = [f"{c}: {e['kf']['falls']} falls" for c, e in m["summary"]["means"].items() if e["kf"]["falls"] != 0]
assert not bad, bad
assert len(m["summary"]["means"]) == 6, sorted(m["summary"]["means"])
t = json.load(open(os.path.join(d, "train.json")))
assert len(t["candidates"]) == 2 and all(c["tuning_cost"] > 0 for c in t["candidates"]), t["candidates"]
assert t["model"] == t["candidates"][t["chosen"]]["model"]
assert t["candidates"][t["chosen"]]["tuning_cost"] == min(c["tuning_cost"] for c in t["candidates"])
p = json.load(open(os.path.join(d, "tune", "opi-pinnpc.json")))
assert p["budget"] == 3 and p["search_budget"] == 2 and len(p["history"]) == 2, (p["budget"], p["search_budget"], len(p["history"]))
a = json.load(open(os.path.join(d, "tune", "acql.json")))
assert a["search_budget"] == 3 and len(a["history"]) == 3
print("ok   quick adoption: no fall with kf; PINN chosen by tuning cost "
      + ", ".join(f"{os.path.basename(c['model'])} {c['tuning_cost']:.3f}" for c in t["candidates"]))
PY
grep -q '^pinn: r.pinn.h5' "$work/robot/r.robot.yaml" || fail "the map does not name the installed PINN"
[ -s "$work/robot/r.pinn.h5" ] || fail "no installed PINN"
grep -q '^tuned_gains:' "$work/robot/r.robot.yaml" || fail "the map has no tuned gains"
printf '%s\n' "robot: '$work/robot/r.xml'" "controller: opi-pinnpc" "duration: 4.0" "payload: {mass: 6.0}" \
  "reference: {speed: 0.2, ramp_time: 0.5}" > "$work/s.yaml"
if "$PINNPC" sim --scenario "$work/s.yaml" --out "$work/s" > /dev/null 2> "$work/s.log"; then
  grep -q '"fell": false' "$work/s/metrics.json" || fail "opi-pinnpc with the map's PINN fell"
  echo "ok   a scenario naming the adopted robot runs opi-pinnpc with its PINN"
else
  fail "sim with the adopted robot:"; cat "$work/s.log"
fi

# --seeds 2 on the finished folder: seed 1's runs kept, the chosen recipe trained with seed 2 and
# installed beside seed 1's PINN, every controller evaluated with kf and scenario seed 2, the
# intervals in evaluation.json and the checks
seed1_run=$(ls -d "$work"/adopt/eval/runs/kf/opi-pinnpc/* | head -1)
before=$(stat -c %Y "$seed1_run/metrics.json")
# a seed-2 file an earlier adoption left beside the MJCF is replaced by this adoption's own
cp "$work/robot/r.pinn.h5" "$work/robot/r.pinn-seed2.h5"
if ! "$PINNPC" adopt --robot "$work/robot/r.xml" --out "$work/adopt" --quick --jobs 2 --no-video --no-progress \
    --seeds 2 2> "$work/seeds.log"; then
  fail "adopt --seeds 2:"; tail -5 "$work/seeds.log"
fi
[ "$(stat -c %Y "$seed1_run/metrics.json")" = "$before" ] || fail "--seeds 2 redid a run of seed 1"
[ -s "$work/robot/r.pinn-seed2.h5" ] || fail "no PINN of seed 2 beside the map's"
cmp -s "$work/robot/r.pinn.h5" "$work/robot/r.pinn-seed2.h5" && fail "seed 2's PINN is seed 1's (or an earlier adoption's file was kept)"
seed2_trained=$(ls "$work"/adopt/data/*-seed2.h5 2> /dev/null | head -1)
[ -n "$seed2_trained" ] && cmp -s "$seed2_trained" "$work/robot/r.pinn-seed2.h5" ||
  fail "the installed seed-2 PINN is not the one this adoption trained ($seed2_trained)"
/usr/bin/python3 - "$work/adopt" <<'PY' || fail "the seeds' figures"
import json, os, sys
d = sys.argv[1]
e = json.load(open(os.path.join(d, "evaluation.json")))
s = e["seeds"]
assert s["count"] == 2 and s["method"] == "opi-pinnpc", (s["count"], s["method"])
cs = s["set"]["controllers"]
assert len(cs) == 6, sorted(cs)
for name, c in cs.items():
    seed2 = e["controllers"][name]["seeds"]["2"]
    assert len(seed2) == 13 and os.path.exists(os.path.join(d, "eval", "runs", "seed2", "kf", name, seed2[0]["case"], "metrics.json"))
    # the mean over seeds is the mean of the two seeds' case means
    m1 = sum(r["rmse_position_m"] for r in e["controllers"][name]["kf"]) / 13
    m2 = sum(r["rmse_position_m"] for r in seed2) / 13
    assert abs(c["position"]["mean"] - (m1 + m2) / 2) < 1e-12 * max(1.0, m1), (name, c["position"], m1, m2)
    lo, hi = c["position"]["ci95"]
    assert lo <= c["position"]["mean"] <= hi
# opi-pinnpc's seeds differ (another PINN); the noise's seed differs for every controller
p = e["controllers"]["opi-pinnpc"]
assert [r["rmse_position_m"] for r in p["kf"]] != [r["rmse_position_m"] for r in p["seeds"]["2"]]
a = e["controllers"]["acql"]
assert [r["rmse_position_m"] for r in a["kf"]] != [r["rmse_position_m"] for r in a["seeds"]["2"]]
m = json.load(open(os.path.join(d, "metrics.json")))
r = m["summary"]["checks"]["seeds"]["ratios"]["opi-pinnpc_over_opi-srb"]["position"]
assert r["lead"] in ("method", "other", "none") and r["ratio"] > 0
print(f"ok   --seeds 2: opi-pinnpc / opi-srb position {r['ratio']:.3f} {r['ratio_ci95']} lead {r['lead']}")
PY
grep -q "Over 2 seeds" "$work/adopt/report.md" || fail "the report has no seeds' table"

# a seed trained again (its model gone from the folder's data) drops its stale evaluation
rm -f "$seed2_trained"
if ! "$PINNPC" adopt --robot "$work/robot/r.xml" --out "$work/adopt" --quick --jobs 2 --no-video --no-progress \
    --seeds 2 --stop-after train 2> "$work/seeds2.log"; then
  fail "adopt --seeds 2 --stop-after train:"; tail -5 "$work/seeds2.log"
fi
[ -s "$seed2_trained" ] || fail "seed 2 was not trained again"
[ -e "$work/adopt/eval/runs/seed2" ] && fail "seed 2's runs with the earlier file were kept"
[ -e "$work/adopt/evaluation.json" ] && fail "the evaluation with seed 2's earlier file was kept"
[ -e "$seed1_run/metrics.json" ] || fail "seed 1's runs were dropped"
echo "failures: $fails"
[ "$fails" -eq 0 ]
