#!/usr/bin/env bash
# Instruction counts (callgrind) of the figures BENCHMARKS.md gives beside its times: the load of
# the machine does not move them, so two builds can be compared across days.
#
#   bash benchmarks/instructions.sh [BUILD_DIR]      (default build/, a Release build)
#
# hold_episode   one 60 s heading hold, walls off (14,400 steps at 240 Hz), construction to outcome
# bare_steps     as many steps of one free body in a plain Bullet world, in the same process
# closed_loop    scenario 3 sailed by its trained table, seeds 0..9, as a batch sails them
# closed_fast    the same with physics.preset=fast (120 Hz)
# hold_process   the whole `tacksim hold ... --set pool.walls=false` process, trajectory.csv included
# batch_process  the whole `tacksim batch scenes/scenario3_c2f.yaml --seeds 100 --jobs 1` process
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
command -v valgrind >/dev/null || { echo "instructions.sh: needs valgrind (apt-get install valgrind)" >&2; exit 2; }
for f in "$build/benchmarks/count_instructions" "$build/cli/tacksim"; do
  [ -x "$f" ] || { echo "instructions.sh: $f: not built (cmake --build $build)" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# callgrind's total over what it collected: the events line of its output file.
count() {  # count NAME [callgrind options --] COMMAND...
  local name=$1; shift
  valgrind --tool=callgrind --callgrind-out-file="$work/$name.out" "$@" >"$work/$name.log" 2>&1 ||
    { echo "instructions.sh: $name failed:" >&2; tail -5 "$work/$name.log" >&2; exit 1; }
  awk '/^(summary|totals):/ {print $2; exit}' "$work/$name.out"
}
phase() {  # phase NAME FUNCTION MODE: only the instructions inside FUNCTION
  count "$1" --collect-atstart=no "--toggle-collect=$2" "$build/benchmarks/count_instructions" "$3"
}

hold=$(phase hold_episode 'tacksim::CountHoldEpisode*' hold)
bare=$(phase bare_steps 'tacksim::CountBareSteps*' hold)
closed=$(phase closed_loop 'tacksim::CountClosedLoopEpisodes*' closed-loop)
read -r _ _ _ closed_steps _ closed_sim _ < <("$build/benchmarks/count_instructions" closed-loop | tr -d ',')
fast=$(count closed_fast --collect-atstart=no '--toggle-collect=tacksim::CountClosedLoopEpisodes*' \
  "$build/benchmarks/count_instructions" closed-loop physics.preset=fast)
read -r _ _ _ fast_steps _ fast_sim _ < <("$build/benchmarks/count_instructions" closed-loop physics.preset=fast | tr -d ',')
hold_process=$(count hold_process "$build/cli/tacksim" hold scenes/testbed.yaml --heading-deg 45 --duration-s 60 \
  --seed 0 --set pool.walls=false --out "$work/hold")
batch_process=$(count batch_process "$build/cli/tacksim" batch scenes/scenario3_c2f.yaml --seeds 100 --jobs 1 \
  --out "$work/batch")

awk -v hold="$hold" -v bare="$bare" -v closed="$closed" -v cs="$closed_steps" -v csim="$closed_sim" \
    -v fast="$fast" -v fs="$fast_steps" -v fsim="$fast_sim" \
    -v hp="$hold_process" -v bp="$batch_process" 'BEGIN {
  printf "%-15s %15s  %s\n", "figure", "instructions", "derived"
  printf "%-15s %15.0f  %.0f a step, %.3fx the bare steps\n", "hold_episode", hold, hold / 14400, hold / bare
  printf "%-15s %15.0f  %.0f a step\n", "bare_steps", bare, bare / 14400
  printf "%-15s %15.0f  %.0f a step, %.3f M per simulated second (%.0f steps, %.1f s)\n", "closed_loop", closed,
         closed / cs, closed / csim / 1e6, cs, csim
  printf "%-15s %15.0f  %.0f a step, %.3f M per simulated second (%.0f steps, %.1f s)\n", "closed_fast", fast,
         fast / fs, fast / fsim / 1e6, fs, fsim
  printf "%-15s %15.0f\n", "hold_process", hp
  printf "%-15s %15.0f  %.0f an episode\n", "batch_process", bp, bp / 100
}'
