#!/usr/bin/env bash
# Runs one libFuzzer target of tests/fuzz under ASan and UBSan:
#   scripts/fuzz.sh TARGET SECONDS [RUNS]   TARGET: obj ply off stl pcd biovision npy npz manifest checkpoint_info
#                                           checkpoint_records checkpoint
# RUNS stops after that many executions (a soak: scripts/fuzz.sh npz 3600 1000000).
# Builds the sanitized build (build-sanitize/, or $TSTN_SANITIZE_BUILD_DIR) when needed, writes the
# seed corpora of valid files, and keeps each target's corpus between runs. An allocation above
# 256 MB, an input that runs over 10 s, a crash or any undefined behaviour stops the run, exit 1,
# with the input saved under build-sanitize/fuzz/artifacts/.
set -euo pipefail
[ $# -eq 2 ] || [ $# -eq 3 ] || { echo "usage: $0 TARGET SECONDS [RUNS]" >&2; exit 2; }
target=$1
seconds=$2
runs_limit=${3:--1}
case "$target" in obj|ply|off|stl|pcd|biovision|npy|npz|manifest|checkpoint_info|checkpoint_records|checkpoint) ;;
  *) echo "fuzz.sh: unknown target '$target' (obj ply off stl pcd biovision npy npz manifest checkpoint_info checkpoint_records checkpoint)" >&2; exit 2 ;;
esac
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: SECONDS must be a whole number, got '$seconds'" >&2; exit 2; }
[[ "$runs_limit" =~ ^(-1|[0-9]+)$ ]] || { echo "fuzz.sh: RUNS must be a whole number, got '$runs_limit'" >&2; exit 2; }

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TSTN_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTSTN_SANITIZE=ON > /dev/null
fi
cmake --build "$build" --target "fuzz_$target" fuzz_seeds fuzz_checkpoint_seeds > /dev/null

work="$build/fuzz"
# The seeds are remade whenever fuzz_seeds was rebuilt after them: a new target's seeds (pcd) were
# once missing from an older seed folder.
if [ ! -f "$work/seeds/.done" ] || [ "$build/tests/fuzz/fuzz_seeds" -nt "$work/seeds/.done" ] ||
   [ "$build/tests/fuzz/fuzz_checkpoint_seeds" -nt "$work/seeds/.done" ]; then
  rm -rf "$work/seeds"
  "$build/tests/fuzz/fuzz_seeds" "$work/seeds" > /dev/null
  ASAN_OPTIONS=detect_leaks=0 "$build/tests/fuzz/fuzz_checkpoint_seeds" "$work/seeds" > /dev/null
  touch "$work/seeds/.done"
fi
mkdir -p "$work/corpus/$target" "$work/artifacts"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export LSAN_OPTIONS="suppressions='$root/tests/fuzz/lsan.supp'"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The checkpoint target starts at about 730 MB (libtorch and its corpus under ASan) and reached 906 MB
# in a 5-minute run: its RSS limit is higher. A single allocation is held to 256 MB in every target.
rss_limit=1024
[ "$target" = checkpoint ] && rss_limit=2048
start=$(date +%s)
"$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -runs="$runs_limit" -timeout=10 -malloc_limit_mb=256 -rss_limit_mb="$rss_limit" \
  -print_final_stats=1 -artifact_prefix="$work/artifacts/$target-" "$work/corpus/$target" "$work/seeds/$target" \
  2> "$work/$target.log" || { tail -40 "$work/$target.log" >&2; echo "fuzz.sh: $target found a failure (log: $work/$target.log)" >&2; exit 1; }
runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$target.log" | grep -o '[0-9]*$' || echo "?")
peak=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$work/$target.log" | grep -o '[0-9]*$' || echo "?")
echo "fuzz $target: $runs runs in $(( $(date +%s) - start )) s, peak RSS $peak MB, no failure (corpus $work/corpus/$target)"
