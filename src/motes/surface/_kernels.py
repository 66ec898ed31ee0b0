"""Numba kernels of the fluid surface: densities, Yu & Turk's anisotropy, the colour field.

Every kernel gathers: a particle's sums run over the cells around it in cell order, a grid
slab's over the particles that reach it in a fixed (sorted) order, a vertex's over its
mesh neighbours, so results do not depend on the thread count.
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


@nb.njit(inline="always")
def _cell_span(value, lower, size, cells, reach):
    """The cells ``[first, last]`` along one axis within ``reach`` cells of ``value``'s."""
    c = math.floor((value - lower) / size)
    return max(0, c - reach), min(cells - 1, c + reach)


@nb.njit(inline="always")
def _gap(value, start, size):
    """Distance from ``value`` to the interval ``[start, start + size]`` (0 inside)."""
    return max(0.0, start - value, value - start - size)


@nb.njit(parallel=True, fastmath=False, cache=True)
def neighbourhood_moments(position, lower, size, cells, offsets, order, sorted_position, h,
                          radius, mass, density, mean, covariance, count):
    """SPH densities and Yu & Turk's (2013, eqs. 5–7) weighted moments, gathered from a
    :class:`~motes.neighbors.cells.CellGrid` (no neighbour lists).

    ``density`` (n,): ``ρ_i = m Σ_j W(|x_i − x_j|, h)`` (cubic spline, self included),
    kg/m³. With ``w_ij = 1 − (|x_i − x_j| / r)³`` within ``r = radius`` (self included,
    w = 1): ``mean`` (n, 3) ``Σ w x_j / Σ w``, ``covariance`` (n, 3, 3)
    ``Σ w (x_j − x̄)(x_j − x̄)ᵀ / Σ w``, ``count`` the neighbours within r (self excluded).
    """
    reach = math.ceil(radius / size)
    support_sq = 4.0 * h * h
    radius_sq = radius * radius
    inverse = 1.0 / (h * h * h)
    for i in nb.prange(position.shape[0]):
        # One pass over offsets d = x_j − x_i (self: d = 0, w = 1): with m = Σ w d / Σ w,
        # x̄ = x_i + m and C = Σ w d dᵀ / Σ w − m mᵀ.
        xi, yi, zi = position[i, 0], position[i, 1], position[i, 2]
        kernel_sum = _cubic(0.0)
        total = 1.0
        f0 = f1 = f2 = 0.0  # Σ w d
        s00 = s01 = s02 = s11 = s12 = s22 = 0.0  # Σ w d dᵀ (symmetric)
        found = 0
        ax0, ax1 = _cell_span(xi, lower[0], size, cells[0], reach)
        ay0, ay1 = _cell_span(yi, lower[1], size, cells[1], reach)
        az0, az1 = _cell_span(zi, lower[2], size, cells[2], reach)
        for ax in range(ax0, ax1 + 1):
            gap_x = _gap(xi, lower[0] + ax * size, size)
            for ay in range(ay0, ay1 + 1):
                # Only the cells of this column that the sphere reaches: its z-chord at
                # the column's nearest point (a third fewer candidates than the block).
                gap_y = _gap(yi, lower[1] + ay * size, size)
                chord_sq = radius_sq - gap_x * gap_x - gap_y * gap_y
                if chord_sq <= 0.0:
                    continue
                chord = math.sqrt(chord_sq)
                bz0 = max(az0, math.floor((zi - chord - lower[2]) / size))
                bz1 = min(az1, math.floor((zi + chord - lower[2]) / size))
                row = (ax * cells[1] + ay) * cells[2]
                for k in range(offsets[row + bz0], offsets[row + max(bz1, bz0 - 1) + 1]):
                    d0 = sorted_position[k, 0] - xi
                    d1 = sorted_position[k, 1] - yi
                    d2 = sorted_position[k, 2] - zi
                    r_sq = d0 * d0 + d1 * d1 + d2 * d2
                    if r_sq >= radius_sq or order[k] == i:
                        continue
                    r = math.sqrt(r_sq)
                    if r_sq < support_sq:
                        kernel_sum += _cubic(r / h)
                    t = r / radius
                    w = 1.0 - t * t * t
                    total += w
                    f0 += w * d0
                    f1 += w * d1
                    f2 += w * d2
                    s00 += w * d0 * d0
                    s01 += w * d0 * d1
                    s02 += w * d0 * d2
                    s11 += w * d1 * d1
                    s12 += w * d1 * d2
                    s22 += w * d2 * d2
                    found += 1
        density[i] = mass * inverse * kernel_sum
        m0, m1, m2 = f0 / total, f1 / total, f2 / total
        mean[i, 0] = xi + m0
        mean[i, 1] = yi + m1
        mean[i, 2] = zi + m2
        covariance[i, 0, 0] = s00 / total - m0 * m0
        covariance[i, 1, 1] = s11 / total - m1 * m1
        covariance[i, 2, 2] = s22 / total - m2 * m2
        covariance[i, 0, 1] = covariance[i, 1, 0] = s01 / total - m0 * m1
        covariance[i, 0, 2] = covariance[i, 2, 0] = s02 / total - m0 * m2
        covariance[i, 1, 2] = covariance[i, 2, 1] = s12 / total - m1 * m2
        count[i] = found


