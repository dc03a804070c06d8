#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds examples/ against the installed package (as a
# consumer would, with find_package(tstn CONFIG)), and runs them on data made by the installed tstn
# binary: cgal_pipeline and pcl_pipeline transfer, fit_scan fits a remeshed scan first. Usage:
# scripts/test_install.sh BUILD_DIR [WORK_DIR]. Run by ctest (label install) and so by the README's
# test command.
set -euo pipefail
build=$(cd "$1" && pwd)
source_dir=$(cd "$(dirname "$0")/.." && pwd)
work=${2:-$(mktemp -d)}
mkdir -p "$work"
prefix="$work/prefix"
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
tstn="$prefix/bin/tstn"
"$tstn" --version

# A source body, a thinner target body, the source moving and the target moving (the truth).
body=procedural:600
"$tstn" body --body "$body" --out "$work/source_rest.off" -q
"$tstn" body --body "$body" --beta 0,0,0,0,0,-1.2 --out "$work/identity.off" -q
"$tstn" animate --body "$body" --motion wave --seconds 0.3 --out "$work/motion" --frame-pattern frame_%04d.off -q
"$tstn" animate --body "$body" --beta 0,0,0,0,0,-1.2 --motion wave --seconds 0.3 --out "$work/truth" \
  --frame-pattern frame_%04d.off -q

for example in cgal_pipeline pcl_pipeline fit_scan; do
  cmake -S "$source_dir/examples/$example" -B "$work/build-$example" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure-$example.log"
  cmake --build "$work/build-$example" > "$work/build-$example.log"
done
rm -rf "$work"/out-*  # a fixed work folder (ctest's) keeps the last run's outputs
# Each example's figures are held to bounds, and the two adapters' dt results to each other (issue 30:
# the checks once counted files, and accepted cpst's success and failure alike).
"$work/build-cgal_pipeline/cgal_pipeline" dt "$work/identity.off" "$work/source_rest.off" "$work/motion" \
  "$work/truth" "$work/out-cgal" | tee "$work/cgal.log"
hausdorff=$(sed -n 's/^dt: [0-9]* frames, worst Hausdorff \([0-9.e+-]*\) m,.*$/\1/p' "$work/cgal.log")
awk -v h="$hausdorff" 'BEGIN { exit !(h != "" && h < 0.005) }' ||
  { echo "cgal_pipeline: worst Hausdorff '$hausdorff' m, expected under 0.005 (2.4 mm when written)" >&2; exit 1; }
status=0
"$work/build-pcl_pipeline/pcl_pipeline" cpst "$work/identity.off" "$work/source_rest.off" "$work/motion" \
  "$work/out-cpst" 2> "$work/cpst.err" || status=$?
# cpst needs body parts, which plain meshes lack: a clear error (exit 1) is the expected answer here.
test "$status" -eq 1 || { echo "pcl_pipeline cpst: exit $status, expected 1" >&2; cat "$work/cpst.err" >&2; exit 1; }
grep -q 'body parts' "$work/cpst.err" || { echo "pcl_pipeline cpst: the error does not name body parts:" >&2; cat "$work/cpst.err" >&2; exit 1; }
test ! -e "$work/out-cpst" || { echo "pcl_pipeline cpst: a refused transfer left $work/out-cpst" >&2; exit 1; }
"$work/build-pcl_pipeline/pcl_pipeline" dt "$work/identity.off" "$work/source_rest.off" "$work/motion" "$work/out-pcl"
"$tstn" compare "$work/out-pcl" "$work/out-cgal" --max-rmsd 1e-6 -q ||
  { echo "pcl_pipeline and cgal_pipeline disagree on dt (RMSD over 1e-6 m)" >&2; exit 1; }
# The identity remeshed (another topology), fitted, then moved: within 5 mm of the truth every frame (1.3 mm when written).
"$work/build-fit_scan/fit_scan" "$body" "$work/identity.off" "$work/motion" "$work/truth" "$work/out-fit" | tee "$work/fit_scan.log"
worst=$(sed -n 's/^dt on the fitted scan: .* worst RMSD \([0-9.]*\) mm$/\1/p' "$work/fit_scan.log")
awk -v w="$worst" 'BEGIN { exit !(w != "" && w < 5) }' || { echo "fit_scan: worst RMSD '$worst' mm, expected under 5" >&2; exit 1; }
for out in out-fit out-cgal out-pcl; do
  test "$(ls "$work/$out" | wc -l)" -eq "$(ls "$work/motion" | wc -l)" || { echo "$out: not one frame per motion frame" >&2; exit 1; }
done
# The installed Python module, from the prefix alone: it imports without libtorch and transfers, and
# agrees with the installed tstn.
python=$(sed -n 's/^Python_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt")
pydir=$(sed -n 's/^TSTN_PYTHON_INSTALL_DIR:[A-Z]*=//p' "$build/CMakeCache.txt")
if [ -n "$python" ] && [ -n "$pydir" ]; then
  "$tstn" transfer --method dt --identity "$work/identity.off" --source-rest "$work/source_rest.off" \
    --motion "$work/motion" --out "$work/out-cli" -q
  PYTHONPATH="$prefix/$pydir" "$python" - "$work" <<'PY'
import sys
import tstn
work = sys.argv[1]
assert tstn.__file__.startswith(work), tstn.__file__
assert not any("libtorch" in line for line in open("/proc/self/maps")), "import tstn loaded libtorch"
out = tstn.transfer(work + "/identity.off", work + "/motion", "dt", source_rest=work + "/source_rest.off")
check = tstn.compare(out, work + "/out-cli", max_rmsd=1e-9)
assert check["within"], check["summary"]
# Relocated, it still finds the shipped models: beside its own installation, not python3's.
import pathlib
models = str((pathlib.Path(work) / "prefix" / "share" / "tstn" / "models").resolve())
assert models in tstn._core.model_folders(), tstn._core.model_folders()
assert (pathlib.Path(models) / "tstn-procedural.pt").is_file()
print("installed Python module: ok,", tstn.__file__)
PY
fi
echo "install and examples: ok"
