"""Each binding against the command line's output on the same input."""
import json

import numpy as np
import pytest

import tstn
from conftest import max_abs

BETA = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
BETA_TEXT = "0,0,0,0,0,1"


def test_read_and_write_agree_with_tstn_info(tmp_path, body, cli_json):
    path = tmp_path / "rest.ply"
    tstn.write_mesh(path, body.rest(BETA))
    info = cli_json("info", path)
    assert info["vertices"] == body.num_vertices and info["faces"] == len(body.faces)
    back = tstn.read_mesh(path)
    np.testing.assert_array_equal(back.vertices, body.rest(BETA).vertices)  # PLY keeps doubles exactly
    np.testing.assert_array_equal(back.faces, body.faces)
    for ext in ("obj", "off"):
        tstn.write_mesh(tmp_path / f"rest.{ext}", body.rest(BETA))
        np.testing.assert_array_equal(tstn.read_mesh(tmp_path / f"rest.{ext}").vertices, body.rest(BETA).vertices)


def test_a_body_agrees_with_tstn_body(tmp_path, body, run_cli):
    run_cli("body", "--beta", BETA_TEXT, "-o", tmp_path / "cli.ply")
    cli = tstn.read_mesh(tmp_path / "cli.ply")
    assert max_abs(cli.vertices, body.rest(BETA).vertices) == 0.0
    np.testing.assert_array_equal(cli.faces, body.faces)
    listing = run_cli("body", "--list").stdout
    for name in body.joint_names + body.shape_parameter_names:
        assert name in listing


def test_a_motion_agrees_with_tstn_animate(tmp_path, body, run_cli):
    run_cli("animate", "--motion", "jump", "--beta", BETA_TEXT, "--seconds", "1", "-o", tmp_path / "jump")
    cli = tstn.read_sequence(tmp_path / "jump")
    mine = tstn.load_motion("jump", body, BETA, seconds=1.0)
    assert len(cli) == len(mine) == 30
    assert max_abs(cli.vertices, mine.vertices) == 0.0
    # A mesh sequence passes through load_motion unchanged.
    assert max_abs(tstn.load_motion(str(tmp_path / "jump")).vertices, mine.vertices) == 0.0


def test_write_sequence_round_trips_through_every_target(tmp_path, body):
    walk = tstn.load_motion("walk", body, seconds=0.3)
    # PLY frames keep doubles; an .npz holds float32, as numpy users load it.
    for target, tolerance in (("folder", 0.0), ("walk.npz", 1e-6)):
        written = tstn.write_sequence(tmp_path / target, walk)
        assert written
        back = tstn.read_sequence(tmp_path / target)
        assert max_abs(back.vertices, walk.vertices) <= tolerance and back.fps == walk.fps


@pytest.mark.parametrize("method", ["dt", "cpst", "pose-copy", "identity-copy"])
def test_a_transfer_agrees_with_tstn_transfer(tmp_path, body, run_cli, method):
    run_cli("transfer", "--method", method, "--body", "procedural:1000", "--identity-beta", BETA_TEXT,
            "--motion", "wave", "--seconds", "1", "--out", tmp_path / "cli")
    cli = tstn.read_sequence(tmp_path / "cli")
    motion = tstn.load_motion("wave", body, seconds=1.0)
    mine = tstn.transfer(body.rest(BETA), motion, method, body=body)
    assert len(mine) == len(cli) == len(motion)
    assert max_abs(mine.vertices, cli.vertices) < 1e-9
    np.testing.assert_array_equal(mine.faces, cli.faces)


def test_the_shipped_network_agrees_with_tstn_transfer(tmp_path, body, run_cli):
    run_cli("transfer", "--identity-beta", BETA_TEXT, "--motion", "wave", "--seconds", "1",
            "--threads", "1", "--out", tmp_path / "cli")
    cli = tstn.read_sequence(tmp_path / "cli")
    # A clip posed by the call: its rest is the body's, as the command takes it.
    mine = tstn.transfer(body.rest(BETA), "wave", "tstn", seconds=1.0, threads=1)
    assert len(mine) == len(cli)
    assert max_abs(mine.vertices, cli.vertices) < 1e-6  # float32 network, the same threads
    # The same motion as a sequence, with its rest given, is the same transfer; without it the
    # shipped procedural model fits the rest, and lands within a millimetre of it.
    motion = tstn.load_motion("wave", body, seconds=1.0)
    given = tstn.transfer(body.rest(BETA), motion, "tstn", source_rest=body.rest(), threads=1)
    assert max_abs(given.vertices, cli.vertices) < 1e-6
    fitted = tstn.transfer(body.rest(BETA), motion, "tstn", threads=1)
    assert 0 < max_abs(fitted.vertices, cli.vertices) < 1e-3


