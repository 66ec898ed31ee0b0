"""Numba kernels of the boundary samples: the pressure's hydrostatic part and the
density it implies (see motes.sph.solver), and pair forces summed onto their samples."""

import math

import numba as nb
import numpy as np

from motes.sph._kernels import _cubic


@nb.njit(parallel=True, cache=True)
def hydrostatic_boundary_accelerations(position, mass, boundary_volume, hydrostatic,
                                       n_fluid, starts, indices, gradients, gravity, floor,
                                       min_neighbours, out, reactions, with_reactions):
    """Add ``a_i = −Σ_b V_b max(g·(x_b − x_i), −floor_i) ∇W_ib`` over the samples b with
    ``hydrostatic[b]`` into ``out`` (n, 3), for particles with ``min_neighbours`` or more
    listed; with ``with_reactions``, write each pair's
    reaction on its sample, ``−m_i`` times its term, into ``reactions`` (pairs, 3; zero
    for the other pairs).

    The part of a sample's pressure ``p_b/ρ0 = p_i/ρ0 + g·(x_b − x_i)`` (Adami, Hu & Adams
    2012, eq. 27, with the fluid particle i as the one neighbour) beyond the mirrored
    ``p_i/ρ0`` the solvers already apply; ``floor_i`` = ``p_i/ρ0`` keeps ``p_b ≥ 0`` above
    the free surface. ``gradients`` from ``densities_and_gradients``.
    """
    g0, g1, g2 = gravity[0], gravity[1], gravity[2]
    for i in nb.prange(n_fluid):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        crowded = starts[i + 1] - starts[i] >= min_neighbours
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            if with_reactions:
                reactions[q, 0] = 0.0
                reactions[q, 1] = 0.0
                reactions[q, 2] = 0.0
            if not crowded or j < n_fluid or not hydrostatic[j - n_fluid]:
                continue
            head = (g0 * (position[j, 0] - position[i, 0])
                    + g1 * (position[j, 1] - position[i, 1])
                    + g2 * (position[j, 2] - position[i, 2]))
            head = max(head, -floor[i])
            weight = boundary_volume[j - n_fluid] * head
            a0 -= weight * gradients[q, 0]
            a1 -= weight * gradients[q, 1]
            a2 -= weight * gradients[q, 2]
            if with_reactions:
                reactions[q, 0] = mass[i] * weight * gradients[q, 0]
                reactions[q, 1] = mass[i] * weight * gradients[q, 1]
                reactions[q, 2] = mass[i] * weight * gradients[q, 2]
        out[i, 0] += a0
        out[i, 1] += a1
        out[i, 2] += a2


@nb.njit(parallel=True, fastmath=True, cache=True)
def hydrostatic_sample_densities(position, boundary_volume, hydrostatic, n_fluid, starts,
                                 indices, h, sigma, rest_density, gravity, pressure,
                                 stiffness, exponent, min_neighbours, density):
    """Add ``Σ_b ρ0 V_b ((1 + p_b/B)^(1/γ) − 1) W_ib`` over the samples b with
    ``hydrostatic[b]`` to ``density`` (n,), kg/m³, for particles with ``min_neighbours`` or
    more listed.

    A sample's density follows its pressure through the fluid's state equation (Adami, Hu
    & Adams 2012, eq. 28), with ``p_b = max(p_i + ρ0 g·(x_b − x_i), 0)`` as in
    :func:`hydrostatic_boundary_accelerations`; ``pressure`` (n,) is each particle's
    ``p_i``, Pa, ``stiffness`` Tait's B, Pa. Without it a sample reads ρ0 beside water
    compressed by its depth, so the water beside a wall reads too little density and
    pressure, and a resting pool turns over.
    """
    g0, g1, g2 = gravity[0], gravity[1], gravity[2]
    inverse = 1.0 / exponent
    for i in nb.prange(n_fluid):
        if starts[i + 1] - starts[i] < min_neighbours:
            continue
        extra = 0.0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            if j < n_fluid or not hydrostatic[j - n_fluid]:
                continue
            d0 = position[j, 0] - position[i, 0]
            d1 = position[j, 1] - position[i, 1]
            d2 = position[j, 2] - position[i, 2]
            w, _ = _cubic(math.sqrt(d0 * d0 + d1 * d1 + d2 * d2), h, sigma)
            sample = max(pressure[i] + rest_density * (g0 * d0 + g1 * d1 + g2 * d2), 0.0)
            extra += boundary_volume[j - n_fluid] * ((1.0 + sample / stiffness) ** inverse
                                                     - 1.0) * w
        density[i] += rest_density * extra


@nb.njit(cache=True)
def sum_onto_samples(indices, n_fluid, pairs, samples):
    """``out[j − n] += pairs[q]`` over the pairs q whose neighbour j is a sample (j ≥ n):
    (samples, 3). Serial, in pair order, so every thread count gives the same sums."""
    out = np.zeros((samples, 3))
    for q in range(indices.shape[0]):
        j = indices[q]
        if j >= n_fluid:
            b = j - n_fluid
            out[b, 0] += pairs[q, 0]
            out[b, 1] += pairs[q, 1]
            out[b, 2] += pairs[q, 2]
    return out


@nb.njit(cache=True)
def sample_bounds(points):
    """Per-axis lowest and highest coordinates of points (m, 3), in one pass (NumPy's
    column-wise min and max over an (m, 3) array cost 3 ms each at 100,000)."""
    low = points[0].copy()
    high = points[0].copy()
    for p in range(1, points.shape[0]):
        for k in range(3):
            low[k] = min(low[k], points[p, k])
            high[k] = max(high[k], points[p, k])
    return low, high
