"""Numba kernels of triangle-mesh queries (see :mod:`motes.geometry.mesh`)."""

from __future__ import annotations

import numba as nb
import numpy as np

# A ray direction off every lattice axis and diagonal, so that rays from lattice points
# do not graze the edges and vertices of axis-aligned meshes.
_RAY = np.array([1.0, 0.0117 * np.sqrt(2.0), 0.0093 * np.sqrt(3.0)])


@nb.njit(parallel=True, cache=True)
def crossings(points, a, b, c, ray):
    """How many triangles the ray ``p + t·ray`` (t > 0) crosses, for each point (n,).

    Möller & Trumbore, "Fast, minimum storage ray/triangle intersection", JGT 2(1), 1997.
    """
    n = points.shape[0]
    out = np.zeros(n, dtype=np.int64)
    for i in nb.prange(n):
        count = 0
        for f in range(a.shape[0]):
            e1x, e1y, e1z = b[f, 0] - a[f, 0], b[f, 1] - a[f, 1], b[f, 2] - a[f, 2]
            e2x, e2y, e2z = c[f, 0] - a[f, 0], c[f, 1] - a[f, 1], c[f, 2] - a[f, 2]
            px = ray[1] * e2z - ray[2] * e2y
            py = ray[2] * e2x - ray[0] * e2z
            pz = ray[0] * e2y - ray[1] * e2x
            det = e1x * px + e1y * py + e1z * pz
            if abs(det) < 1e-300:
                continue
            inv = 1.0 / det
            tx, ty, tz = points[i, 0] - a[f, 0], points[i, 1] - a[f, 1], points[i, 2] - a[f, 2]
            u = (tx * px + ty * py + tz * pz) * inv
            if u < 0.0 or u > 1.0:
                continue
            qx = ty * e1z - tz * e1y
            qy = tz * e1x - tx * e1z
            qz = tx * e1y - ty * e1x
            v = (ray[0] * qx + ray[1] * qy + ray[2] * qz) * inv
            if v < 0.0 or u + v > 1.0:
                continue
            if (e2x * qx + e2y * qy + e2z * qz) * inv > 0.0:
                count += 1
        out[i] = count
    return out
