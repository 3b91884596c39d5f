#!/usr/bin/env bash
# The whole test suite on a fresh machine: install what is missing, build, run every test.
# With --sanitize, the same under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
if [ "${1:-}" = "--sanitize" ]; then
  export BUILD_DIR=build-asan
  export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
  bash scripts/build.sh -DTACKSIM_SANITIZE=ON -DTACKSIM_BUILD_BENCHMARKS=OFF
else
  export BUILD_DIR=build
  bash scripts/build.sh
fi
cd "$BUILD_DIR"
ctest -j "$(nproc)" --output-on-failure
