#!/usr/bin/env python3
"""The Python module's figures (`tstn bench python`; docs/performance.md, issue 32's targets).

- import: `import tstn` in a fresh interpreter, less the interpreter's own start, and whether it
  loaded libtorch (it must not); numpy's own import, which the first array handed out pays, alone;
- round trip: MakeHuman's 13,380-vertex mesh (the procedural body of about that size without the
  shared data) from numpy into a tstn.Mesh and its vertices back out;
- dt: tstn.transfer(..., method="dt") on FRAMES frames from Python, against the C++ call that
  `tstn transfer --method dt --json` times on the same files (its seconds.total, the same
  TransferMethod::transfer). Each side runs in a fresh process, once per repeat, so that neither
  has a warm heap the other lacks; the Python figure is the call's wall time, conversions included.
Medians of REPEATS runs. The last line is the figures as JSON.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np


def median_seconds(runs, f):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def interpreter_seconds(code, runs):
    return median_seconds(runs, lambda: subprocess.run([sys.executable, "-c", code], check=True, env=os.environ))


def time_one_transfer(work, threads):
    """In a fresh interpreter: one dt transfer of the files in `work`, timed from Python."""
    import tstn
    motion = tstn.read_sequence(os.path.join(work, "motion.npz"))
    identity = tstn.read_mesh(os.path.join(work, "identity.ply"))
    source = tstn.read_mesh(os.path.join(work, "source.ply"))
    start = time.perf_counter()
    tstn.transfer(identity, motion, "dt", source_rest=source, threads=threads)
    print(time.perf_counter() - start)


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--time-one-transfer":
        return time_one_transfer(sys.argv[2], int(sys.argv[3]))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tstn", required=True, help="the tstn command (the C++ baseline)")
    parser.add_argument("--frames", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--data", default="", help="the shared data folder (MakeHuman for the round trip)")
    args = parser.parse_args()
    import tstn

    figures = {"frames": args.frames, "repeats": args.repeats}
    runs = max(3, min(args.repeats, 21))
    bare = interpreter_seconds("pass", runs)
    with_numpy = interpreter_seconds("import numpy", runs)
    with_tstn = interpreter_seconds("import tstn", runs)
    figures["import_ms"] = 1000 * (with_tstn - bare)  # tstn imports numpy on the first array it hands out
    figures["numpy_import_ms"] = 1000 * (with_numpy - bare)
    figures["interpreter_ms"] = 1000 * bare
    probe = subprocess.run([sys.executable, "-c", "import tstn; print(any('libtorch' in l for l in open('/proc/self/maps')))"],
                           check=True, capture_output=True, text=True, env=os.environ)
    figures["import_loads_libtorch"] = probe.stdout.strip() == "True"

    makehuman = os.path.join(args.data, "makehuman")
    mesh = tstn.Body("makehuman:" + makehuman if os.path.isdir(makehuman) else "procedural:13000").rest()
    V, F = np.array(mesh.vertices), np.array(mesh.faces)
    figures["round_trip_vertices"] = len(V)
    round_trip = median_seconds(max(args.repeats, 50), lambda: np.asarray(tstn.Mesh(V, F).vertices).sum())
    copy = median_seconds(max(args.repeats, 50), lambda: (V.copy(), F.copy()))
    figures["round_trip_ms"] = 1000 * round_trip
    figures["numpy_copy_ms"] = 1000 * copy

    body = tstn.Body("procedural:1000")
    identity = body.rest([1.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    motion = tstn.load_motion("random:3", body, seconds=args.frames / 30.0)
    with tempfile.TemporaryDirectory() as work:
        # Both sides read the same files: the motion as an .npz (float32), the identity as a PLY.
        tstn.write_sequence(os.path.join(work, "motion.npz"), motion)
        tstn.write_mesh(os.path.join(work, "identity.ply"), identity)
        tstn.write_mesh(os.path.join(work, "source.ply"), body.rest())
        cpp, python = [], []
        for k in range(max(1, args.repeats)):
            done = subprocess.run([args.tstn, "transfer", "--method", "dt", "--identity", os.path.join(work, "identity.ply"),
                                   "--motion", os.path.join(work, "motion.npz"), "--source-rest",
                                   os.path.join(work, "source.ply"), "--out", os.path.join(work, f"out{k}.npz"), "--json"],
                                  check=True, capture_output=True, text=True)
            cpp.append(json.loads(done.stdout)["seconds"]["total"])
            done = subprocess.run([sys.executable, __file__, "--time-one-transfer", work, str(args.threads)],
                                  check=True, capture_output=True, text=True, env=os.environ)
            python.append(float(done.stdout.split()[-1]))
        figures["dt_cpp_s"] = statistics.median(cpp)
        figures["dt_python_s"] = statistics.median(python)
        figures["dt_python_over_cpp"] = figures["dt_python_s"] / figures["dt_cpp_s"]

    print(f"import tstn: {figures['import_ms']:.1f} ms beyond the interpreter's {figures['interpreter_ms']:.1f} ms, "
          f"loads libtorch: {figures['import_loads_libtorch']}; numpy, imported with the first array, takes "
          f"{figures['numpy_import_ms']:.1f} ms more")
    print(f"numpy round trip of a {len(V)}-vertex mesh: {figures['round_trip_ms']:.3f} ms "
          f"(numpy's own copy of the arrays: {figures['numpy_copy_ms']:.3f} ms)")
    print(f"dt on {args.frames} frames: Python {figures['dt_python_s']:.3f} s, C++ {figures['dt_cpp_s']:.3f} s, "
          f"ratio {figures['dt_python_over_cpp']:.3f} (medians of {max(1, args.repeats)})")
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
