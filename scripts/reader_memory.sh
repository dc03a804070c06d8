#!/usr/bin/env bash
# Peak memory of each reader on large valid files and on the hostile inputs of issue 29, against
# the bound of docs/reliability.md (4 x the file's size + 64 MB):
#   scripts/reader_memory.sh [BUILD_DIR] [SCALE] [--check]
# SCALE multiplies the valid files' sizes (default 1: meshes of 1 million vertices, a BVH of 40,000
# frames, an AMASS file of 100,000 frames); the hostile files keep the sizes of the reports. Prints
# one line per reader: the command, the file size, the peak resident set of the whole process (GNU
# time), that peak less the same command's on a tiny input (the libraries, and for animate the
# body), the bound and the ratio. A valid file must be read (exit 0) and a hostile one refused
# (exit 1, never a crash). With --check (the ctest reliability.reader_memory) the script fails when
# a command exits otherwise or a ratio passes 1.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
scale="${2:-1}"
check="${3:-}"
tstn="$build/plugin/tstn"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
command -v /usr/bin/time >/dev/null || { echo "reader_memory.sh: needs GNU time (apt-get install time)" >&2; exit 1; }
command -v python3 >/dev/null || { echo "reader_memory.sh: needs python3 to write its files (apt-get install python3)" >&2; exit 1; }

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

# The hostile inputs of issue 29, at the sizes of its report (defects 13 to 17).
# 13: a 30 KB binary_compressed PCD whose header (a field of COUNT 4096, SIZE 8, 30,000 points)
# asks for 1 GB before the LZF is found corrupt; an ascii PCD declaring 3e6 points in 3 MB.
with open(f"{out}/lzf.pcd", "wb") as f:
    f.write(b"VERSION .7\nFIELDS x y z big\nSIZE 4 4 4 8\nTYPE F F F F\nCOUNT 1 1 1 4096\nWIDTH 30000\n"
            b"HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 30000\nDATA binary_compressed\n")
    f.write(struct.pack("<II", 30000, 30000 * (12 + 8 * 4096)) + bytes((k * 37) % 251 for k in range(30000)))
with open(f"{out}/many.pcd", "w") as f:
    f.write("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3000000\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3000000\nDATA ascii\n")
    f.writelines("0 0 0\n" for _ in range(500000))
