"""The metrics against their definitions, computed here with numpy."""
import numpy as np
import pytest

import tstn


@pytest.fixture(scope="module")
def pair(body):
    a = tstn.load_motion("walk", body, seconds=0.5)
    b = tstn.load_motion("walk", body, [0.5, 0.0, 0.0, 0.0, 0.0, 1.0], seconds=0.5)
    return a, b


def test_rmsd(pair):
    a, b = pair
    A, B = a.vertices, b.vertices
    per_frame = np.sqrt(((A - B) ** 2).sum(axis=2).mean(axis=1))
    series = tstn.rmsd(a, b)
    np.testing.assert_allclose(series["per_frame"], per_frame, rtol=1e-12)
    assert series["mean"] == pytest.approx(per_frame.mean(), rel=1e-12)
    assert series["worst_frame"] == int(per_frame.argmax())
    assert tstn.rmsd(a.mesh(2), b.mesh(2)) == pytest.approx(per_frame[2], rel=1e-12)
    assert tstn.rmsd(A[2], B[2]) == pytest.approx(per_frame[2], rel=1e-12)  # bare arrays


def test_vertex_hausdorff_against_brute_force(pair):
    a, b = pair
    A, B = a[4], b[4]
    d = np.linalg.norm(A[:, None, :] - B[None, :, :], axis=2)
    h = tstn.vertex_hausdorff(A, B)
    assert h["a_to_b"] == pytest.approx(d.min(axis=1).max(), rel=1e-12)
    assert h["b_to_a"] == pytest.approx(d.min(axis=0).max(), rel=1e-12)
    assert h["value"] == max(h["a_to_b"], h["b_to_a"])
    assert h["where_a"] == int(d.min(axis=1).argmax())


def test_surface_hausdorff_is_bounded_by_the_vertex_one(pair, body):
    a, b = pair
    s = tstn.surface_hausdorff(a.mesh(0), b.mesh(0), error_bound=1e-4)
    v = tstn.vertex_hausdorff(a.mesh(0), b.mesh(0))["value"]
    assert 0 < s["value"] <= v + s["bound"] and s["bound"] <= 1e-4
    assert tstn.surface_hausdorff(a.mesh(0), a.mesh(0))["value"] <= 1e-4


def test_velocity_and_edge_error(pair, body):
    a, b = pair
    A, B = a.vertices, b.vertices
    dv = (B[1:] - B[:-1]) - (A[1:] - A[:-1])
    v = tstn.velocity_error(a, b)
    assert v["l2"] == pytest.approx(np.linalg.norm(dv, axis=2).mean(), rel=1e-9)
    assert v["terms"] == dv.shape[0] * dv.shape[1]
    F = body.faces
    edges = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    ref = body.rest()
    length = lambda V: np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)
    rel = np.abs(length(B[3]) / length(ref.vertices) - 1)
    e = tstn.edge_error(ref, B[3])
    assert e["mean"] == pytest.approx(rel.mean(), rel=1e-9) and e["max"] == pytest.approx(rel.max(), rel=1e-9)
    assert e["terms"] == len(edges)


def test_contact_score_is_precision_and_recall_of_the_contacts(pair, body):
    a, _ = pair
    c = tstn.contact_score(a, a, body, epsilon=0.05)
    assert c["precision"] == c["recall"] == c["f1"] == 1.0
    assert c["true_positives"] == c["truth_contacts"] == c["predicted_contacts"] > 0
    # Against another motion: truth and prediction swap roles, precision and recall swap values.
    other = tstn.load_motion("squat", body, seconds=0.5)
    ab, ba = tstn.contact_score(a, other, body, epsilon=0.05), tstn.contact_score(other, a, "procedural:1000", epsilon=0.05)
    assert ab["truth_contacts"] == ba["predicted_contacts"] and ab["predicted_contacts"] == ba["truth_contacts"]
    assert ab["precision"] == pytest.approx(ba["recall"]) and ab["recall"] == pytest.approx(ba["precision"])
    assert ab["f1"] < 1.0
    assert ab["precision"] == pytest.approx(ab["true_positives"] / ab["predicted_contacts"])
