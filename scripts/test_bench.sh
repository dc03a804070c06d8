#!/usr/bin/env bash
# The benchmark suites' machine-readable output, at toy sizes (figures, not pass/fail timings):
#   scripts/test_bench.sh PATH/TO/tstn WORK_DIR
# - `bench network --json` reports median, min and max of the timed runs and the warm-up count;
# - with python3-torch (setup.sh test installs it), the PyTorch twin runs beside it and has the C++
#   network's parameter count (the same architecture); without it, the bench says how to install it
#   and goes on;
# - `bench transfer --json` times every method's transfer and one evaluate column as children, and
#   `bench startup --json` the light commands; `bench python --json` the Python module's figures;
# - `bench fitting --json`, without the shared data, fits the procedural body to its three known-answer
#   scans within 8 mm and compares transfers from the fitted and the true identity (within 5 mm);
# - bad options get an error that names them.
set -euo pipefail
tstn="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "test_bench.sh: $*" >&2; exit 1; }
has() { grep -Eq "$1" "$2" || fail "no '$1' in $2: $(head -c 3000 "$2")"; }

"$tstn" bench network --vertices 500 --widths 64 --repeats 2 --warmup 1 --threads 1 --twin --json > "$work/network.json"
has '"median_ms"' "$work/network.json"
has '"min_ms"' "$work/network.json"
has '"warmup": 1' "$work/network.json"
has '"N500_width64"' "$work/network.json"
if python3 -c 'import torch' 2>/dev/null || /usr/bin/python3 -c 'import torch' 2>/dev/null; then
  has '"twin_same_parameters": true' "$work/network.json"
  has '"twin_step_ratio"' "$work/network.json"
else
  # CI (TSTN_CI=1) installs python3-torch: there the twin must run.
  [ "${TSTN_CI:-}" != 1 ] || fail "TSTN_CI=1 but no python3 has torch: the twin's architecture check did not run"
  has '"twin_skipped": ".*apt-get install python3-torch' "$work/network.json"
fi
# A Python without torch: the twin column is skipped with the way to get it, the figures stay.
"$tstn" bench network --vertices 500 --widths 64 --repeats 1 --warmup 0 --threads 1 --twin --python /bin/false > "$work/skip.txt"
has 'PyTorch twin: skipped.*apt-get install python3-torch' "$work/skip.txt"
has 'inference, a window' "$work/skip.txt"

"$tstn" bench transfer --sizes 600 --frames 12 --threads 1 --json > "$work/transfer.json"
for key in transfer_tstn transfer_npt transfer_dt transfer_cpst evaluate_column peak_rss_mib; do has "\"$key\"" "$work/transfer.json"; done

"$tstn" bench startup --repeats 3 --json > "$work/startup.json"
for key in version info compare transfer_pose_copy transfer_dt peak_rss_mib median_ms; do has "\"$key\"" "$work/startup.json"; done

"$tstn" bench fitting --data "$work/no-data" --sizes 600 --repeats 1 --json > "$work/fitting.json" 2> "$work/fitting.err"
for key in makehuman_skipped procedural_600 clean noise_holes cloud rmsd_mm scan_to_template_p95_mm from_fit_mm ratio; do
  has "\"$key\"" "$work/fitting.json"
done
# The figures are held to what the fitting tests hold a fit to (issue 30: a fit 50 mm off passed):
# each scan within 8 mm RMSD of the truth and not flagged poor, and dt from the fitted identity
# within 5 mm of dt from the true one (1.3, 2.0, 2.0 and 1.2 mm when written).
python3 - "$work/fitting.json" <<'PY' || fail "bench fitting's figures are out of bounds: $(head -c 3000 "$work/fitting.json")"
import json, sys
figures = json.load(open(sys.argv[1]))["figures"]["procedural_600"]
for scan in ("clean", "noise_holes", "cloud"):
    if not (figures[scan]["rmsd_mm"] < 8 and not figures[scan]["poor"]):
        sys.exit(f"{scan}: {figures[scan]}")
if not figures["transfer"]["dt"]["from_fit_mm"] < 5:
    sys.exit(f"transfer: {figures['transfer']}")
PY

# The Python module's figures, at a toy length: import without libtorch, a round trip, and dt from
# Python against the C++ call, each figure a number (issue 32's targets are docs/python.md's).
"$tstn" bench python --data "$work/no-data" --frames 60 --repeats 1 --json > "$work/python.json"
/usr/bin/python3 - "$work/python.json" <<'PY' || fail "bench python's figures: $(head -c 3000 "$work/python.json")"
import json, math, sys
f = json.load(open(sys.argv[1]))["figures"]
assert f["import_loads_libtorch"] is False, f
for key in ("import_ms", "numpy_import_ms", "round_trip_ms", "dt_cpp_s", "dt_python_s", "dt_python_over_cpp"):
    assert isinstance(f[key], (int, float)) and math.isfinite(f[key]) and f[key] > 0, (key, f)
assert f["round_trip_vertices"] > 10000 and f["frames"] == 60, f
PY

set +e
"$tstn" bench network --vertices 2 2> "$work/bad.txt"; bad=$?
set -e
[ "$bad" -ne 0 ] || fail "--vertices 2 was accepted"
has 'vertices' "$work/bad.txt"
echo "test_bench.sh: ok"
