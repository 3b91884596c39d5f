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
  # GCC 12's runtime takes a malloc'd dynamic TLS block (the render module and its libraries are
  # dlopen'ed) that happens to start 16 bytes into a page for a pre-2.25 glibc one, records a
  # garbage range, and LeakSanitizer's tracer dies on it at exit ("Tracer caught signal 11";
  # google/sanitizers#1322, fixed in GCC 14). Not intercepting __tls_get_addr only stops dynamic
  # TLS being scanned for pointers. docs/robustness.md.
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
