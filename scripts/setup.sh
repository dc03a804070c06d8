#!/usr/bin/env bash
# Sets up tstn on a Debian 12 machine and runs it:
#   scripts/setup.sh demo   install the Debian packages, build Release in build/, run `tstn demo`
#   scripts/setup.sh test   the same setup, then the whole test suite with ctest, and the suites
#                           without libtorch and the checkpoint loader under ASan and UBSan with
#                           30 s of each fuzz target
#   scripts/setup.sh build  the setup alone
# Idempotent: installed packages are skipped and the build is incremental.
set -euo pipefail

mode="${1:-demo}"
case "$mode" in demo|test|build) ;; *) echo "usage: $0 demo|test|build" >&2; exit 2 ;; esac

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TSTN_BUILD_DIR:-$root/build}"

# Every dependency comes from Debian 12. libopenblas0-pthread matters: without it libtorch runs on
# the reference netlib BLAS, about ten times slower (docs/design.md). libgloo-dev holds the headers of the
# Gloo transport behind libtorch's c10d process groups (data-parallel training). GNU time measures
# the peak memory of the commands the benchmarks run (tstn bench transfer, startup). pybind11,
# Python's headers and numpy build the Python module (plugin/python, docs/python.md).
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libtorch-dev libopenblas0-pthread libgloo-dev
  libcgal-dev libpcl-dev libflann-dev libboost-program-options-dev
  nlohmann-json3-dev zlib1g-dev libpng-dev libgif-dev libtinygltf-dev
  libgtest-dev libgmock-dev time python3
  pybind11-dev python3-dev python3-numpy
  clang libclang-rt-14-dev
)
# The test command also runs the PyTorch twin of `tstn bench network --twin`, which checks that the
# C++ network has the twin's architecture (scripts/test_bench.sh). It is a yardstick, never a
# dependency of tstn. pytest runs the Python module's tests (tests/plugin/python).
[ "$mode" = test ] && packages+=(python3-torch python3-pytest)
# The test command also checks the .glb that tstn writes with Khronos's glTF-Validator, from npm
# (scripts/test_formats.sh); node and npm come from Debian where the machine has no node of its own.
if [ "$mode" = test ] && ! command -v npm >/dev/null; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: run as root or install sudo" >&2; exit 1; }
    sudo=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} Debian packages are installed"
fi

jobs="$(nproc)"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"

case "$mode" in
  demo) "$build/plugin/tstn" demo --out "$root/tstn-demo" ;;
  test)
    # Without the npm registry the glTF check is skipped, except under TSTN_CI=1 where it fails.
    if [ ! -f "$build/npm/node_modules/gltf-validator/index.js" ]; then
      npm install --prefix "$build/npm" --no-audit --no-fund --loglevel=error gltf-validator@2.0.0-dev.3.10 ||
        echo "setup: could not install gltf-validator from npm; scripts/test_formats.sh will skip its check" >&2
    fi
    ctest --test-dir "$build" --output-on-failure -j "$jobs"
    # The suites without libtorch again under ASan and UBSan, and 30 s of each fuzz target.
    "$root/scripts/sanitize.sh" 30
    ;;
  build) ;;
esac