def test_compare_agrees_with_tstn_compare(tmp_path, body, run_cli):
    a = tstn.load_motion("walk", body, seconds=0.5)
    b = tstn.load_motion("walk", body, BETA, seconds=0.5)
    tstn.write_sequence(str(tmp_path / "a"), a)
    tstn.write_sequence(str(tmp_path / "b"), b)
    done = run_cli("compare", tmp_path / "a", tmp_path / "b", "--max-rmsd", "0.001", "--json", check=False)
    assert done.returncode == 1  # beyond the bound
    cli = json.loads(done.stdout)
    mine = tstn.compare(a, b, max_rmsd=0.001)
    for key in ("frames", "hausdorff", "hausdorff_frame", "rmsd", "rmsd_mean", "rmsd_frame", "edge_error",
                "within", "exceeded"):
        assert mine[key] == pytest.approx(cli[key], rel=1e-12), key
    assert mine["within"] is False and mine["exceeded"]
    assert tstn.compare(a, a, max_rmsd=0.0)["within"] and tstn.compare(a, a)["rmsd"] == 0.0
    # No tolerance checks nothing (issue 31: it once said "within" 25 cm off); a bad one is refused.
    assert tstn.compare(a, b)["within"] is None
    for bad in (float("nan"), -1.0, float("inf")):
        with pytest.raises(tstn.InvalidInput, match="max_rmsd"):
            tstn.compare(a, b, max_rmsd=bad)
    # A mesh is a sequence of one frame, as for the command.
    one = tstn.compare(a.mesh(0), tstn.Sequence(b.vertices[:1], b.faces), max_rmsd=1.0)
    assert one["frames"] == 1 and one["rmsd"] == pytest.approx(tstn.rmsd(a.mesh(0), b.mesh(0)), rel=1e-12)
    # Paths are read as the command reads them.
    assert tstn.compare(str(tmp_path / "a"), str(tmp_path / "b"))["rmsd"] == pytest.approx(cli["rmsd"], rel=1e-12)


def test_fit_agrees_with_tstn_fit(tmp_path, body, cli_json):
    scan = tmp_path / "scan.ply"
    target = body.rest([0.8, 0.0, 0.0, 0.0, 0.0, -0.5])
    tstn.write_mesh(scan, target)
    cli = cli_json("fit", "--scan", scan, "--out", tmp_path / "fitted.ply")
    mine = tstn.fit(str(scan), body)
    report = mine["report"]
    for key in ("scan_points", "template_vertices", "coverage", "poor", "body_iterations", "refinement_iterations"):
        assert report[key] == cli[key], key
    for side in ("scan_to_template", "template_to_scan"):
        assert report[side]["mean"] == pytest.approx(cli[side]["mean"], rel=1e-9)
    fitted = tstn.read_mesh(tmp_path / "fitted.ply")
    assert max_abs(mine["fitted"].vertices, fitted.vertices) < 1e-9
    # The fit finds the body it was given.
    assert not report["poor"]
    assert tstn.rmsd(mine["fitted"], target) < 0.01
    assert mine["beta"].shape == (len(body.shape_parameter_names),)
    assert mine["residual"].shape == (body.num_vertices,)


def test_the_makehuman_body_agrees_with_tstn_body(tmp_path, shared_data, run_cli):
    spec = f"makehuman:{shared_data / 'makehuman'}"
    mh = tstn.Body(spec, decimate=2000)
    assert len(mh.joint_names) == 31 and mh.num_vertices <= 2000
    run_cli("body", "--body", spec, "--decimate", "2000", "--beta", "0.5,-0.5", "-o", tmp_path / "mh.ply")
    cli = tstn.read_mesh(tmp_path / "mh.ply")
    assert max_abs(cli.vertices, mh.rest([0.5, -0.5]).vertices) == 0.0
    np.testing.assert_array_equal(cli.faces, mh.faces)


def test_mocap_agrees_with_tstn_animate(tmp_path, shared_data, body, run_cli):
    bvh = shared_data / "mocap" / "cmu" / "01_01.bvh"
    run_cli("animate", "--motion", bvh, "--frames", "20", "-o", tmp_path / "cli")
    cli = tstn.read_sequence(tmp_path / "cli")
    mine = tstn.load_motion(bvh, body, max_frames=20)
    assert len(mine) == len(cli) == 20
    assert max_abs(mine.vertices, cli.vertices) == 0.0
    # The reference frame kept, as --keep-reference-frame keeps it: another first frame.
    kept = tstn.load_motion(bvh, body, max_frames=20, keep_reference_frame=True)
    assert max_abs(kept[0], mine[0]) > 0.05
