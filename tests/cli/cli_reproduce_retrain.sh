#!/usr/bin/env bash
# pinnpc reproduce --quick --retrain: the quick dataset and model (the campaign's `retrain`
# configs) under DIR/model, the opi-pinnpc runs on that model, metrics.json and the report say so;
# the retrained opi-pinnpc does not fall; a rerun keeps the dataset, the model and the runs; --retrain with --model is bad input.
# Usage: cli_reproduce_retrain.sh PINNPC (repo root; a build with the trainer).
set -u
PINNPC=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
out="$work/r"

"$PINNPC" reproduce --quick --retrain --jobs 2 --out "$out" > /dev/null 2> "$work/stderr" ||
  fail "reproduce --quick --retrain: exit code $?: $(tail -n 2 "$work/stderr")"
for f in model/dataset.h5 model/model.h5 model/model.losses.csv model/datagen.log model/train.log report.html; do
  [ -f "$out/$f" ] || fail "$f missing"
done
grep -q "reproduce: datagen: .* datagen --config .*configs/datagen/quick.yaml" "$work/stderr" || fail "no datagen step"
grep -q "reproduce: train: .* train --config .*configs/pinn/quick-residual.yaml" "$work/stderr" || fail "no train step"
grep -qF "model: $out/model/model.h5}" "$out/runs/opi-pinnpc/m50/scenario.yaml" ||
  fail "runs/opi-pinnpc/m50 does not run the retrained model: $(grep controller "$out/runs/opi-pinnpc/m50/scenario.yaml")"
/usr/bin/python3 - "$out" <<'PY' || fails=$((fails + 1))
import json, sys
d = sys.argv[1]
m = json.load(open(d + "/metrics.json"))
assert m["complete"] and m["campaign"]["model"] == {"file": d + "/model/model.h5", "retrained": True,
                                                    "seed_files": [d + "/model/model.h5"]}, m["campaign"]["model"]
md = open(d + "/report.md").read()
assert "retrained by --retrain" in md and "the stored table does not describe it" in md, "the report does not say so"
# The quick residual model carries the NMPC through the quick trot (measured: 0.95 mm / 0.81 mrad).
assert m["claims"]["falls"]["opi-pinnpc"] == 0, m["claims"]["falls"]
print("ok   --retrain: dataset, model, runs on it (no fall); metrics.json and the report say so")
PY
"$PINNPC" reproduce --quick --retrain --out "$out" > /dev/null 2> "$work/stderr2" || fail "rerun: exit code $?"
grep -q "datagen: .*dataset.h5 exists, kept" "$work/stderr2" && grep -q "train: .*model.h5 exists, kept" "$work/stderr2" &&
  grep -q "4 finished runs kept" "$work/stderr2" || fail "rerun: $(cat "$work/stderr2")"
"$PINNPC" reproduce --quick --retrain --model models/pinn/kirin-default.h5 --out "$work/x" > /dev/null 2> "$work/stderr3"
rc=$?
[ "$rc" -eq 2 ] && [ ! -e "$work/x" ] &&
  grep -qx "error: --model: expected no --model with --retrain (it trains the model), got 'models/pinn/kirin-default.h5'" "$work/stderr3" ||
  fail "--retrain --model: exit code $rc: $(cat "$work/stderr3")"
[ "$fails" -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "ok   rerun keeps the dataset, the model and the runs; --retrain --model is refused"
