"""Numba kernels of Akinci et al.'s surface tension (see :mod:`motes.sph.fluid`)."""

from __future__ import annotations

import math

import numba as nb


@nb.njit(inline="always")
def _cohesion(r, h, normaliser):
    """Akinci et al. 2013, eq. 2: attraction for h/2 < r < h, repulsion closer."""
    if r >= h or r <= 0.0:
        return 0.0
    shape = (h - r) ** 3 * r**3
    if 2.0 * r <= h:
        shape = 2.0 * shape - h**6 / 64.0
    return normaliser * shape


@nb.njit(parallel=True, fastmath=True, cache=True)
def surface_normals(mass, density, n_fluid, starts, indices, gradients, h, out):
    """``n_i = h Σ_j (m_j/ρ_j) ∇W_ij`` over fluid neighbours (Akinci et al. 2013, eq. 3).

    Zero deep inside, pointing inward-to-outward across the surface (it is the scaled
    gradient of the colour field), of length ~1 at the free surface. ``out`` is (n, 3).
    """
    for i in nb.prange(n_fluid):
        n0 = 0.0
        n1 = 0.0
        n2 = 0.0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            if j >= n_fluid:
                continue
            weight = h * mass[j] / density[j]
            n0 += weight * gradients[q, 0]
            n1 += weight * gradients[q, 1]
            n2 += weight * gradients[q, 2]
        out[i, 0] = n0
        out[i, 1] = n1
        out[i, 2] = n2


@nb.njit(parallel=True, fastmath=True, cache=True)
def surface_tension_accelerations(position, mass, density, normals, n_fluid, starts, indices,
                                  h, gamma, normaliser, rest_density, out):
    """Add Akinci et al. 2013's cohesion and curvature accelerations into ``out`` (n, 3).

    Per pair, ``K_ij (−γ m_j C(r) x_ij/r − γ (n_i − n_j))`` with ``K_ij = 2ρ0/(ρ_i + ρ_j)``
    (eqs. 1, 5, 6, divided by m_i): both terms are antisymmetric in i, j, so momentum is
    conserved; ``K_ij`` strengthens the pull on the thin neighbourhoods of the surface.
    """
    for i in nb.prange(n_fluid):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            if j >= n_fluid:
                continue
            d0 = position[i, 0] - position[j, 0]
            d1 = position[i, 1] - position[j, 1]
            d2 = position[i, 2] - position[j, 2]
            r = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            if r <= 0.0 or r >= h:
                continue
            correction = 2.0 * rest_density / (density[i] + density[j])
            pull = -gamma * mass[j] * _cohesion(r, h, normaliser) / r
            a0 += correction * (pull * d0 - gamma * (normals[i, 0] - normals[j, 0]))
            a1 += correction * (pull * d1 - gamma * (normals[i, 1] - normals[j, 1]))
            a2 += correction * (pull * d2 - gamma * (normals[i, 2] - normals[j, 2]))
        out[i, 0] += a0
        out[i, 1] += a1
        out[i, 2] += a2
