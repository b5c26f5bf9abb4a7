#!/usr/bin/env bash
# The demo: runs the shipped demo scenario(s) with the built CLI and says where the outputs are.
set -euo pipefail
BUILD=${1:-build}
cd "$(dirname "$0")/.."
OUT=out/demo
mkdir -p "$OUT"
echo "demo: standing 10 s with a 100 kg payload"
"$BUILD/pinnpc" sim --scenario configs/scenarios/stand-100kg.yaml --out "$OUT/stand-100kg"
echo "demo: outputs in $OUT/stand-100kg (log.csv, metrics.json)"