# 14: a .npz whose poses inflate from about 364 KB to 374 MB.
with zipfile.ZipFile(f"{out}/bomb.npz", "w", zipfile.ZIP_DEFLATED) as z:
    rows = 374 * 10**6 // (156 * 8)
    with z.open("poses.npy", "w", force_zip64=True) as e:
        e.write(npy((rows, 156), b""))
        chunk = bytes(156 * 8 * 1000)
        for _ in range(rows // 1000):
            e.write(chunk)
        e.write(bytes(156 * 8 * (rows % 1000)))
    z.writestr("trans.npy", npy((rows, 3), bytes(24 * rows)))
    z.writestr("mocap_framerate.npy", npy((), struct.pack("<d", 120.0)))
# 15: a 21 MB BVH of 100 one-channel joints and 10^5 frames of two-character values.
with open(f"{out}/short.bvh", "w") as f:
    f.write("HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 1 Zrotation\n")
    for k in range(99):
        f.write(f"JOINT j{k}\n{{\n OFFSET 0 1 0\n CHANNELS 1 Xrotation\n}}\n")
    f.write("}\nMOTION\nFrames: 100000\nFrame Time: 0.01\n")
    f.writelines((" ".join(["0"] * 100) + "\n") for _ in range(100000))
# 16: a 60 KB frame list naming one 100 KB PLY 10,000 times.
n = 64
with open(f"{out}/frame.ply", "w") as f:
    f.write(f"ply\nformat ascii 1.0\nelement vertex {n * n}\nproperty float x\nproperty float y\nproperty float z\n"
            f"element face {2 * (n - 1) ** 2}\nproperty list uchar int vertex_indices\nend_header\n")
    f.writelines(f"{i / n:.4f} {j / n:.4f} 0\n" for i in range(n) for j in range(n))
    f.writelines(f"3 {i * n + j} {i * n + j + n} {i * n + j + 1}\n3 {i * n + j + 1} {i * n + j + n} {i * n + j + n + 1}\n"
                 for i in range(n - 1) for j in range(n - 1))
with open(f"{out}/repeat.txt", "w") as f:
    f.writelines("frame.ply\n" for _ in range(10000))
PY

# "PEAK_KIB STATUS" of a command; one killed by a signal has the status "signalN", one that ran past
# 300 s "timeout", and an exit 1 whose message is an internal error (a failed allocation, say)
# "internal-error": a refusal must be tstn's own error.
peak_of() {
  local out sig last peak status
  out="$( { /usr/bin/time -f 'peak %M %x' timeout 300 "$@" 2>&1 >/dev/null; } || true)"
  sig="$(sed -n 's/.*terminated by signal \([0-9]*\).*/\1/p' <<<"$out")"
  last="$(grep '^peak ' <<<"$out" | tail -n 1)"
  read -r _ peak status <<<"$last"
  [[ -n "$sig" ]] && status="signal$sig"
  [[ "$status" == 124 ]] && status="timeout"
  grep -q "internal error" <<<"$out" && status="internal-error"
  echo "$peak $status"
}
failures=0
python3 -c 'print("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2")' > "$work/tiny.off"
info_base="$(peak_of "$tstn" info "$work/tiny.off" | cut -d' ' -f1)"
animate_base="$(peak_of "$tstn" animate --body procedural:600 --motion walk --frames 1 --out "$work/walk" -q | cut -d' ' -f1)"
# fit reads point clouds (and builds the body first); on 3 points it stops after the read.
printf 'VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n' > "$work/tiny.pcd"
fit_base="$(peak_of "$tstn" fit --scan "$work/tiny.pcd" --out "$work/fit.ply" -q | cut -d' ' -f1)"
echo "baselines: tstn info on a triangle peaks at $((info_base * 1024 / 1000000)) MB, animate of one walk frame at $((animate_base * 1024 / 1000000)) MB, fit of a 3-point scan at $((fit_base * 1024 / 1000000)) MB"
measure() {  # LABEL FILE BASELINE_KIB EXPECTED_STATUS COMMAND...
  local label="$1" file="$2" base="$3" expected="$4"
  shift 4
  local peak status verdict
  read -r peak status <<<"$(peak_of "$@")"
  verdict="$(awk -v l="$label" -v s="$(stat -c %s "$file")" -v p="$peak" -v b="$base" -v st="$status" -v ex="$expected" 'BEGIN {
    mb = s / 1e6; own = (p - b) * 1024 / 1e6; bound = 4 * mb + 64;  # MB (10^6 bytes) throughout
    printf "%-30s %8.1f MB file %8.1f MB peak %8.1f MB above the baseline, bound %8.1f MB (%.2f of it), exit %s",
           l, mb, p * 1024 / 1e6, own, bound, own / bound, st
    if (st != ex) printf " (FAIL: expected exit %s)", ex
    else if (own > bound) printf " (FAIL: over the bound)"
    printf "\n" }')"
  echo "$verdict"
  [[ "$verdict" != *FAIL* ]] || failures=$((failures + 1))
}
measure "info OBJ" "$work/grid.obj" "$info_base" 0 "$tstn" info "$work/grid.obj"
measure "info PLY (binary)" "$work/grid.ply" "$info_base" 0 "$tstn" info "$work/grid.ply"
measure "info OFF" "$work/grid.off" "$info_base" 0 "$tstn" info "$work/grid.off"
# convert reads and writes without info's topology report: the reader's own share.
measure "convert OBJ to PLY" "$work/grid.obj" "$info_base" 0 "$tstn" convert "$work/grid.obj" "$work/out.ply"
measure "convert PLY to OFF" "$work/grid.ply" "$info_base" 0 "$tstn" convert "$work/grid.ply" "$work/out.off"
measure "convert OFF to OBJ" "$work/grid.off" "$info_base" 0 "$tstn" convert "$work/grid.off" "$work/out.obj"
measure "animate BVH (one frame)" "$work/long.bvh" "$animate_base" 0 "$tstn" animate --body procedural:600 \
  --motion "$work/long.bvh" --frames 1 --out "$work/bvh-out" -q
measure "animate AMASS (one frame)" "$work/long.npz" "$animate_base" 0 "$tstn" animate --body procedural:600 \
  --motion "$work/long.npz" --frames 1 --out "$work/npz-out" -q
# Refused, within the bound: the hostile inputs of issue 29.
measure "fit PCD (LZF, 1 GB header)" "$work/lzf.pcd" "$fit_base" 1 "$tstn" fit --scan "$work/lzf.pcd" --out "$work/fit.ply" -q
measure "fit PCD (3e6 points in 3 MB)" "$work/many.pcd" "$fit_base" 1 "$tstn" fit --scan "$work/many.pcd" --out "$work/fit.ply" -q
measure "animate NPZ (inflates 1000x)" "$work/bomb.npz" "$animate_base" 1 "$tstn" animate --body procedural:600 \
  --motion "$work/bomb.npz" --out "$work/bomb-out" -q
measure "animate BVH (short values)" "$work/short.bvh" "$animate_base" 1 "$tstn" animate --body procedural:600 \
  --motion "$work/short.bvh" --out "$work/short-out" -q
measure "info list (one file 10^4 x)" "$work/repeat.txt" "$info_base" 1 "$tstn" info "$work/repeat.txt"
if [[ "$check" == --check ]]; then
  if ((failures > 0)); then
    echo "reader_memory.sh: $failures reader(s) over the bound or with the wrong exit status" >&2
    exit 1
  fi
  echo "reader_memory.sh: every reader within the bound, with the expected exit status"
fi
