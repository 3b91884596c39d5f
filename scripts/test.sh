#!/usr/bin/env bash
# The whole test suite on a fresh machine: install what is missing, build, run every test, then a
# short fixed run of each fuzz harness (scripts/fuzz.sh). With --sanitize, the suite again under
# AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
if [ "${1:-}" = "--sanitize" ]; then
  export BUILD_DIR=build-asan
  export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
  # GCC 12's __tls_get_addr interceptor can make LeakSanitizer's tracer crash at the exit of a run
  # that dlopened the render module (google/sanitizers#1322): docs/robustness.md says why and what it costs.
  export ASAN_OPTIONS="intercept_tls_get_addr=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
  bash scripts/build.sh -DTACKSIM_SANITIZE=ON -DTACKSIM_BUILD_BENCHMARKS=OFF
else
  export BUILD_DIR=build
  bash scripts/build.sh
fi
(cd "$BUILD_DIR" && ctest -j "$(nproc)" --output-on-failure)
# the fuzz harnesses, a short fixed run each (the plain pass only: they carry their own sanitizers).
if [ "${1:-}" != "--sanitize" ]; then
  bash scripts/fuzz.sh
fi
