"""Surface samples of static obstacles, and lattice shells of bodies: spacing, coverage,
and that a shell is the outer cells of the solid's lattice."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from motes.geometry.mesh import TriangleMesh
from motes.geometry.shell import lattice_shell
from motes.geometry.surface import mesh_samples, sphere_samples

SPACING = 0.01


def test_sphere_and_mesh_samples_are_about_one_spacing_apart():
    sphere = sphere_samples([0, 0, 0], 0.1, SPACING)
    np.testing.assert_allclose(np.linalg.norm(sphere, axis=1), 0.1)
    square = TriangleMesh(vertices=np.array([[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0], [0, 0.1, 0.]]),
                          triangles=np.array([[0, 1, 2], [0, 2, 3]]))
    for samples in (sphere, mesh_samples(square, SPACING)):
        nearest, _ = cKDTree(samples).query(samples, k=2)
        assert nearest[:, 1].min() >= 0.5 * SPACING and nearest[:, 1].max() <= 1.2 * SPACING


@pytest.mark.parametrize("size", [[0.2, 0.1], [0.1, 0.06, 0.04]])
def test_a_box_shell_is_its_two_outer_layers_of_whole_cells(size):
    half = 0.5 * np.asarray(size)
    points, volume = lattice_shell(lambda p: np.ones(len(p), bool), -half, half, SPACING, 2)
    assert volume == pytest.approx(SPACING ** len(size), rel=1e-9)
    cells = np.round(np.asarray(size) / SPACING).astype(int)
    inner = np.maximum(cells - 4, 0)
    assert len(points) == np.prod(cells) - np.prod(inner)
    # Each point is a cell centre within two cells of a face.
    depth = (half - np.abs(points)).min(axis=1)
    assert depth.min() == pytest.approx(0.5 * SPACING) and depth.max() == pytest.approx(
        1.5 * SPACING)


def test_a_disc_shell_covers_its_rim_and_fits_its_cells_to_the_box():
    points, volume = lattice_shell(lambda p: np.linalg.norm(p, axis=1) < 0.1, [-0.1, -0.1],
                                   [0.1, 0.1], 0.0095, 2)
    assert volume == pytest.approx((0.2 / 21) ** 2)  # 21 cells fit 0.2 m exactly
    rho = np.linalg.norm(points, axis=1)
    assert rho.max() < 0.1 and rho.min() > 0.1 - 3 * 0.0095
    # No gap in the rim: every direction meets a sample within a cell of the circle.
    angle = np.arctan2(points[:, 1], points[:, 0])
    assert np.diff(np.sort(angle)).max() < 0.0095 / 0.09


def test_a_solid_with_no_cell_is_refused():
    with pytest.raises(ValueError, match="no lattice cell"):
        lattice_shell(lambda p: np.zeros(len(p), bool), [0, 0], [1, 1], 0.1, 2)
