"""Meshes of simple solids: closed, manifold, outward, and converging to the true volume at
the second order of a polygonal approximation."""

import numpy as np
import pytest

from motes.geometry.primitives import box_mesh, cylinder_mesh, sphere_mesh
from motes.surface.mesh import SurfaceMesh


def _surface(mesh):
    return SurfaceMesh(mesh.vertices, mesh.triangles)


@pytest.mark.parametrize("mesh", [box_mesh((1.0, 2.0, 3.0)), sphere_mesh(0.5),
                                  cylinder_mesh(0.3, 1.2)], ids=["box", "sphere", "cylinder"])
def test_primitives_are_closed_manifold_spheres_topologically(mesh):
    report = _surface(mesh).edge_report()
    assert report == {"boundary": 0, "non_manifold": 0, "euler": 2}
    assert _surface(mesh).volume() > 0  # counter-clockwise seen from outside


def test_box_volume_is_exact():
    assert _surface(box_mesh((1.0, 2.0, 3.0))).volume() == pytest.approx(6.0, rel=1e-15)


def test_sphere_volume_converges_at_second_order():
    errors = [abs(_surface(sphere_mesh(1.0, rings=n, segments=2 * n)).volume()
                  - 4.0 / 3.0 * np.pi) for n in (12, 24, 48)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert orders == pytest.approx([2.0, 2.0], abs=0.1)


def test_cylinder_is_the_inscribed_prism():
    # n segments: the regular n-gon of circumradius r has area (n/2) r² sin(2π/n).
    r, h, n = 0.3, 1.2, 48
    prism = 0.5 * n * r * r * np.sin(2 * np.pi / n) * h
    assert _surface(cylinder_mesh(r, h, segments=n)).volume() == pytest.approx(prism,
                                                                               rel=1e-12)
