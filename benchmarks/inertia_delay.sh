#!/usr/bin/env bash
# The inertia-and-delay experiment: scenario 3 sailed by its trained table over boat inertia
# scale {0.5, 1, 2, 4} x command latency {0, 0.1, 0.2, 0.4} s, SEEDS seeds each (default 200),
# with a heatmap of the goal-or-adjacent rate and one of the collision rate. Results go to
# OUT (default out/inertia_delay); SCENE (default scenes/scenario3_c2f.yaml) is the boat and pool,
# scenes/lab2019_fitted_scenario3.yaml for the boat fitted to the real logs. docs/results.md
# discusses them.
#   bash benchmarks/inertia_delay.sh [SEEDS] [OUT] [SCENE]
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-200}
out=${2:-out/inertia_delay}
scene=${3:-scenes/scenario3_c2f.yaml}
tacksim=${TACKSIM:-build/cli/tacksim}
rm -rf "$out"
"$tacksim" sweep "$scene" \
  --set boat.inertia_scale=0.5,1,2,4 --set control.latency_s=0,0.1,0.2,0.4 \
  --seeds "$seeds" --plot --out "$out"
"$tacksim" plot heatmap "$out/sweep.csv" --metric collision_rate --out "$out/collision.png" >/dev/null
echo "$out/sweep.csv  $out/sweep.png (goal or adjacent)  $out/collision.png"
