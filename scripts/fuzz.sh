#!/usr/bin/env bash
# The libFuzzer harnesses (fuzz/): built with clang under ASan and UBSan into build-fuzz/, each
# run from its seeds (fuzz/corpus/HARNESS/, and scenes/ and examples/data/). Without an argument:
# a short fixed run of each (FUZZ_RUNS inputs, default 4000, the Q-table's 3/8 of that; seed 1),
# about 30 s in all, as the test command runs them. With SECONDS: that long per harness (the
# campaign: bash scripts/fuzz.sh 1800).
# A failing input is left in build-fuzz/crashes/HARNESS/: add it to fuzz/corpus/HARNESS/ and fix
# the reader; the corpus test (tests/fuzz/) then keeps it fixed.
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
dir=${FUZZ_BUILD_DIR:-build-fuzz}
CXX=clang++-14 cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTACKSIM_FUZZ=ON -DTACKSIM_WERROR=ON >/dev/null
cmake --build "$dir" -j "$(nproc)" --target fuzz_scene fuzz_log fuzz_qtable fuzz_runs_csv fuzz_manifest fuzz_command_line fuzz_live_message >/dev/null
seconds=${1:-0}
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export ASAN_OPTIONS="intercept_tls_get_addr=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"  # as scripts/test.sh says
for h in scene log qtable runs_csv manifest command_line live_message; do
  work="$dir/corpus/$h" crashes="$dir/crashes/$h"
  mkdir -p "$work" "$crashes"
  seeds=("fuzz/corpus/$h")
  if [ "$h" = scene ]; then seeds+=(scenes); fi
  if [ "$h" = log ] || [ "$h" = manifest ]; then seeds+=(examples/data); fi
  runs=${FUZZ_RUNS:-4000}
  if [ "$h" = qtable ]; then runs=$((runs * 3 / 8)); fi  # a table is 25 kB of YAML: ten times slower an input
  if [ "$h" = manifest ]; then runs=$((runs / 4)); fi    # a manifest loads its scenes
  if [ "$seconds" -gt 0 ]; then limit=(-max_total_time="$seconds"); else limit=(-runs="$runs" -seed=1); fi
  log="$dir/fuzz_$h.log"
  if ! "$dir/fuzz/fuzz_$h" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$crashes/" "$work" "${seeds[@]}" > "$log" 2>&1; then
    tail -n 40 "$log"
    echo "fuzz_$h: FAILED; the input is in $crashes/" >&2
    exit 1
  fi
  done_line=$(grep -E "^#[0-9]+.*DONE" "$log" | tail -n 1 || true)
  execs=$(grep -E "stat::average_exec_per_sec" "$log" | awk '{print $2}')
  echo "fuzz_$h: ${done_line:-done} (${execs:-?} execs/s)"
done
