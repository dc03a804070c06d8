#!/usr/bin/env bash
# The light tstn front (plugin/cli/front.cpp), as a shell sees it:
#   scripts/test_front.sh PATH/TO/tstn WORK_DIR
# - the front does not link libtorch, PCL or VTK, and runs --version, info and compare itself;
# - it runs a pose-copy and a dt transfer itself, with tstn-full's result, and hands a network's on;
# - other commands reach tstn-full with their output and exit codes (0, 1 and 2);
# - without tstn-full beside it, the front says which file is missing and exits 1.
set -euo pipefail
tstn="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "test_front.sh: $*" >&2; exit 1; }

if ldd "$tstn" | grep -E 'libtorch|libc10|libpcl|libvtk' >&2; then fail "the front links the libraries above"; fi
"$tstn" --version | grep -Eq '^tstn [0-9]+\.[0-9]+\.[0-9]+$' || fail "--version"
"$tstn" animate --body procedural:800 --frames 2 -o "$work/a" -q
"$tstn" info "$work/a/frame_0000.ply" | grep -q "watertight:  yes" || fail "info"
"$tstn" compare "$work/a/frame_0000.ply" "$work/a/frame_0000.ply" --max-rmsd 0 | grep -q "within" || fail "compare"

# Through tstn-full: help (0), a bad argument (2), a failure (1).
"$tstn" train --help | grep -q -- "--selection-subjects" || fail "train --help did not come through"
set +e
"$tstn" transfer --no-such-option 2> "$work/bad.txt"; bad=$?
"$tstn" transfer --model "$work/none.pt" --identity-beta 0 --motion walk --out "$work/x" 2> "$work/fail.txt"; failed=$?
set -e
[ "$bad" -eq 2 ] || fail "transfer --no-such-option exited $bad, not 2"
[ "$failed" -eq 1 ] || fail "transfer with a missing model exited $failed, not 1"
grep -q "none.pt" "$work/fail.txt" || fail "the failure does not name the model: $(cat "$work/fail.txt")"
# ... and it came from tstn-full, not from the front's registry, which has no libtorch to read it.
if grep -q "needs libtorch" "$work/fail.txt"; then fail "the network transfer ran in the front: $(cat "$work/fail.txt")"; fi

# The front alone.
mkdir -p "$work/alone"
cp "$tstn" "$work/alone/tstn"
# Transfers without a network run in the front alone, and give tstn-full's frames.
full="$(dirname "$tstn")/tstn-full"
"$tstn" body --body procedural:800 --beta 1,0.5 -o "$work/id.obj" -q
"$tstn" body --body procedural:800 -o "$work/rest.obj" -q
"$tstn" animate --body procedural:800 --frames 6 -o "$work/walk.npz" -q
for method in pose-copy dt; do
  args=(transfer --method "$method" --identity "$work/id.obj" --source-rest "$work/rest.obj" --motion "$work/walk.npz")
  "$work/alone/tstn" "${args[@]}" --out "$work/$method-front.npz" -q || fail "transfer --method $method needs tstn-full"
  "$full" "${args[@]}" --out "$work/$method-full.npz" -q
  "$tstn" compare "$work/$method-front.npz" "$work/$method-full.npz" --max-rmsd 0 | grep -q "within" \
    || fail "transfer --method $method differs between the front and tstn-full"
done
# A network's transfer is handed on: alone, the front says that tstn-full is missing.
set +e
"$work/alone/tstn" transfer --method npt --identity "$work/id.obj" --motion "$work/walk.npz" --out "$work/x.npz" \
  > /dev/null 2> "$work/alone-net.txt"; alone_net=$?
set -e
[ "$alone_net" -eq 1 ] || fail "a network transfer without tstn-full exited $alone_net, not 1"
grep -q "cannot run .*tstn-full" "$work/alone-net.txt" \
  || fail "the network transfer was not handed to tstn-full: $(cat "$work/alone-net.txt")"
[ ! -e "$work/x.npz" ] || fail "the failed network transfer wrote its output"
set +e
"$work/alone/tstn" train --help > /dev/null 2> "$work/alone.txt"; alone=$?
set -e
[ "$alone" -eq 1 ] || fail "without tstn-full the front exited $alone, not 1"
grep -q "tstn-full" "$work/alone.txt" || fail "the error does not name tstn-full: $(cat "$work/alone.txt")"
"$work/alone/tstn" --version > /dev/null || fail "--version needs tstn-full"
echo "test_front.sh: passed"
