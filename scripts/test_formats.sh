#!/bin/bash
# The one-file sequence formats as other tools see them (issue 31): the .glb that tstn writes
# passes Khronos's glTF-Validator with no error or warning, and numpy reads the .npz as
# vertices [T, V, 3] float32 and faces [F, 3] int32 in one line.
#   scripts/test_formats.sh TSTN WORK_DIR
# The validator comes from npm (scripts/setup.sh test installs it in build/npm); numpy from
# Debian's python3-numpy. Under TSTN_CI=1 a missing one fails the test, otherwise it is skipped.
set -euo pipefail
tstn=$1
work=$2
root="$(cd "$(dirname "$0")/.." && pwd)"
validator="${TSTN_GLTF_VALIDATOR:-$root/build/npm/node_modules/gltf-validator}"
fail() { echo "test_formats: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
cd "$work"
"$tstn" body --body procedural:1000 -o id.obj -q
"$tstn" animate --body procedural:1000 --motion walk --seconds 1 -o walk/ -q
"$tstn" convert walk/ walk.glb | grep -q "wrote 30 frames to walk.glb" || fail "convert to .glb"
"$tstn" convert id.obj id.glb > /dev/null
"$tstn" convert walk/ walk.npz | grep -q "wrote 30 frames to walk.npz" || fail "convert to .npz"
"$tstn" convert walk.npz back/ > /dev/null
"$tstn" convert id.obj id.stl > /dev/null
[ "$(ls back | wc -l)" = 30 ] || fail "the .npz read back as $(ls back | wc -l) frames, not 30"

if command -v node > /dev/null && [ -f "$validator/index.js" ]; then
  node "$root/scripts/validate_gltf.js" "$validator" walk.glb id.glb | tee validator.txt
  grep -q "walk.glb: 0 errors, 0 warnings" validator.txt || fail "walk.glb does not validate cleanly"
  grep -q "id.glb: 0 errors, 0 warnings" validator.txt || fail "id.glb does not validate cleanly"
else
  [ "${TSTN_CI:-}" != 1 ] || fail "TSTN_CI=1 but no node or glTF-Validator at $validator (scripts/setup.sh test installs it)"
  echo "test_formats: skipped the glTF-Validator check (no node, or no $validator)"
fi

python=/usr/bin/python3
if "$python" -c 'import numpy' 2> /dev/null; then
  "$python" - <<'PY'
import numpy as np
d = np.load("walk.npz")
v, f = d["vertices"], d["faces"]
assert v.dtype == np.float32 and v.ndim == 3 and v.shape[0] == 30 and v.shape[2] == 3, (v.dtype, v.shape)
assert f.dtype == np.int32 and f.ndim == 2 and f.shape[1] == 3 and f.min() >= 0 and f.max() < v.shape[1], (f.dtype, f.shape)
assert float(d["fps"]) == 30.0
assert np.abs(v[29] - v[0]).max() > 0.01, "the frames do not move"
print("numpy reads walk.npz:", v.shape, v.dtype, f.shape, f.dtype)
PY
else
  [ "${TSTN_CI:-}" != 1 ] || fail "TSTN_CI=1 but /usr/bin/python3 has no numpy (apt-get install python3-numpy)"
  echo "test_formats: skipped the numpy check"
fi
echo "test_formats: ok"
