#!/usr/bin/env bash
# The main job, end to end on a fresh machine: install what is missing, build, train the paper's
# scenario 3 (coarse-to-fine Q-learning around the obstacle), sail it closed-loop through the PID
# in the default testbed (gusty blower wind, seed 0), and draw the run over the pool.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
out=${OUT_DIR:-out}
tacksim=./build/cli/tacksim
rm -rf "$out/policy.yaml" "$out/train.csv" "$out/run" "$out/run.png"
mkdir -p "$out"
"$tacksim" train scenes/scenario3_c2f.yaml --out "$out/policy.yaml" --log "$out/train.csv" >/dev/null
"$tacksim" run scenes/scenario3_c2f.yaml --policy "$out/policy.yaml" --seed 0 --out "$out/run" >/dev/null
"$tacksim" plot trajectories "$out/run/trajectory.csv" --scene scenes/scenario3_c2f.yaml --out "$out/run.png" >/dev/null
/usr/bin/python3 - "$out/run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"scenario 3, seed 0: {s['outcome']} after {s['time_s']:.1f} s, {s['tacks']} tacks, "
      f"min clearance {s['min_clearance_m']:.3f} m, {s['fine_entries']} fine-stage entries")
PY
echo "outputs:"
echo "  $out/policy.yaml           the trained Q-tables (coarse and fine), with the maze hash"
echo "  $out/train.csv             per training episode: steps, outcome, rolling collision and goal rates"
echo "  $out/run/trajectory.csv    the closed-loop run, one row every 25 ms"
echo "  $out/run/summary.json      outcome, tacks, fine-stage time, clearance, provenance"
echo "  $out/run.png               the run over the pool"
