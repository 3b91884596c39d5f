#!/usr/bin/env bash
# Installs, from Debian's packages, whatever of tacksim's build and test dependencies this machine
# lacks. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git   # compiler and build
  libbullet-dev                          # rigid-body physics (bullet-float64.pc: double precision)
  libeigen3-dev                          # vectors and rotations in the models
  libyaml-cpp-dev                        # scene and boat files
  nlohmann-json3-dev                     # summary.json and the resolved-scene hash input
  libcli11-dev                           # command-line parsing
  libssl-dev                             # SHA-256 of the resolved scene (libcrypto)
  libnlopt-cxx-dev                       # tacksim fit: derivative-free optimisation (NLopt, nlopt.hpp)
  libzmq3-dev cppzmq-dev python3-zmq     # tacksim serve: ZeroMQ sockets (C library, zmq.hpp; Python's pyzmq for tacksim.remote)
  libgtest-dev libgmock-dev              # the test suite
  libbenchmark-dev                       # benchmarks/
  libopenmpi-dev openmpi-bin             # tacksim batch under mpirun (Open MPI), and its test
  python3-matplotlib                     # tools/tacksim_plot.py: heatmaps, learning curves, overlays
  python3-openpyxl                       # tools/import_lab_logs.py: the lab's Excel logs to CSV
  python3-dev pybind11-dev python3-numpy # python/: import tacksim (the module, its arrays)
  python3-pytest                         # tests/python/: the module's tests
  python3-torch                          # examples/deep_baseline.py: the deep baseline's network (a smoke run in the tests)
  clang-14 libclang-rt-14-dev            # scripts/fuzz.sh: libFuzzer harnesses under ASan and UBSan
  libosmesa6-dev                         # render/: off-screen OpenGL in software (no display, no GPU)
  libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev  # PNG frames and H.264 video
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
