#!/usr/bin/env bash
# Writes tacksim's golden output set into a new directory OUT and prints one SHA-256 line a file:
# the runs, holds, polar, training, batches (scenario 3 over 1,000 seeds), a sweep and, when
# ../shared/real-logs is there, replays and a comparison of a real log. A change meant to leave the
# physics alone leaves every line the same:
#
#   bash scripts/golden.sh /tmp/before; (change, rebuild); bash scripts/golden.sh /tmp/after
#   diff /tmp/before/SHA256SUMS /tmp/after/SHA256SUMS
#
# TACKSIM=path/to/tacksim chooses the binary (default build/cli/tacksim).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 1 ] || { echo "usage: scripts/golden.sh OUT (a new directory)" >&2; exit 2; }
out=$1
[ -e "$out" ] && { echo "scripts/golden.sh: $out: already exists" >&2; exit 2; }
t=$(realpath "${TACKSIM:-build/cli/tacksim}")
src=$PWD
mkdir -p "$out"
cd "$out"  # outputs named relative to it, so that reports naming them read the same in any OUT
q() { "$t" "$@" >/dev/null 2>&1 || { echo "scripts/golden.sh: failed: tacksim $*" >&2; exit 1; }; }

s=$src/scenes
q run "$s/scenario3_c2f.yaml" --seed 0 --out run_s3
q run "$s/scenario2_coarse.yaml" --seed 3 --out run_s2
q run "$s/lab2019_fitted_scenario3.yaml" --seed 1 --out run_lab_s3
q hold "$s/testbed.yaml" --heading-deg 45 --duration-s 60 --seed 0 --out hold
q hold "$s/testbed.yaml" --heading-deg 45 --duration-s 60 --seed 0 --set pool.walls=false --out hold_open
q polar "$s/testbed.yaml" --out polar.csv
q train "$s/scenario3_c2f.yaml" --out policy_s3.yaml --log train_s3.csv
q batch "$s/scenario3_c2f.yaml" --seeds 1000 --jobs 2 --out batch_s3
q batch "$s/scenario2_coarse.yaml" --seeds 200 --jobs 2 --out batch_s2
q sweep "$s/scenario3_c2f.yaml" --set control.latency_s=0,0.2 --seeds 20 --jobs 2 --out sweep
logs=$src/../shared/real-logs
if [ -d "$logs" ]; then
  q replay "$logs/pool-2019-07121445.csv" --scene "$s/lab2019_fitted.yaml" --no-plot --out replay
  q replay "$logs/pool-2019-07121445.csv" --scene "$s/lab2019_fitted.yaml" --window-s 5 --jobs 2 --no-plot \
    --out replay_windows
  q compare --real "$logs/pool-2019-07121445.csv" --sim replay/sim/trajectory.csv --no-plot --out compare
fi
sums=$(find . -type f | LC_ALL=C sort | xargs sha256sum)
echo "$sums" > SHA256SUMS
echo "$sums"
