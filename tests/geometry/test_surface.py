"""Surface samples: about one spacing apart, on the surface (or ``inset`` inside it)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from motes.geometry.mesh import TriangleMesh
from motes.geometry.surface import box_samples, cylinder_samples, mesh_samples, sphere_samples

SPACING = 0.01


def _nearest(samples: np.ndarray) -> np.ndarray:
    distance, _ = cKDTree(samples).query(samples, k=2)
    return distance[:, 1]


def _cube() -> TriangleMesh:
    corners = np.array([[x, y, z] for x in (-0.05, 0.05) for y in (-0.05, 0.05)
                        for z in (-0.05, 0.05)])
    faces = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
             [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    return TriangleMesh(vertices=corners, triangles=np.array(faces))


def test_sphere_and_mesh_samples_are_about_one_spacing_apart():
    sphere = sphere_samples([0, 0, 0], 0.1, SPACING)
    np.testing.assert_allclose(np.linalg.norm(sphere, axis=1), 0.1)
    square = TriangleMesh(vertices=np.array([[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0], [0, 0.1, 0.]]),
                          triangles=np.array([[0, 1, 2], [0, 2, 3]]))
    for samples in (sphere, mesh_samples(square, SPACING)):
        nearest = _nearest(samples)
        assert nearest.min() >= 0.5 * SPACING and nearest.max() <= 1.2 * SPACING


@pytest.mark.parametrize("size", [[0.2, 0.1], [0.1, 0.06, 0.04]])
def test_box_samples_cover_the_faces_at_most_a_spacing_apart(size):
    samples = box_samples(size, SPACING, inset=0.5 * SPACING)
    half = 0.5 * (np.asarray(size) - SPACING)
    # Every sample lies on a face of the inset box, none inside it.
    on_face = np.isclose(np.abs(samples), half, atol=1e-12).any(axis=1)
    assert on_face.all() and np.all(np.abs(samples) <= half + 1e-12)
    assert len(np.unique(samples.round(12), axis=0)) == len(samples)
    assert _nearest(samples).min() > SPACING * 0.5 and _nearest(samples).max() <= SPACING + 1e-12
    if len(size) == 2:  # the perimeter: one sample per spacing of it
        assert len(samples) == pytest.approx(2 * (half.sum() * 2) / SPACING, abs=4)


def test_cylinder_samples_lie_on_the_side_and_the_caps():
    samples = cylinder_samples(0.05, 0.1, SPACING, inset=0.5 * SPACING)
    rho = np.linalg.norm(samples[:, :2], axis=1)
    side = np.isclose(rho, 0.045)
    caps = np.isclose(np.abs(samples[:, 2]), 0.045)
    assert np.all(side | caps) and np.all(rho <= 0.045 + 1e-12)
    assert _nearest(samples).max() <= 1.2 * SPACING


def test_mesh_samples_move_inside_by_the_inset():
    samples = mesh_samples(_cube(), SPACING, inset=0.5 * SPACING)
    # Each sample sits half a spacing inside the face it came from: on the inset cube.
    assert np.allclose(np.abs(samples).max(axis=1), 0.045)
    assert np.all(np.abs(samples) <= 0.045 + 1e-12)


def test_a_surface_smaller_than_its_inset_is_refused():
    with pytest.raises(ValueError, match="no surface"):
        box_samples([0.01, 0.2], SPACING, inset=0.006)
    with pytest.raises(ValueError, match="no surface"):
        sphere_samples([0, 0], 0.004, SPACING, dim=2, inset=0.005)
