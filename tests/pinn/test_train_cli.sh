#!/usr/bin/env bash
# pinnpc train | eval-model from the command line: bad input gives one line
# "error: FILE: FIELD: …" and exit code 2 with nothing written; a tiny dataset → train →
# eval-model run writes the model files, loss curves and a metrics.json with the
# documented table. Usage: test_train_cli.sh PINNPC_BINARY (run from the repo root).
set -u
PINNPC=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0

expect_error() {  # name, expected text, command...
  local name=$1 want=$2
  shift 2
  "$@" > "$work/stdout" 2> "$work/stderr"
  local rc=$?
  if [ "$rc" -ne 2 ] || [ "$(wc -l < "$work/stderr")" -ne 1 ] || ! grep -qF -- "$want" "$work/stderr"; then
    echo "FAIL $name: rc $rc, stderr '$(cat "$work/stderr")', expected exit 2 and '$want'"; fails=$((fails + 1))
  else
    echo "ok   $name: $(cat "$work/stderr")"
  fi
}

# A tiny dataset: standing robot, payload truth as ω̂, no MPC (fast).
cat > "$work/data.yaml" <<'YAML'
robot: models/kirin/kirin.xml
seed: 3
instances: 3
duration: 0.6
payload: {mass: [25.0, 100.0], com_offset_xy: [-0.05, 0.05]}
identification: {method: truth}
controller: {name: stand, mass_model: true}
excitation: {pushes: 0}
YAML
# A tiny training: one validation and one test instance of the three.
cat > "$work/train.yaml" <<'YAML'
network: {hidden_layers: 2, hidden_width: 16, activation: relu}
adam: {epochs: 5, batch_size: 64}
lbfgs: {iterations: 4, round: 2}
data:
  windows: [3]
  stride: 1
  split: {validation: 0.34, test: 0.34, seed: 1}
threads: 1
YAML

expect_error missing-config "error: $work/none.yaml: file not found" \
  "$PINNPC" train --config "$work/none.yaml" --data "$work/d.h5" --out "$work/m.h5"
sed 's/adam: {epochs: 5, batch_size: 64}/adam: {epochs: 5, learning_rate: 0.1}/' "$work/train.yaml" > "$work/bad.yaml"
expect_error unknown-key "error: $work/bad.yaml: adam.learning_rate: unknown key" \
  "$PINNPC" train --config "$work/bad.yaml" --data "$work/d.h5" --out "$work/m.h5"
sed 's/activation: relu/activation: gelu/' "$work/train.yaml" > "$work/bad.yaml"
expect_error bad-activation "error: $work/bad.yaml: network.activation: expected relu, tanh or silu, got 'gelu'" \
  "$PINNPC" train --config "$work/bad.yaml" --data "$work/d.h5" --out "$work/m.h5"
expect_error missing-data "error: $work/d.h5: file not found" \
  "$PINNPC" train --config "$work/train.yaml" --data "$work/d.h5" --out "$work/m.h5"
expect_error missing-model "error: $work/m.h5: file not found" \
  "$PINNPC" eval-model --model "$work/m.h5" --data "$work/d.h5" --out "$work/eval"
if ls "$work"/m* "$work/eval" > /dev/null 2>&1; then
  echo "FAIL: a failed command wrote output"; fails=$((fails + 1))
fi

if ! "$PINNPC" datagen --config "$work/data.yaml" --out "$work/d.h5" --threads 1 --no-progress > "$work/log" 2>&1; then
  echo "FAIL datagen: $(cat "$work/log")"; exit 1
fi
if ! "$PINNPC" train --config "$work/train.yaml" --data "$work/d.h5" --out "$work/m.h5" > "$work/log" 2>&1; then
  echo "FAIL train: $(cat "$work/log")"; exit 1
fi
for f in m.h5 m.data-only.h5 m.losses.csv m.metrics.json; do
  [ -s "$work/$f" ] || { echo "FAIL train: $f missing"; fails=$((fails + 1)); }
done
# 5 Adam epochs + 2 L-BFGS rounds (or fewer if it converged) per network, plus the header.
rows=$(wc -l < "$work/m.losses.csv")
if [ "$rows" -lt 13 ] || [ "$rows" -gt 15 ]; then echo "FAIL losses.csv: $rows lines"; fails=$((fails + 1)); fi

expect_error bad-part "error: --instances: expected test, validation, train or all, got 'some'" \
  "$PINNPC" eval-model --model "$work/m.h5" --data "$work/d.h5" --out "$work/eval" --instances some
expect_error bad-step "error: --step: expected a multiple of the sample period" \
  "$PINNPC" eval-model --model "$work/m.h5" --data "$work/d.h5" --out "$work/eval" --step 0.025
