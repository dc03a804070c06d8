#!/usr/bin/env bash
# Peak memory of each reader on large valid files, against the bound of docs/reliability.md
# (4 x the file's size + 64 MB):
#   scripts/reader_memory.sh [BUILD_DIR] [SCALE]
# SCALE multiplies the file sizes (default 1: meshes of 1 million vertices, a BVH of 40,000 frames,
# an AMASS file of 100,000 frames). Prints one line per reader: the command, the file size, the
# peak resident set of the whole process (GNU time), that peak less the same command's on a tiny
# input (the libraries, and for animate the body), the bound and the ratio.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
scale="${2:-1}"
tstn="$build/plugin/tstn"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
command -v /usr/bin/time >/dev/null || { echo "reader_memory.sh: needs GNU time (apt-get install time)" >&2; exit 1; }

python3 - "$work" "$scale" <<'PY'
import math, struct, sys, zipfile, zlib
out, scale = sys.argv[1], float(sys.argv[2])
n = int(1000 * math.sqrt(scale))  # an n x n grid of vertices
verts = [(i / n, j / n, 0.1 * math.sin(i * 0.01) * math.cos(j * 0.01)) for i in range(n) for j in range(n)]
faces = []
for i in range(n - 1):
    for j in range(n - 1):
        a = i * n + j
        faces.append((a, a + n, a + 1))
        faces.append((a + 1, a + n, a + n + 1))
with open(f"{out}/grid.obj", "w") as f:
    f.writelines(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in verts)
    f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces)
with open(f"{out}/grid.off", "w") as f:
    f.write(f"OFF\n{len(verts)} {len(faces)} 0\n")
    f.writelines(f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in verts)
    f.writelines(f"3 {a} {b} {c}\n" for a, b, c in faces)
with open(f"{out}/grid.ply", "wb") as f:
    f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(verts)}\nproperty float x\n"
             f"property float y\nproperty float z\nelement face {len(faces)}\n"
             "property list uchar int vertex_indices\nend_header\n").encode())
    f.write(b"".join(struct.pack("<3f", *v) for v in verts))
    f.write(b"".join(struct.pack("<B3i", 3, *t) for t in faces))
# A BVH on the procedural body's own 21-joint skeleton (so that posing needs no retargeting),
# 40,000 frames at 120 Hz.
frames = int(40000 * scale)
joints = [("pelvis", -1, (0, 0.95, 0)), ("spine", 0, (0, 0.13, 0)), ("chest", 1, (0, 0.17, 0)), ("neck", 2, (0, 0.22, 0)),
          ("head", 3, (0, 0.1, 0))]
for side, s in (("l", 1), ("r", -1)):
    base = len(joints)
    joints += [(f"{side}_clavicle", 2, (s * 0.03, -0.05, 0)), (f"{side}_shoulder", base, (s * 0.16, 0, 0)),
               (f"{side}_elbow", base + 1, (s * 0.27, 0, 0)), (f"{side}_wrist", base + 2, (s * 0.25, 0, 0))]
for side, s in (("l", 1), ("r", -1)):
    base = len(joints)
    joints += [(f"{side}_hip", 0, (s * 0.1, -0.03, 0)), (f"{side}_knee", base, (0, -0.42, 0)),
               (f"{side}_ankle", base + 1, (0, -0.415, 0)), (f"{side}_toe", base + 2, (0, -0.065, 0.13))]
children = {k: [c for c, j in enumerate(joints) if j[1] == k] for k in range(len(joints))}
def write_joint(f, k):
    name, parent, (x, y, z) = joints[k]
    f.write(("ROOT " if parent < 0 else "JOINT ") + name + "\n{\n")
    f.write(f" OFFSET {x} {y} {z}\n")
    f.write(" CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n" if parent < 0 else
            " CHANNELS 3 Zrotation Yrotation Xrotation\n")
    for c in children[k]:
        write_joint(f, c)
    if not children[k]:
        f.write("End Site\n{\n OFFSET 0 -0.05 0\n}\n")
    f.write("}\n")
