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
"$work/build-cgal_pipeline/cgal_pipeline" dt "$work/identity.off" "$work/source_rest.off" "$work/motion" \
  "$work/truth" "$work/out-cgal"
"$work/build-pcl_pipeline/pcl_pipeline" cpst "$work/identity.off" "$work/source_rest.off" "$work/motion" \
  "$work/out-pcl" || test $? -eq 1  # cpst needs body parts: a clear error is the expected answer here
"$work/build-pcl_pipeline/pcl_pipeline" dt "$work/identity.off" "$work/source_rest.off" "$work/motion" "$work/out-pcl"
# The identity remeshed (another topology), fitted, then moved: within 5 mm of the truth every frame (1.3 mm when written).
"$work/build-fit_scan/fit_scan" "$body" "$work/identity.off" "$work/motion" "$work/truth" "$work/out-fit" | tee "$work/fit_scan.log"
worst=$(sed -n 's/^dt on the fitted scan: .* worst RMSD \([0-9.]*\) mm$/\1/p' "$work/fit_scan.log")
awk -v w="$worst" 'BEGIN { exit !(w != "" && w < 5) }' || { echo "fit_scan: worst RMSD '$worst' mm, expected under 5" >&2; exit 1; }
test "$(ls "$work/out-fit" | wc -l)" -eq "$(ls "$work/motion" | wc -l)"
test "$(ls "$work/out-cgal" | wc -l)" -eq "$(ls "$work/motion" | wc -l)"
test "$(ls "$work/out-pcl" | wc -l)" -eq "$(ls "$work/motion" | wc -l)"
echo "install and examples: ok"
