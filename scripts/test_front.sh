#!/usr/bin/env bash
# The light tstn front (plugin/cli/front.cpp), as a shell sees it:
#   scripts/test_front.sh PATH/TO/tstn WORK_DIR
# - the front does not link libtorch, PCL or VTK, and runs --version, info and compare itself;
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

# The front alone.
mkdir -p "$work/alone"
cp "$tstn" "$work/alone/tstn"
set +e
"$work/alone/tstn" train --help > /dev/null 2> "$work/alone.txt"; alone=$?
set -e
[ "$alone" -eq 1 ] || fail "without tstn-full the front exited $alone, not 1"
grep -q "tstn-full" "$work/alone.txt" || fail "the error does not name tstn-full: $(cat "$work/alone.txt")"
"$work/alone/tstn" --version > /dev/null || fail "--version needs tstn-full"
echo "test_front.sh: passed"