with open(f"{out}/long.bvh", "w") as f:
    f.write("HIERARCHY\n")
    write_joint(f, 0)
    f.write(f"MOTION\nFrames: {frames}\nFrame Time: 0.008333\n")
    row = " ".join(["0.0 0.0 0.0"] + ["1.5 -2.25 3.125"] * len(joints)) + "\n"
    for t in range(frames):
        f.write(row)
# An AMASS file: 100,000 frames of 52 joints, stored compressed.
T = int(100000 * scale)
def npy(shape, values):
    header = "{'descr': '<f8', 'fortran_order': False, 'shape': %s, }" % (str(tuple(shape)) if len(shape) != 1 else f"({shape[0]},)")
    header = header.ljust(((len(header) + 11) // 64 + 1) * 64 - 11) + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode() + values
with zipfile.ZipFile(f"{out}/long.npz", "w", zipfile.ZIP_DEFLATED) as z:
    z.writestr("poses.npy", npy((T, 156), b"".join(struct.pack("<156d", *[((t * 156 + k) % 9973) * 1e-4 for k in range(156)])
                                                  for t in range(T))))
    z.writestr("trans.npy", npy((T, 3), struct.pack("<3d", 0.0, 0.0, 0.9) * T))
    z.writestr("mocap_framerate.npy", npy((), struct.pack("<d", 120.0)))
PY

peak_of() { /usr/bin/time -f '%M' "$@" 2>&1 >/dev/null | tail -n 1; }
python3 -c 'print("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2")' > "$work/tiny.off"
info_base="$(peak_of "$tstn" info "$work/tiny.off")"
animate_base="$(peak_of "$tstn" animate --body procedural:600 --motion walk --frames 1 --out "$work/walk" -q)"
echo "baselines: tstn info on a triangle peaks at $((info_base / 1024)) MB, animate of one walk frame at $((animate_base / 1024)) MB"
measure() {  # LABEL FILE BASELINE_KIB COMMAND...
  local label="$1" file="$2" base="$3"
  shift 3
  local peak
  peak="$(peak_of "$@")"
  awk -v l="$label" -v s="$(stat -c %s "$file")" -v p="$peak" -v b="$base" 'BEGIN {
    mb = s / 1e6; own = (p - b) / 1024; bound = 4 * mb + 64;
    printf "%-26s %8.1f MB file %8.1f MB peak %8.1f MB above the baseline, bound %8.1f MB (%.2f of it)\n",
           l, mb, p / 1024, own, bound, own / bound }'
}
measure "info OBJ" "$work/grid.obj" "$info_base" "$tstn" info "$work/grid.obj"
measure "info PLY (binary)" "$work/grid.ply" "$info_base" "$tstn" info "$work/grid.ply"
measure "info OFF" "$work/grid.off" "$info_base" "$tstn" info "$work/grid.off"
# convert reads and writes without info's topology report: the reader's own share.
measure "convert OBJ to PLY" "$work/grid.obj" "$info_base" "$tstn" convert "$work/grid.obj" "$work/out.ply"
measure "convert PLY to OFF" "$work/grid.ply" "$info_base" "$tstn" convert "$work/grid.ply" "$work/out.off"
measure "convert OFF to OBJ" "$work/grid.off" "$info_base" "$tstn" convert "$work/grid.off" "$work/out.obj"
measure "animate BVH (one frame)" "$work/long.bvh" "$animate_base" "$tstn" animate --body procedural:600 \
  --motion "$work/long.bvh" --frames 1 --out "$work/bvh-out" -q
measure "animate AMASS (one frame)" "$work/long.npz" "$animate_base" "$tstn" animate --body procedural:600 \
  --motion "$work/long.npz" --frames 1 --out "$work/npz-out" -q
