#!/usr/bin/env bash
# The suites without libtorch (geometry, evaluation, the CGAL and PCL adapters) and the network model
# library built with clang under AddressSanitizer and UndefinedBehaviorSanitizer, the suites run,
# then every fuzz target for a while:
#   scripts/sanitize.sh [FUZZ_SECONDS]      (default 30 a target; 0 skips fuzzing)
# Build folder: build-sanitize/ (or $TSTN_SANITIZE_BUILD_DIR). scripts/setup.sh test runs this.
set -euo pipefail
seconds="${1:-30}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TSTN_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
export TSTN_SANITIZE_BUILD_DIR="$build"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTSTN_SANITIZE=ON > /dev/null
cmake --build "$build" -j "$(nproc)"
# One fit only under the sanitizers (issue 30): under ASan each fit took 112 to 464 s, and the eight
# left out here 1,526 s of the suite's 1,790. They run in the plain build's ctest. The one kept,
# FitTemplate.CleanRemeshedScanGivesTheTrueVerticesBack, goes through every stage of fit_template on
# a clean Y-up mesh; clouds without normals, Z-up scans, holes and the poor-fit flag are not run here.
unsanitized_fits='^(FitMakeHuman\.RemeshedScanOfAPosedBody|FitTemplate\.(NoisyScanWithHolesStaysWithinEightMillimetres|PointCloudWithoutNormalsStaysWithinEightMillimetres|ZUpScanIsFoundUpright|NonrigidIcpFitsWhatTheShapeSpaceCannot|ABoxIsFlaggedPoorNotPassedOff)|CgalAdapter\.FitsTheTemplateToASurfaceMeshScan|PclAdapter\.FitsTheTemplateToAPointCloudAndDropsInvalidPoints)$'
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -E "$unsanitized_fits"
if [ "$seconds" -gt 0 ]; then
  for target in obj ply off stl pcd biovision npy npz manifest checkpoint_info checkpoint_records checkpoint; do
    "$root/scripts/fuzz.sh" "$target" "$seconds"
  done
fi
