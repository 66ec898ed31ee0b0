"""Numba kernels of the fluid surface: densities, Yu & Turk's anisotropy, the colour field.

Every kernel gathers: a particle's sums run over its own neighbour list, a grid plane's
over the particles that reach it in a fixed (sorted) order, so results do not depend on
the thread count.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np


@nb.njit(inline="always")
def _cubic(q):
    """The cubic spline of support 2 in q = r/h, 3-D normalisation (1/π) (Monaghan 1992)."""
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return (1.0 - 1.5 * q * q + 0.75 * q * q * q) / math.pi
    t = 2.0 - q
    return 0.25 * t * t * t / math.pi


@nb.njit(parallel=True, fastmath=False, cache=True)
def densities(position, starts, indices, h, mass, out):
    """``ρ_i = m Σ_j W(|x_i − x_j|, h)`` (self included), kg/m³."""
    inverse = 1.0 / (h * h * h)
    for i in nb.prange(position.shape[0]):
        total = _cubic(0.0)
        for k in range(starts[i], starts[i + 1]):
            j = indices[k]
            dx = position[i, 0] - position[j, 0]
            dy = position[i, 1] - position[j, 1]
            dz = position[i, 2] - position[j, 2]
            total += _cubic(math.sqrt(dx * dx + dy * dy + dz * dz) / h)
        out[i] = mass * inverse * total


@nb.njit(parallel=True, fastmath=False, cache=True)
def weighted_moments(position, starts, indices, radius, mean, covariance, count):
    """Yu & Turk 2013, eqs. 5–7: the weighted mean and covariance of each neighbourhood.

    ``w_ij = 1 − (|x_i − x_j| / r)³`` within ``r`` (self included, w = 1); ``mean`` (n, 3)
    is ``Σ w x_j / Σ w`` and ``covariance`` (n, 3, 3) ``Σ w (x_j − x̄)(x_j − x̄)ᵀ / Σ w``;
    ``count`` the neighbours within ``r`` (self excluded).
    """
    for i in nb.prange(position.shape[0]):
        # One pass over offsets d = x_j − x_i (self: d = 0, w = 1): with m = Σ w d / Σ w,
        # x̄ = x_i + m and C = Σ w d dᵀ / Σ w − m mᵀ.
        total = 1.0
        first = np.zeros(3)
        second = np.zeros((3, 3))
        d = np.empty(3)
        found = 0
        for k in range(starts[i], starts[i + 1]):
            j = indices[k]
            for a in range(3):
                d[a] = position[j, a] - position[i, a]
            r = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
            if r < radius:
                w = 1.0 - (r / radius) ** 3
                total += w
                for a in range(3):
                    first[a] += w * d[a]
                    for b in range(3):
                        second[a, b] += w * d[a] * d[b]
                found += 1
        for a in range(3):
            mean[i, a] = position[i, a] + first[a] / total
        for a in range(3):
            for b in range(3):
                covariance[i, a, b] = (second[a, b] / total
                                       - (first[a] / total) * (first[b] / total))
        count[i] = found


@nb.njit(parallel=True, fastmath=False, cache=True)
def colour_field(centre, transform, determinant, volume, order, zmin, zmax, origin, cell,
                 shape, out):
    """``c(x) = Σ_j V_j det(G_j) P(|G_j (x − x̄_j)|)`` on the grid nodes (Yu & Turk, eq. 1).

    ``P`` is the cubic spline of support 2; ``transform`` (n, 3, 3) holds each ``G_j`` (1/m),
    ``determinant`` its determinant. Each z-plane of ``out`` (nx, ny, nz) is summed by one
    thread over the particles whose support reaches it, in the order ``order`` (sorted by
    the support's lower z, ``zmin``; ``zmax`` its upper z): a fixed order of additions.
    """
    nx, ny, nz = shape[0], shape[1], shape[2]
    n = order.shape[0]
    for kz in nb.prange(nz):
        z = origin[2] + kz * cell
        for s in range(n):
            j = order[s]
            if zmin[j] > z:
                break  # sorted by zmin: no later particle reaches this plane
            if zmax[j] < z:
                continue
            g = transform[j]
            # The support |G r| < 2 lies in a sphere of radius reach (2h times the longest
            # axis): a box of that half-width holds its nodes.
            cx, cy, cz = centre[j, 0], centre[j, 1], centre[j, 2]
            reach = zmax[j] - cz
            ix0 = max(0, math.floor((cx - reach - origin[0]) / cell))
            ix1 = min(nx - 1, math.ceil((cx + reach - origin[0]) / cell))
            iy0 = max(0, math.floor((cy - reach - origin[1]) / cell))
            iy1 = min(ny - 1, math.ceil((cy + reach - origin[1]) / cell))
            dz = z - cz
            weight = volume[j] * determinant[j]
            for ix in range(ix0, ix1 + 1):
                dx = origin[0] + ix * cell - cx
                for iy in range(iy0, iy1 + 1):
                    dy = origin[1] + iy * cell - cy
                    u0 = g[0, 0] * dx + g[0, 1] * dy + g[0, 2] * dz
                    u1 = g[1, 0] * dx + g[1, 1] * dy + g[1, 2] * dz
                    u2 = g[2, 0] * dx + g[2, 1] * dy + g[2, 2] * dz
                    q = math.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
                    if q < 2.0:
                        out[ix, iy, kz] += weight * _cubic(q)


@nb.njit(parallel=True, cache=True)
def smooth_vertices(vertices, starts, neighbours, weights, out):
    """One weighted Laplacian step: ``v_i' = v_i + w_i (mean_j v_j − v_i)`` over the mesh
    neighbours j of i (a gather, so independent of the thread count)."""
    for i in nb.prange(vertices.shape[0]):
        first, stop = starts[i], starts[i + 1]
        if stop == first:
            for c in range(3):
                out[i, c] = vertices[i, c]
            continue
        for c in range(3):
            total = 0.0
            for q in range(first, stop):
                total += vertices[neighbours[q], c]
            out[i, c] = vertices[i, c] + weights[i] * (total / (stop - first) - vertices[i, c])


@nb.njit(cache=True)
def vertex_neighbours(triangles, n):
    """CSR lists of each vertex's neighbours along the mesh's edges, each once, sorted.

    Every triangle gives each of its corners the other two; a vertex's list is then sorted
    and its repeats (an edge shared by two triangles) dropped.
    """
    counts = np.zeros(n + 1, dtype=np.int64)
    for t in range(triangles.shape[0]):
        for c in range(3):
            counts[triangles[t, c] + 1] += 2
    offsets = np.cumsum(counts)
    fill = offsets[:-1].copy()
    raw = np.empty(offsets[-1], dtype=np.int64)
    for t in range(triangles.shape[0]):
        for c in range(3):
            v = triangles[t, c]
            raw[fill[v]] = triangles[t, (c + 1) % 3]
            raw[fill[v] + 1] = triangles[t, (c + 2) % 3]
            fill[v] += 2
    unique = np.zeros(n + 1, dtype=np.int64)
    for v in range(n):
        block = np.sort(raw[offsets[v]: offsets[v + 1]])
        kept = 0
        for q in range(block.shape[0]):
            if q == 0 or block[q] != block[q - 1]:
                raw[offsets[v] + kept] = block[q]
                kept += 1
        unique[v + 1] = kept
    starts = np.cumsum(unique)
    neighbours = np.empty(starts[-1], dtype=np.int64)
    for v in range(n):
        for q in range(unique[v + 1]):
            neighbours[starts[v] + q] = raw[offsets[v] + q]
    return starts, neighbours
