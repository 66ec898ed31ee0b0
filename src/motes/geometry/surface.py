"""Points about one spacing apart on the surfaces of solids: what a fluid sees of them.

Every sampler returns points in the solid's own frame (about its centre), shape (m, d).
``inset`` moves the samples that far inside the surface: a fluid keeps half a spacing
from boundary samples, as it does from a tank's walls, so samples half a spacing inside
the faces put the water against the true surface (a floating body then displaces the
volume it has; with samples on the faces it displaces an extra skin of water).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from motes.geometry.mesh import TriangleMesh

__all__ = ["box_samples", "cylinder_samples", "mesh_samples", "sphere_samples", "thin"]


def _check(spacing: float, inset: float) -> None:
    if not spacing > 0 or inset < 0:
        raise ValueError(f"surface samples need spacing > 0 and inset ≥ 0, got {spacing}, "
                         f"{inset}")


def sphere_samples(center: ArrayLike, radius: float, spacing: float, dim: int = 3,
                   inset: float = 0.0) -> NDArray[np.float64]:
    """Samples about ``spacing`` apart on a sphere (Fibonacci lattice) or circle of radius
    ``radius − inset``, (m, d)."""
    _check(spacing, inset)
    center = np.asarray(center, float)
    radius = radius - inset
    if not radius > 0:
        raise ValueError(f"a sphere of radius {radius + inset} has no surface {inset} inside")
    if dim == 2:
        count = max(8, math.ceil(2 * math.pi * radius / spacing))
        angle = 2 * math.pi * np.arange(count) / count
        return center + radius * np.column_stack([np.cos(angle), np.sin(angle)])
    count = max(12, math.ceil(4 * math.pi * radius**2 / spacing**2))
    k = np.arange(count) + 0.5
    polar = np.arccos(1 - 2 * k / count)
    azimuth = math.pi * (1 + math.sqrt(5)) * k
    unit = np.column_stack([np.cos(azimuth) * np.sin(polar), np.sin(azimuth) * np.sin(polar),
                            np.cos(polar)])
    return center + radius * unit


def _grid(length: float, spacing: float) -> NDArray[np.float64]:
    """Evenly spaced coordinates from −length/2 to length/2, both ends included, no more
    than ``spacing`` apart."""
    return np.linspace(-0.5 * length, 0.5 * length, max(1, math.ceil(length / spacing)) + 1)


def box_samples(size: ArrayLike, spacing: float, inset: float = 0.0) -> NDArray[np.float64]:
    """Samples at most ``spacing`` apart on the faces of a box of edges ``size − 2 inset``
    centred at the origin (2-D: its perimeter), (m, d); corners and edges once."""
    _check(spacing, inset)
    edges = np.asarray(size, dtype=np.float64) - 2.0 * inset
    if edges.shape not in ((2,), (3,)) or np.any(edges <= 0):
        raise ValueError(f"a box of size {np.asarray(size).tolist()} has no surface {inset} "
                         "inside")
    axes = [_grid(length, spacing) for length in edges]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(edges))
    on_face = np.any(np.isclose(np.abs(grid), 0.5 * edges, rtol=0.0,
                                atol=1e-9 * float(edges.max())), axis=1)
    return np.asarray(grid[on_face])


def cylinder_samples(radius: float, height: float, spacing: float, inset: float = 0.0
                     ) -> NDArray[np.float64]:
    """Samples about ``spacing`` apart on a closed cylinder along z, centred at the origin,
    of radius ``radius − inset`` and height ``height − 2 inset``: rings on the side, and
    rings filling the two caps, (m, 3)."""
    _check(spacing, inset)
    r, h = radius - inset, height - 2.0 * inset
    if not (r > 0 and h > 0):
        raise ValueError(f"a cylinder r = {radius}, h = {height} has no surface {inset} inside")
    count = max(8, math.ceil(2 * math.pi * r / spacing))
    angle = 2 * math.pi * np.arange(count) / count
    ring = r * np.column_stack([np.cos(angle), np.sin(angle)])
    side = [np.column_stack([ring, np.full(count, z)]) for z in _grid(h, spacing)]
    caps = [np.zeros((1, 2))]
    for rho in np.linspace(0.0, r, max(1, math.ceil(r / spacing)) + 1)[1:-1]:
        n = max(6, math.ceil(2 * math.pi * rho / spacing))
        a = 2 * math.pi * np.arange(n) / n
        caps.append(rho * np.column_stack([np.cos(a), np.sin(a)]))
    disc = np.concatenate(caps)
    ends = [np.column_stack([disc, np.full(len(disc), z)]) for z in (-0.5 * h, 0.5 * h)]
    return np.concatenate([*side, *ends])


def thin(points: NDArray[np.float64], distance: float) -> NDArray[np.float64]:
    """Drop points nearer than ``distance`` to an earlier kept point (greedy, in order)."""
    tree = cKDTree(points)
    keep = np.ones(len(points), dtype=bool)
    for i, j in sorted(tree.query_pairs(distance)):
        if keep[i]:
            keep[j] = False
    return np.asarray(points[keep])


def _inset_vertices(mesh: TriangleMesh, inset: float) -> NDArray[np.float64]:
    """Vertices moved ``inset`` inside every face they touch: per vertex, the least-squares
    displacement d with ``d·n_f = −inset`` for each adjacent face normal n_f (the
    pseudo-inverse keeps it ``−inset n`` where the faces are flat, and puts a cube's corner
    on the corner of the inset cube)."""
    a, b, c = (mesh.vertices[mesh.triangles[:, k]] for k in range(3))
    normal = np.cross(b - a, c - a)
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    outer = np.zeros((len(mesh.vertices), 3, 3))
    pull = np.zeros((len(mesh.vertices), 3))
    for k in range(3):
        np.add.at(outer, mesh.triangles[:, k], normal[:, :, None] * normal[:, None, :])
        np.add.at(pull, mesh.triangles[:, k], -inset * normal)
    shift = np.einsum("vij,vj->vi", np.linalg.pinv(outer, rcond=1e-6, hermitian=True), pull)
    return np.asarray(mesh.vertices + shift)


def mesh_samples(mesh: TriangleMesh, spacing: float, inset: float = 0.0
                 ) -> NDArray[np.float64]:
    """Samples about ``spacing`` apart over every triangle of ``mesh`` (a barycentric
    lattice per triangle; the copies along shared edges thinned away), shape (m, 3).

    With ``inset`` the samples lie that far inside a closed, outward-oriented mesh: on the
    triangles of the mesh whose vertices have moved in (:func:`_inset_vertices`).
    """
    _check(spacing, inset)
    vertices = _inset_vertices(mesh, inset) if inset > 0 else mesh.vertices
    a, b, c = (vertices[mesh.triangles[:, k]] for k in range(3))
    longest = np.maximum.reduce([np.linalg.norm(b - a, axis=1), np.linalg.norm(c - b, axis=1),
                                 np.linalg.norm(a - c, axis=1)])
    divisions_of = np.maximum(1, np.ceil(longest / spacing)).astype(int)
    chunks = []
    for divisions in np.unique(divisions_of):
        chosen = divisions_of == divisions
        i, j = np.meshgrid(np.arange(divisions + 1), np.arange(divisions + 1), indexing="ij")
        below = (i + j) <= divisions
        u, v = i[below] / divisions, j[below] / divisions
        base, edge1, edge2 = a[chosen], b[chosen] - a[chosen], c[chosen] - a[chosen]
        points = (base[:, None, :] + u[None, :, None] * edge1[:, None, :]
                  + v[None, :, None] * edge2[:, None, :])
        chunks.append(points.reshape(-1, 3))
    return thin(np.concatenate(chunks), 0.5 * spacing)
