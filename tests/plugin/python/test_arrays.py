"""numpy in, numpy out: shapes, dtypes, views without copies (checked by address) and round trips."""
import numpy as np
import pytest

import tstn


def address(array):
    return array.__array_interface__["data"][0]


def test_a_mesh_holds_its_arrays_and_hands_out_views(body):
    rest = body.rest()
    m = tstn.Mesh(rest.vertices, rest.faces)
    assert m.vertices.dtype == np.float64 and m.vertices.shape == (body.num_vertices, 3)
    assert m.faces.dtype == np.int32 and m.faces.shape[1] == 3
    # The same buffer every time, owned by the mesh: a view, not a copy (both kept alive, so that a
    # freed copy cannot come back at the same address).
    v1, v2, f1, f2 = m.vertices, m.vertices, m.faces, m.faces
    assert address(v1) == address(v2) and np.shares_memory(v1, v2) and v1.base is m
    assert address(f1) == address(f2) and f1.base is m
    # ...and not the input's: the mesh owns a copy of what it was given.
    assert not np.shares_memory(v1, rest.vertices)
    np.testing.assert_array_equal(m.vertices, rest.vertices)
    np.testing.assert_array_equal(m.faces, rest.faces)


def test_writes_through_the_view_reach_the_mesh(body):
    m = body.rest()
    v = m.vertices
    v[0] = (1.0, 2.0, 3.0)
    np.testing.assert_array_equal(m.vertices[0], (1.0, 2.0, 3.0))
    # Assigning the whole array copies in place: earlier views stay valid and see the new values.
    before = address(m.vertices)
    m.vertices = np.zeros((m.num_vertices, 3), dtype=np.float32)
    assert address(m.vertices) == before
    assert not v.any()
    with pytest.raises(tstn.InvalidInput, match="vertices"):
        m.vertices = np.zeros((3, 3))
    with pytest.raises(tstn.InvalidInput, match="finite"):
        m.vertices = np.full((m.num_vertices, 3), np.nan)
    # A NaN written through the view is found where the mesh is used.
    v[1, 0] = np.nan
    with pytest.raises(tstn.InvalidInput, match="finite"):
        tstn.rmsd(m, m)


def test_faces_are_read_only(body):
    with pytest.raises(ValueError):
        body.rest().faces[0, 0] = 1
    with pytest.raises(ValueError):
        body.faces[0, 0] = 1


def test_a_view_keeps_its_owner_alive(body):
    import gc
    import weakref
    mesh = body.rest([1.0])
    owner = weakref.ref(mesh)
    v = mesh.vertices
    del mesh
    gc.collect()
    assert owner() is not None and v.base is owner()  # the view holds the mesh
    del v
    gc.collect()
    assert owner() is None  # and lets it go with the last view


def test_float32_and_int64_inputs_are_converted(body):
    rest = body.rest()
    m = tstn.Mesh(rest.vertices.astype(np.float32), rest.faces.astype(np.int64))
    np.testing.assert_allclose(m.vertices, rest.vertices, atol=1e-6)
    np.testing.assert_array_equal(m.faces, rest.faces)
    # Non-contiguous input is accepted too.
    wide = np.zeros((rest.num_vertices, 6))
    wide[:, ::2] = rest.vertices
    np.testing.assert_array_equal(tstn.Mesh(wide[:, ::2], rest.faces).vertices, rest.vertices)


@pytest.mark.parametrize("vertices, faces, needle", [
    (np.zeros((4, 2)), None, r"shape \[V, 3\], got \(4, 2\)"),
    (np.zeros(12), None, r"shape \[V, 3\], got \(12,\)"),
    (np.zeros((3, 3)), np.array([[0, 1, 3]]), "face 0"),
    (np.zeros((3, 3)), np.array([[0, 1, -1]]), "outside"),
    (np.zeros((3, 3)), np.array([[0.0, 1.0, 2.0]]), "integers"),
    (np.array([[0, 0, np.nan]] * 3), None, "finite"),
    ("not an array", None, "real numbers"),
    (np.zeros((3, 3), dtype=complex), None, "real numbers"),
    (np.zeros((3, 3), dtype=bool), None, "real numbers"),
    (np.zeros((3, 3)), np.array([[0, 1, 2**63]], dtype=np.uint64), str(2**63)),
])
def test_bad_arrays_are_refused_with_a_clear_error(vertices, faces, needle):
    with pytest.raises(tstn.InvalidInput, match=needle):
        tstn.Mesh(vertices, faces)


def test_a_sequence_round_trips_and_its_frames_are_views(body):
    walk = tstn.load_motion("walk", body, seconds=0.5)
    stacked = walk.vertices
    assert stacked.shape == (len(walk), body.num_vertices, 3)
    again = tstn.Sequence(stacked.astype(np.float32), walk.faces, fps=walk.fps)
    np.testing.assert_allclose(again.vertices, stacked, atol=1e-6)
    same = tstn.Sequence(stacked, walk.faces, fps=walk.fps)
    np.testing.assert_array_equal(same.vertices, stacked)
    # Frames are views of the sequence's buffers, writable; negative indices count from the end.
    f1, f2 = walk[3], walk[3]
    assert address(f1) == address(f2) and f1.base is walk
    walk[3][0] = (9.0, 9.0, 9.0)
    np.testing.assert_array_equal(walk.vertices[3, 0], (9.0, 9.0, 9.0))
    np.testing.assert_array_equal(walk[-1], stacked[-1])
    with pytest.raises(IndexError):
        walk[len(walk)]
    assert isinstance(walk.mesh(0), tstn.Mesh)
    with pytest.raises(tstn.InvalidInput, match=r"\[T, V, 3\]"):
        tstn.Sequence(np.zeros((4, 3)))
    with pytest.raises(tstn.InvalidInput, match="fps"):
        tstn.Sequence(stacked, walk.faces, fps=0)
    with pytest.raises(tstn.InvalidInput, match="fps"):
        walk.fps = -5
    # The stacked copy is read-only: a write to it would not reach the sequence.
    with pytest.raises(ValueError):
        walk.vertices[0, 0, 0] = 1.0


def test_body_poses_match_its_rest_and_rotations_move_it(body):
    J = len(body.joint_names)
    assert len(body.parents) == J and body.parents[0] == -1
    np.testing.assert_allclose(body.pose(np.zeros((J, 3))).vertices, body.rest().vertices, atol=1e-12)
    quaternions = np.tile([1.0, 0.0, 0.0, 0.0], (J, 1))
    np.testing.assert_allclose(body.pose(quaternions, [0.0, 1.0, 0.0]).vertices,
                               body.rest().vertices + [0.0, 1.0, 0.0], atol=1e-12)
    # A quarter turn of the root about y by axis-angle and by quaternion gives the same mesh.
    aa = np.zeros((J, 3))
    aa[0] = (0.0, np.pi / 2, 0.0)
    q = quaternions.copy()
    q[0] = (np.cos(np.pi / 4), 0.0, np.sin(np.pi / 4), 0.0)
    np.testing.assert_allclose(body.pose(aa).vertices, body.pose(q).vertices, atol=1e-12)
    assert np.abs(body.pose(aa).vertices - body.rest().vertices).max() > 0.05
    with pytest.raises(tstn.InvalidInput, match="one rotation per joint"):
        body.pose(np.zeros((J - 1, 3)))
    with pytest.raises(tstn.InvalidInput, match="longer|more|parameters"):
        body.rest(np.zeros(50))