mv "$work/m.data-only.h5" "$work/m0.h5"
expect_error missing-baseline "error: $work/m.h5: expected the data-only baseline '$work/m.data-only.h5'" \
  "$PINNPC" eval-model --model "$work/m.h5" --data "$work/d.h5" --out "$work/eval"
if ! "$PINNPC" eval-model --model "$work/m.h5" --baseline "$work/m0.h5" --data "$work/d.h5" --out "$work/eval" \
    --rollout-steps 4 > "$work/log" 2>&1; then
  echo "FAIL eval-model: $(cat "$work/log")"; exit 1
fi
/usr/bin/python3 - "$work/eval/metrics.json" <<'PY' || fails=$((fails + 1))
import json, math, sys
m = json.load(open(sys.argv[1]))
for table in ("one_step", "rollout4"):
    for p in ("pinn", "nn_data_only", "srb_nominal", "srb_identified", "srb_true"):
        for q in ("position_m", "orientation_rad", "velocity_mps"):
            v = m[table][p][q]
            assert isinstance(v, float) and math.isfinite(v) and v >= 0, (table, p, q, v)
for p in ("pinn", "nn_data_only", "srb_nominal", "srb_identified", "srb_true"):
    for q in ("v_rows", "w_rows"):
        v = m["force_response"][p][q]
        assert isinstance(v, float) and math.isfinite(v) and v >= 0, ("force_response", p, q, v)
assert m["force_response"]["srb_true"]["v_rows"] == 0.0 and m["force_response_reference"] == "srb_true"
assert m["form"] == "direct" and m["contact_inputs"] is False
assert m["one_step_predictions"] > 0 and m["rollouts"] > 0 and len(m["instances"]) == 1
# The SRB model without the payload is the worst one-step velocity predictor on the test payload.
assert m["one_step"]["srb_nominal"]["velocity_mps"] > m["one_step"]["srb_true"]["velocity_mps"]
print("ok   eval-model metrics.json")
PY
[ -s "$work/eval/summary.csv" ] && [ -s "$work/eval/rollout_steps.csv" ] || { echo "FAIL eval CSVs"; fails=$((fails + 1)); }

# A model whose weights are finite but overflow (every layer scaled by 1e150): its errors are
# null in metrics.json and empty fields in summary.csv and rollout_steps.csv, never inf/nan;
# the other predictors' figures stay numbers.
/usr/bin/python3 - "$work/m.h5" "$work/huge.h5" <<'PY' || { echo "FAIL writing the overflowing model"; fails=$((fails + 1)); }
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    net = f["network"]
    for l in range(int(net.attrs["layers"])):
        net["W%d" % l][...] = net["W%d" % l][...] * 1e150
PY
if ! "$PINNPC" eval-model --model "$work/huge.h5" --baseline "$work/m0.h5" --data "$work/d.h5" --out "$work/eval-huge" \
    --rollout-steps 4 > "$work/log" 2>&1; then
  echo "FAIL eval-model (overflow): $(cat "$work/log")"; fails=$((fails + 1))
fi
/usr/bin/python3 - "$work/eval-huge" <<'PY' || fails=$((fails + 1))
import csv, json, math, sys
d = sys.argv[1]
for name in ("summary.csv", "rollout_steps.csv"):
    text = open(d + "/" + name).read().lower()
    assert "inf" not in text and "nan" not in text, (name, text)
m = json.load(open(d + "/metrics.json"))
assert m["one_step"]["pinn"]["position_m"] is None, m["one_step"]["pinn"]
assert m["rollout4"]["pinn"]["velocity_mps"] is None, m["rollout4"]["pinn"]
assert isinstance(m["one_step"]["srb_true"]["position_m"], float)
rows = {(r["metric"], r["predictor"]): r for r in csv.DictReader(open(d + "/summary.csv"))}
assert rows[("one_step", "pinn")]["position_m"] == "" and rows[("rollout4", "pinn")]["velocity_mps"] == ""
assert math.isfinite(float(rows[("one_step", "nn_data_only")]["position_m"]))
assert math.isfinite(float(rows[("one_step", "srb_true")]["velocity_mps"]))
steps = [r for r in csv.DictReader(open(d + "/rollout_steps.csv")) if r["predictor"] == "pinn"]
assert len(steps) == 4 and all(r["position_m"] == "" for r in steps), steps
print("ok   eval-model with an overflowing model: null in metrics.json, empty CSV fields")
PY

[ "$fails" -eq 0 ] && echo "all passed" || echo "$fails failed"
exit "$fails"
