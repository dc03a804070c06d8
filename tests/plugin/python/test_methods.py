"""tstn.transfer and tstn.methods: the registry's metadata, accuracy against the yardsticks, libtorch
loaded only for a network, the GIL released, Ctrl-C honoured, progress reported."""
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import tstn

SOURCE_BETA = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
TARGET_BETA = [1.0, 0.0, 0.0, 0.0, 0.0, 1.2]


def test_methods_lists_the_registry():
    infos = tstn.methods()
    names = [m["name"] for m in infos]
    assert names[:4] == ["tstn", "npt", "dt", "cpst"] and "pose-copy" in names
    by_name = {m["name"]: m for m in infos}
    assert by_name["tstn"]["is_network"] and by_name["tstn"]["has_default_model"]
    assert by_name["dt"]["needs_source_rest"] and not by_name["dt"]["is_network"]
    assert by_name["pose-copy"]["is_yardstick"]


def test_every_method_beats_pose_copy_on_an_unseen_motion(body):
    """The identity performing a random motion, against the truth (its own body posed so)."""
    motion = tstn.load_motion("random:4242", body, SOURCE_BETA, seconds=1.0)
    truth = tstn.load_motion("random:4242", body, TARGET_BETA, seconds=1.0)
    identity = body.rest(TARGET_BETA)
    errors = {m: tstn.rmsd(tstn.transfer(identity, motion, m, body=body, threads=2), truth)["mean"]
              for m in ("pose-copy", "dt", "cpst", "tstn")}
    for m in ("dt", "cpst", "tstn"):
        assert errors[m] < 0.5 * errors["pose-copy"], errors
    # The copies are rigid: the motion moved onto the identity's centroid, the identity following the
    # motion's centroid.
    shift = tstn.transfer(identity, motion, "pose-copy").vertices - motion.vertices
    np.testing.assert_allclose(shift, np.broadcast_to(shift[0, 0], shift.shape), atol=1e-12)
    np.testing.assert_allclose(shift[0, 0], identity.vertices.mean(axis=0) - motion[0].mean(axis=0), atol=1e-12)
    follow = tstn.transfer(identity, motion, "identity-copy").vertices - identity.vertices
    np.testing.assert_allclose(follow, np.broadcast_to(follow[:, :1], follow.shape), atol=1e-12)


def test_arrays_borrow_the_other_arguments_faces(body):
    motion = tstn.load_motion("walk", body, seconds=0.3)
    identity = body.rest(TARGET_BETA)
    expected = tstn.transfer(identity, motion, "dt", body=body)
    np.testing.assert_array_equal(tstn.transfer(identity.vertices, motion, "dt", body=body).vertices, expected.vertices)
    np.testing.assert_array_equal(tstn.transfer(identity, motion.vertices, "dt", body=body).vertices, expected.vertices)
    with pytest.raises(tstn.InvalidInput, match="no faces"):
        tstn.transfer(identity.vertices, motion.vertices, "dt", body=body)
    with pytest.raises(tstn.InvalidInput, match="source's rest mesh"):
        tstn.transfer(identity, motion, "dt")
    # The source's rest given directly is what body= gives.
    np.testing.assert_array_equal(
        tstn.transfer(identity, motion, "dt", source_rest=body.rest()).vertices, expected.vertices)


def test_a_clip_name_is_posed_on_the_body_as_tstn_transfer_does(body):
    import pathlib
    seq = tstn.transfer(body.rest(TARGET_BETA), "walk", "dt", body=body)
    assert len(seq) == 90 and seq.num_vertices == body.num_vertices  # tstn transfer's 3 s at 30 fps
    again = tstn.transfer(body.rest(TARGET_BETA), pathlib.Path("walk"), "dt", body="procedural:1000", seconds=1.0,
                          fps=24.0)
    assert len(again) == 24 and again.fps == 24.0
    assert len(tstn.transfer(body.rest(TARGET_BETA), "walk", "dt", body=body, frames=10)) == 10
    with pytest.raises(tstn.InvalidInput, match="decimate"):
        tstn.transfer(body.rest(), "walk", "dt", body=body, decimate=500)


LOADED_TORCH = "print(any('libtorch' in line for line in open('/proc/self/maps')))"


def run_python(code):
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=os.environ)
    assert done.returncode == 0, done.stderr
    return done.stdout.split()


def test_libtorch_is_loaded_only_for_a_network_method():
    prefix = ("import tstn\nb = tstn.Body()\nm = tstn.load_motion('walk', b, seconds=0.2)\n"
              f"{LOADED_TORCH}\n"
              "tstn.transfer(b.rest([1]), m, 'dt', body=b)\n"
              "tstn.compare(m, m); tstn.fit(b.rest([1]), b, refine=False)\n"
              f"{LOADED_TORCH}\n")
    assert run_python(prefix) == ["False", "False"]
    assert run_python(prefix + f"tstn.transfer(b.rest([1]), m, 'tstn')\n{LOADED_TORCH}\n") == ["False", "False", "True"]


def test_the_gil_is_released_while_a_transfer_runs(body):
    """While a transfer runs on another thread, this one is never held up for long: with the GIL
    held through the call it would wait for the whole of it."""
    import time
    motion = tstn.load_motion("random:7", body, seconds=150.0)  # 4,500 frames, about a second of dt
    identity = body.rest(TARGET_BETA)
    failure = []

    def work():
        try:
            tstn.transfer(identity, motion, "dt", body=body)
        except BaseException as e:  # noqa: B902 - re-raised below
            failure.append(e)

    worker = threading.Thread(target=work)
    start = last = time.perf_counter()
    longest = 0.0
    worker.start()
    while worker.is_alive():
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    took = time.perf_counter() - start
    if failure:
        raise failure[0]
    assert took > 0.3, took  # long enough for the comparison to mean something
    assert longest < took / 3, (longest, took)


def test_ctrl_c_stops_a_transfer(body):
    """A real SIGINT while dt runs with no progress callback: the C++ loop's signal check stops it."""
    import signal
    import time
    motion = tstn.load_motion("random:9", body, seconds=150.0)
    identity = body.rest(TARGET_BETA)
    start = time.perf_counter()
    tstn.transfer(identity, motion, "dt", body=body)
    whole = time.perf_counter() - start
    timer = threading.Timer(whole / 10, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        tstn.transfer(identity, motion, "dt", body=body)
    stopped = time.perf_counter() - start
    timer.join()
    assert stopped < whole / 2, (stopped, whole)


def test_progress_is_reported_and_its_exception_ends_a_transfer(body):
    identity = body.rest(TARGET_BETA)
    seen = []
    tstn.transfer(identity, tstn.load_motion("walk", body, seconds=0.2), "dt", body=body,
                  progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (6, 6) and [d for d, _ in seen] == sorted(d for d, _ in seen)
    with pytest.raises(ZeroDivisionError):
        tstn.transfer(identity, tstn.load_motion("walk", body, seconds=0.5), "dt", body=body,
                      progress=lambda d, t: 1 / 0)
