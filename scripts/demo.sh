#!/usr/bin/env bash
# The main job, end to end on a fresh machine: install what is missing, build, train the paper's
# scenario 3 (coarse-to-fine Q-learning around the obstacle), sail it closed-loop through the PID
# in the default testbed (gusty blower wind, seed 0) with a video of it, and draw a still of the run.
# With --no-build, the job alone on the tree already built in build/ (the documented-commands test).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" != "--no-build" ]; then
  bash scripts/install-deps.sh
  bash scripts/build.sh >/dev/null
fi
out=${OUT_DIR:-out}
tacksim=./build/cli/tacksim
rm -rf "$out/policy.yaml" "$out/train.csv" "$out/train.png" "$out/run" "$out/run.mp4" "$out/still.png" "$out/run.png"
mkdir -p "$out"
"$tacksim" train scenes/scenario3_c2f.yaml --out "$out/policy.yaml" --log "$out/train.csv" --plot >/dev/null
"$tacksim" run scenes/scenario3_c2f.yaml --policy "$out/policy.yaml" --seed 0 --out "$out/run" \
  --video "$out/run.mp4" --fps 30 >/dev/null
"$tacksim" render "$out/run/trajectory.csv" --scene scenes/scenario3_c2f.yaml --aa 2 --out "$out/still.png" >/dev/null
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
echo "  $out/train.png             the learning curve: collision and goal rates against episode"
echo "  $out/run.mp4               the run as an H.264 video (906x1280: the pool and its HUD), 30 frames per second of sim time"
echo "  $out/still.png             the whole run's trail over the pool (OSMesa, top camera)"
echo "  $out/run.png               the run over the pool map (matplotlib)"
