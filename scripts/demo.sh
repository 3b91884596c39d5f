#!/usr/bin/env bash
# The main job, end to end on a fresh machine: install what is missing, build, then hold 45° off
# the wind in the default testbed scene and draw the boat's polar in open water.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
out=${OUT_DIR:-out}
rm -rf "$out/hold" "$out/polar.csv"
./build/cli/tacksim hold scenes/testbed.yaml --heading-deg 45 --duration-s 20 --seed 0 --out "$out/hold" >/dev/null
./build/cli/tacksim polar scenes/open_water.yaml --wind-speed 3 --step-deg 5 --out "$out/polar.csv" >/dev/null
echo "outputs:"
echo "  $out/hold/trajectory.csv   the 20 s run, one row every 25 ms"
echo "  $out/hold/summary.json     outcome, heading RMS, clearance, provenance"
echo "  $out/polar.csv             speed, heel and leeway against true wind angle"