@nb.njit(inline="always")
def _jacobi_eigen(a, v):
    """Eigen-decompose the symmetric 3×3 ``a`` in place by cyclic Jacobi rotations (Golub &
    Van Loan, "Matrix Computations", §8.5): ``a`` ends diagonal (the eigenvalues), ``v``'s
    columns are the eigenvectors. Each rotation zeroes one off-diagonal entry; a few sweeps
    reach round-off, and repeated eigenvalues (an interior particle's nearly isotropic
    covariance) need no special case."""
    for r in range(3):
        for c in range(3):
            v[r, c] = 1.0 if r == c else 0.0
    for _ in range(12):
        off = a[0, 1] * a[0, 1] + a[0, 2] * a[0, 2] + a[1, 2] * a[1, 2]
        scale = a[0, 0] * a[0, 0] + a[1, 1] * a[1, 1] + a[2, 2] * a[2, 2]
        if off <= 1e-32 * scale or off == 0.0:
            return
        for p in range(2):
            for q in range(p + 1, 3):
                if a[p, q] == 0.0:
                    continue
                # The angle that zeroes a_pq: t = tan θ, the smaller root of
                # t² + 2 τ t − 1 = 0 with τ = (a_qq − a_pp) / (2 a_pq).
                tau = (a[q, q] - a[p, p]) / (2.0 * a[p, q])
                t = 1.0 / (abs(tau) + math.sqrt(1.0 + tau * tau))
                if tau < 0.0:
                    t = -t
                cos = 1.0 / math.sqrt(1.0 + t * t)
                sin = t * cos
                for k in range(3):  # a ← a J (columns p, q)
                    akp, akq = a[k, p], a[k, q]
                    a[k, p] = cos * akp - sin * akq
                    a[k, q] = sin * akp + cos * akq
                for k in range(3):  # a ← Jᵀ a (rows p, q)
                    apk, aqk = a[p, k], a[q, k]
                    a[p, k] = cos * apk - sin * aqk
                    a[q, k] = sin * apk + cos * aqk
                for k in range(3):  # v ← v J
                    vkp, vkq = v[k, p], v[k, q]
                    v[k, p] = cos * vkp - sin * vkq
                    v[k, q] = sin * vkp + cos * vkq


@nb.njit(parallel=True, fastmath=False, cache=True)
def ellipsoids(covariance, sparse, h, stretch, sparse_scale, quadric, extent, determinant):
    """Yu & Turk's (2013) kernel of each particle from its weighted covariance ``C_i``.

    ``C = R diag(σ) Rᵀ``; a full neighbourhood (``sparse`` False) keeps
    ``σ̃_k = max(σ_k, σ_max / k_r)`` (``k_r`` = ``stretch``) scaled to ``Π σ̃ = 1``, a sparse
    one ``σ̃ = k_n`` (``sparse_scale``). Out: ``quadric`` (n, 3, 3) ``M = GᵀG =
    R Σ̃⁻² Rᵀ / h²`` (1/m²), ``extent`` (n, 3) the support's half-widths ``2 √((M⁻¹)_aa)``
    (m), ``determinant`` (n,) ``det G = 1 / (Π σ̃ h³)`` (1/m³).
    """
    for i in nb.prange(covariance.shape[0]):
        a = covariance[i].copy()
        v = np.empty((3, 3))
        axes = np.empty(3)
        _jacobi_eigen(a, v)
        if sparse[i]:
            for k in range(3):
                axes[k] = sparse_scale
        else:
            largest = max(a[0, 0], a[1, 1], a[2, 2], 1e-300)
            product = 1.0
            for k in range(3):
                axes[k] = max(a[k, k], largest / stretch)
                product *= axes[k]
            unit = product ** (1.0 / 3.0)
            for k in range(3):
                axes[k] /= unit
        for r in range(3):
            reach_sq = 0.0
            for c in range(3):
                total = 0.0
                for k in range(3):
                    total += v[r, k] * v[c, k] / (axes[k] * axes[k])
                quadric[i, r, c] = total / (h * h)
                reach_sq += v[r, c] * v[r, c] * axes[c] * axes[c]
            extent[i, r] = 2.0 * h * math.sqrt(reach_sq)
        determinant[i] = 1.0 / (axes[0] * axes[1] * axes[2] * h * h * h)


