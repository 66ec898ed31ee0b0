"""Lattice cells inside closed triangle meshes, checked against exact volumes."""

from __future__ import annotations

import numpy as np
import pytest

from motes.geometry.mesh import TriangleMesh, inside, lattice_inside


def _cube(low: float, high: float) -> TriangleMesh:
    corners = np.array([[x, y, z] for x in (low, high) for y in (low, high)
                        for z in (low, high)], dtype=float)
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4),
             (1, 5, 7, 3)]
    triangles = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return TriangleMesh(vertices=corners, triangles=np.array(triangles))


def _torus(major: float, minor: float, around: int = 96, tube: int = 48) -> TriangleMesh:
    u = 2 * np.pi * np.arange(around) / around
    v = 2 * np.pi * np.arange(tube) / tube
    uu, vv = np.meshgrid(u, v, indexing="ij")
    vertices = np.stack([(major + minor * np.cos(vv)) * np.cos(uu),
                         (major + minor * np.cos(vv)) * np.sin(uu),
                         minor * np.sin(vv)], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(around), np.arange(tube), indexing="ij")
    a, b = i * tube + j, ((i + 1) % around) * tube + j
    c, d = ((i + 1) % around) * tube + (j + 1) % tube, i * tube + (j + 1) % tube
    triangles = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                                np.stack([a, c, d], -1).reshape(-1, 3)])
    return TriangleMesh(vertices=vertices, triangles=triangles)


def test_a_cube_mesh_holds_exactly_the_block_lattice():
    points = lattice_inside(_cube(0.0, 0.1), 0.01)
    assert len(points) == 1000  # 10³ cells, centres half a spacing in
    np.testing.assert_allclose(points.min(axis=0), 0.005)


def test_points_inside_and_outside_a_cube():
    cube = _cube(-1.0, 1.0)
    points = np.array([[0.0, 0.0, 0.0], [0.99, -0.99, 0.5], [1.01, 0.0, 0.0],
                       [0.0, 0.0, -3.0]])
    assert list(inside(cube, points)) == [True, True, False, False]


@pytest.mark.parametrize("spacing", [0.01, 0.005])
def test_torus_lattice_volume_matches_two_pi_squared_r_squared_big_r(spacing):
    major, minor = 0.1, 0.045
    volume = len(lattice_inside(_torus(major, minor), spacing)) * spacing**3
    exact = 2 * np.pi**2 * major * minor**2
    # The faceted torus is 0.2 % smaller than the smooth one; lattice noise at d = r/4.5.
    assert volume == pytest.approx(exact, rel=0.02)
