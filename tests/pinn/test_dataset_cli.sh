#!/usr/bin/env bash
# pinnpc datagen | data merge | data check from the command line: bad input gives one line
# "error: FILE: FIELD: …" and exit code 2 with nothing written; a small run, its shards and
# the merge give byte-identical files. Usage: test_dataset_cli.sh PINNPC_BINARY (repo root).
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

# A small config: standing robot, payload truth as ω̂, no MPC (fast).
cat > "$work/small.yaml" <<'YAML'
robot: models/kirin/kirin.xml
seed: 3
instances: 3
duration: 0.5
payload: {mass: [25.0, 100.0], com_offset_xy: [-0.05, 0.05]}
identification: {method: truth}
controller: {name: stand, mass_model: true}
excitation: {pushes: 1, push_margin: 0.1}
YAML

expect_error missing-config "error: $work/none.yaml: file not found" \
  "$PINNPC" datagen --config "$work/none.yaml" --out "$work/x.h5"
sed 's/instances: 3/instances: -1/' "$work/small.yaml" > "$work/bad.yaml"
expect_error bad-count "error: $work/bad.yaml: instances: expected a count in [1, 100000], got -1" \
  "$PINNPC" datagen --config "$work/bad.yaml" --out "$work/x.h5"
sed 's/push_margin: 0.1}/push_margin: 0.1, force_dither: {amplitude: 20, bandwidth: 600}}/' "$work/small.yaml" > "$work/bad-dither.yaml"
expect_error bad-dither-bandwidth "error: $work/bad-dither.yaml: excitation.force_dither.bandwidth: expected a bandwidth in (0, 500) Hz (below the Nyquist frequency of the 1000 Hz control rate), got 600" \
  "$PINNPC" datagen --config "$work/bad-dither.yaml" --out "$work/x.h5"
sed 's/push_margin: 0.1}/push_margin: 0.1, force_dither: {amplitude: -1}}/' "$work/small.yaml" > "$work/bad-amp.yaml"
expect_error bad-dither-amplitude "error: $work/bad-amp.yaml: excitation.force_dither.amplitude: expected amplitudes in [0, 1000] N, got -1" \
  "$PINNPC" datagen --config "$work/bad-amp.yaml" --out "$work/x.h5"
expect_error bad-shard "error: --shard: expected i/n with 0 <= i < n, got '3/2'" \
  "$PINNPC" datagen --config "$work/small.yaml" --out "$work/x.h5" --shard 3/2
[ -e "$work/x.h5" ] && { echo "FAIL: a failed datagen wrote its output"; fails=$((fails + 1)); }

echo "not hdf5" > "$work/text.h5"
expect_error merge-text "error: $work/text.h5: expected an HDF5 file" \
  "$PINNPC" data merge "$work/text.h5" --out "$work/m.h5"
expect_error merge-missing "error: $work/gone.h5: file not found" \
  "$PINNPC" data merge "$work/gone.h5" --out "$work/m.h5"
expect_error check-missing "error: $work/gone.h5: file not found" \
  "$PINNPC" data check "$work/gone.h5" --out "$work/check"

# A good run, two shards and their merge.
if "$PINNPC" datagen --config "$work/small.yaml" --out "$work/full.h5" --threads 2 --no-progress > /dev/null &&
   "$PINNPC" datagen --config "$work/small.yaml" --out "$work/s0.h5" --shard 0/2 --no-progress > /dev/null &&
   "$PINNPC" datagen --config "$work/small.yaml" --out "$work/s1.h5" --shard 1/2 --no-progress > /dev/null &&
   "$PINNPC" data merge "$work/s1.h5" "$work/s0.h5" --out "$work/merged.h5" > /dev/null &&
   cmp -s "$work/full.h5" "$work/merged.h5" && [ -s "$work/full.metrics.json" ] && [ -s "$work/merged.metrics.json" ]; then
  echo "ok   datagen, shards and merge: byte-identical, metrics written"
else
  echo "FAIL datagen/merge"; fails=$((fails + 1))
fi
expect_error merge-incomplete "expected all 3 instances of the run, missing 1 (1)" \
  "$PINNPC" data merge "$work/s0.h5" --out "$work/m.h5"
[ -e "$work/m.h5" ] && { echo "FAIL: a failed merge wrote its output"; fails=$((fails + 1)); }
if "$PINNPC" data check "$work/full.h5" --out "$work/check" > /dev/null && grep -q '"v_mps"' "$work/check/metrics.json"; then
  echo "ok   data check: metrics written"
else
  echo "FAIL data check"; fails=$((fails + 1))
fi
exit $((fails > 0))