@nb.njit(parallel=True, cache=True)
def counts_within(points, lower, size, cells, offsets, sorted_position, radius, out):
    """``out[p]``: how many sorted points of the grid lie within ``radius`` of ``points[p]``."""
    reach = math.ceil(radius / size)
    radius_sq = radius * radius
    for p in nb.prange(points.shape[0]):
        x, y, z = points[p, 0], points[p, 1], points[p, 2]
        ax0, ax1 = _cell_span(x, lower[0], size, cells[0], reach)
        ay0, ay1 = _cell_span(y, lower[1], size, cells[1], reach)
        az0, az1 = _cell_span(z, lower[2], size, cells[2], reach)
        found = 0
        for ax in range(ax0, ax1 + 1):
            for ay in range(ay0, ay1 + 1):
                row = (ax * cells[1] + ay) * cells[2]
                for k in range(offsets[row + az0], offsets[row + az1 + 1]):
                    dx = sorted_position[k, 0] - x
                    dy = sorted_position[k, 1] - y
                    dz = sorted_position[k, 2] - z
                    if dx * dx + dy * dy + dz * dz < radius_sq:
                        found += 1
        out[p] = found


@nb.njit(inline="always")
def _chord(a, b, c, centre, origin, cell, nodes):
    """Nodes ``[first, last]`` along an axis where ``a t² + 2 b t + c < 4`` (a > 0), with
    ``t`` the offset of node ``origin + k cell`` from ``centre``; empty if first > last."""
    disc = b * b - a * (c - 4.0)
    if disc <= 0.0:
        return 1, 0
    root = math.sqrt(disc)
    low = centre + (-b - root) / a - origin
    high = centre + (-b + root) / a - origin
    return max(0, math.ceil(low / cell)), min(nodes - 1, math.floor(high / cell))


@nb.njit(parallel=True, fastmath=True, cache=True)
def colour_field(centre, quadric, weight, order, xmin, xmax, origin, cell, shape, out):
    """``c(x) = Σ_j V_j det(G_j) P(|G_j (x − x̄_j)|)`` on the grid nodes (Yu & Turk, eq. 1).

    ``P`` is the cubic spline of support 2; ``quadric`` (n, 3, 3) holds ``M_j = G_jᵀ G_j``
    (1/m²), so ``|G_j d|² = dᵀ M_j d``, and ``weight`` ``V_j det(G_j)``. Each x-slab of
    ``out`` (nx, ny, nz) is summed by one thread over the particles whose support reaches
    it, in the order ``order`` (sorted by the support's lower x, ``xmin``; ``xmax`` its
    upper x): a fixed order of additions, whatever the thread count. Within a slab only
    the nodes inside each ellipsoid are visited: for a fixed x the ellipse's y-chord, for a
    fixed (x, y) the z-chord, both from the quadratic ``dᵀ M d = 4`` — the innermost loop
    runs along contiguous memory and never tests a node outside the support. (Fast-math
    here lets that loop vectorise: 2× faster, and the sums still run in a fixed order.)
    """
    nx, ny, nz = shape[0], shape[1], shape[2]
    n = order.shape[0]
    # Slabs dealt out in a stride coprime to nx: each thread's contiguous block of
    # iterations then holds slabs from all over the fluid, not one end of it.
    stride = _coprime_stride(nx)
    for t in nb.prange(nx):
        ix = (t * stride) % nx
        x = origin[0] + ix * cell
        for s in range(n):
            j = order[s]
            if xmin[j] > x:
                break  # sorted by xmin: no later particle reaches this slab
            if xmax[j] < x:
                continue
            m = quadric[j]
            m00, m11, m22 = m[0, 0], m[1, 1], m[2, 2]
            m01, m02, m12 = m[0, 1], m[0, 2], m[1, 2]
            dx = x - centre[j, 0]
            # q²(dy, dz) at this dx, minimised over dz (dz* = −(m02 dx + m12 dy) / m22):
            # a dy² + 2 b dy + c, whose chord < 4 holds the slab's ellipse.
            a = m11 - m12 * m12 / m22
            b = dx * (m01 - m02 * m12 / m22)
            c = dx * dx * (m00 - m02 * m02 / m22)
            iy0, iy1 = _chord(a, b, c, centre[j, 1], origin[1], cell, ny)
            w = weight[j]
            for iy in range(iy0, iy1 + 1):
                dy = origin[1] + iy * cell - centre[j, 1]
                bz = m02 * dx + m12 * dy
                cz = m00 * dx * dx + 2.0 * m01 * dx * dy + m11 * dy * dy
                iz0, iz1 = _chord(m22, bz, cz, centre[j, 2], origin[2], cell, nz)
                row = out[ix, iy]
                for iz in range(iz0, iz1 + 1):
                    dz = origin[2] + iz * cell - centre[j, 2]
                    q_sq = cz + dz * (2.0 * bz + m22 * dz)
                    row[iz] += w * _cubic(math.sqrt(max(q_sq, 0.0)))


@nb.njit(cache=True)
def _coprime_stride(n):
    """The integer nearest 0.618 n (at least 1) that shares no factor with ``n``."""
    stride = max(1, int(0.618 * n))
    while math.gcd(stride, n) != 1:
        stride += 1
    return stride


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
