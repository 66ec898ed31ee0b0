"""Numba kernels of radial pair forces, gathered per particle over CSR neighbour lists."""

from __future__ import annotations

import numba as nb
import numpy as np

from motes.neighbors.images import image_lengths, nearest


@nb.njit(parallel=True, fastmath=True, cache=True)
def lennard_jones(position, starts, indices, periodic, box, epsilon, sigma, cutoff, shift,
                  out, energy, virial):
    """Add LJ forces into ``out``; write each particle's half of pair energy and virial.

    ``V(r) = 4ε[(σ/r)¹² − (σ/r)⁶] − shift`` for r < r_c, ``f = −V'(r) r̂``; the virial is
    ``Σ_pairs r·f`` (half assigned to each partner). Scalar components (z = 0 in 2-D) keep
    the inner loop free of allocations. ``position`` and ``out`` are (n, 3); 2-D callers pad.
    The loop has no branches (nearest images by rounding, the cutoff as a 0/1 factor),
    so it vectorises.
    """
    cut_sq = cutoff * cutoff
    sigma_sq = sigma * sigma
    l0, l1, l2, i0, i1, i2 = image_lengths(periodic, box)
    for i in nb.prange(position.shape[0]):
        x0 = position[i, 0]
        x1 = position[i, 1]
        x2 = position[i, 2]
        f0 = 0.0
        f1 = 0.0
        f2 = 0.0
        e_i = 0.0
        w_i = 0.0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            d0 = nearest(x0 - position[j, 0], l0, i0)
            d1 = nearest(x1 - position[j, 1], l1, i1)
            d2 = nearest(x2 - position[j, 2], l2, i2)
            r_sq = d0 * d0 + d1 * d1 + d2 * d2
            inside = 1.0 if r_sq < cut_sq else 0.0
            inverse = inside / r_sq
            sr2 = sigma_sq * inverse
            sr6 = sr2 * sr2 * sr2
            f_over_r = 24.0 * epsilon * sr6 * (2.0 * sr6 - 1.0) * inverse
            f0 += f_over_r * d0
            f1 += f_over_r * d1
            f2 += f_over_r * d2
            e_i += 0.5 * (4.0 * epsilon * sr6 * (sr6 - 1.0) - shift * inside)
            w_i += 0.5 * f_over_r * r_sq
        out[i, 0] += f0
        out[i, 1] += f1
        out[i, 2] += f2
        energy[i] = e_i
        virial[i] = w_i


@nb.njit(parallel=True, fastmath=True, cache=True)
def soft_repulsion(position, starts, indices, periodic, box, stiffness, radius, out, energy,
                   virial):
    """Add ``f = k (1 − r/R) r̂`` for r < R (energy ``k R (1 − r/R)² / 2``); (n, 3) arrays."""
    l0, l1, l2, i0, i1, i2 = image_lengths(periodic, box)
    for i in nb.prange(position.shape[0]):
        f0 = 0.0
        f1 = 0.0
        f2 = 0.0
        e_i = 0.0
        w_i = 0.0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            d0 = nearest(position[i, 0] - position[j, 0], l0, i0)
            d1 = nearest(position[i, 1] - position[j, 1], l1, i1)
            d2 = nearest(position[i, 2] - position[j, 2], l2, i2)
            r_sq = d0 * d0 + d1 * d1 + d2 * d2
            if r_sq >= radius * radius or r_sq == 0.0:
                continue
            r = np.sqrt(r_sq)
            overlap = 1.0 - r / radius
            f_over_r = stiffness * overlap / r
            f0 += f_over_r * d0
            f1 += f_over_r * d1
            f2 += f_over_r * d2
            e_i += 0.25 * stiffness * radius * overlap * overlap
            w_i += 0.5 * f_over_r * r_sq
        out[i, 0] += f0
        out[i, 1] += f1
        out[i, 2] += f2
        energy[i] = e_i
        virial[i] = w_i
