"""Points about one spacing apart on the surfaces of solids: what a fluid sees of a static
obstacle (Akinci et al. 2012 samples; their volumes come from
:func:`motes.sph.boundary.boundary_volumes`)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from motes.geometry.mesh import TriangleMesh

__all__ = ["mesh_samples", "sphere_samples", "thin"]


def sphere_samples(center: ArrayLike, radius: float, spacing: float, dim: int = 3
                   ) -> NDArray[np.float64]:
    """Samples about ``spacing`` apart on a sphere (Fibonacci lattice) or circle, (m, d)."""
    center = np.asarray(center, float)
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


def thin(points: NDArray[np.float64], distance: float) -> NDArray[np.float64]:
    """Drop points nearer than ``distance`` to an earlier kept point (greedy, in order)."""
    tree = cKDTree(points)
    keep = np.ones(len(points), dtype=bool)
    for i, j in sorted(tree.query_pairs(distance)):
        if keep[i]:
            keep[j] = False
    return np.asarray(points[keep])


def mesh_samples(mesh: TriangleMesh, spacing: float) -> NDArray[np.float64]:
    """Samples about ``spacing`` apart over every triangle of ``mesh`` (a barycentric
    lattice per triangle; the copies along shared edges thinned away), shape (m, 3)."""
    a, b, c = (mesh.vertices[mesh.triangles[:, k]] for k in range(3))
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
