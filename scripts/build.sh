#!/usr/bin/env bash
# Configures and builds tacksim into BUILD_DIR (default build/) with warnings as errors.
# Extra arguments go to cmake's configure step (e.g. -DTACKSIM_SANITIZE=ON).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DTACKSIM_WERROR=ON "$@" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
