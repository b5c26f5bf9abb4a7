#!/usr/bin/env bash
# The demo: runs the shipped demo scenarios with the built CLI, draws the tracking figure and
# says where the outputs are. Usage: scripts/demo.sh [BUILD_DIR]
set -euo pipefail
BUILD=${1:-build}
cd "$(dirname "$0")/.."
OUT=out/demo
mkdir -p "$OUT"

echo "demo: standing 10 s with a 100 kg payload (stand controller)"
"$BUILD/pinnpc" sim --scenario configs/scenarios/stand-100kg.yaml --out "$OUT/stand-100kg"

echo "demo: trotting 10 s at 0.2 m/s with a 50 kg payload (convex MPC, payload unknown to it)"
"$BUILD/pinnpc" sim --scenario configs/scenarios/trot-50kg.yaml --out "$OUT/trot-50kg"
/usr/bin/python3 scripts/plot_run.py "$OUT/trot-50kg/log.csv" "$OUT/trot-50kg/tracking.png"

echo "demo: OPI-PINNPC (the paper's method) and ACQL (its baseline), 50 kg unknown: identification, then 10 s of trot"
"$BUILD/pinnpc" sim --scenario configs/scenarios/opi-pinnpc-50kg.yaml --out "$OUT/opi-pinnpc-50kg"
/usr/bin/python3 scripts/plot_run.py "$OUT/opi-pinnpc-50kg/log.csv" "$OUT/opi-pinnpc-50kg/tracking.png"
"$BUILD/pinnpc" sim --scenario configs/scenarios/acql-50kg.yaml --out "$OUT/acql-50kg"
/usr/bin/python3 scripts/plot_run.py "$OUT/acql-50kg/log.csv" "$OUT/acql-50kg/tracking.png"

echo "demo: outputs"
echo "  $OUT/stand-100kg/{log.csv,metrics.json}"
echo "  $OUT/trot-50kg/{log.csv,metrics.json,tracking.png}"
echo "  $OUT/opi-pinnpc-50kg/{log.csv,metrics.json,tracking.png}"
echo "  $OUT/acql-50kg/{log.csv,metrics.json,tracking.png}"
