"""Numba kernels of the SPH fluid: gathers per fluid particle over fluid and boundary neighbours.

Arrays are (n, 3) (z = 0 in 2-D). Neighbour lists run over the fluid particles, then the
boundary samples: indices ``≥ n_fluid`` are samples. The cubic spline kernel (support h) is
inlined: ``W = σ/h^d f(q)``, see motes.sph.kernels. Volumes: ``V_j = m_j/ρ0`` for fluid,
``V_b`` (Akinci et al. 2012) for boundary samples.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np


@nb.njit(inline="always")
def _cubic(r, h, sigma):
    q = r / h
    if q >= 1.0:
        return 0.0, 0.0
    if q <= 0.5:
        return sigma * (6.0 * q**3 - 6.0 * q**2 + 1.0), sigma / h * (18.0 * q * q - 12.0 * q)
    return sigma * 2.0 * (1.0 - q) ** 3, -sigma / h * 6.0 * (1.0 - q) ** 2


@nb.njit(parallel=True, fastmath=True, cache=True)
def densities_and_gradients(position, mass, boundary_volume, n_fluid, starts, indices, h,
                            sigma, rest_density, density, gradients):
    """``ρ_i = m_i W(0) + Σ_j m_j W_ij + Σ_b ρ0 V_b W_ib`` (Akinci et al. 2012) and every
    listed pair's ``∇W(x_i − x_j)`` (zero at r = 0), in one pass.

    Every step needs both (the pressure solvers and the viscosity reuse the gradients);
    one pass reads the positions and lists once and takes each pair's distance once.
    """
    for i in nb.prange(n_fluid):
        w0, _ = _cubic(0.0, h, sigma)
        total = mass[i] * w0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            d0 = position[i, 0] - position[j, 0]
            d1 = position[i, 1] - position[j, 1]
            d2 = position[i, 2] - position[j, 2]
            r = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            w, dw = _cubic(r, h, sigma)
            if j < n_fluid:
                total += mass[j] * w
            else:
                total += rest_density * boundary_volume[j - n_fluid] * w
            if r >= h or r == 0.0:
                gradients[q, 0] = 0.0
                gradients[q, 1] = 0.0
                gradients[q, 2] = 0.0
            else:
                gradients[q, 0] = dw * d0 / r
                gradients[q, 1] = dw * d1 / r
                gradients[q, 2] = dw * d2 / r
        density[i] = total


@nb.njit(parallel=True, fastmath=True, cache=True)
def dfsph_factors(mass, boundary_volume, n_fluid, starts, indices, gradients, rest_density,
                  alpha, count):
    """DFSPH's factor ``α_i = 1 / (g̃_i·g_i + Σ_fluid |V_j ∇W_ij|²)`` (0 if ≤ 1e-9 m⁻²).

    Bender & Koschier 2017, eq. 9 with ρ0 factored out, ``g_i = Σ_j V_j ∇W_ij`` over fluid
    and boundary, and ``g̃_i`` the same with boundary terms doubled: the boundary samples
    carry the mirrored pressure κ_b = κ_i (see :func:`apply_pressure`), so a unit κ_i
    moves particle i by ``−Δt g̃_i``. ``count`` gets the neighbours (the lists hold exactly
    those inside the support); ``gradients`` from :func:`densities_and_gradients`.
    """
    for i in nb.prange(n_fluid):
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        b0 = 0.0
        b1 = 0.0
        b2 = 0.0
        squares = 0.0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            g0 = gradients[q, 0]
            g1 = gradients[q, 1]
            g2 = gradients[q, 2]
            volume = mass[j] / rest_density if j < n_fluid else boundary_volume[j - n_fluid]
            s0 += volume * g0
            s1 += volume * g1
            s2 += volume * g2
            if j < n_fluid:
                squares += volume * volume * (g0 * g0 + g1 * g1 + g2 * g2)
            else:
                b0 += volume * g0
                b1 += volume * g1
                b2 += volume * g2
        denominator = s0 * (s0 + b0) + s1 * (s1 + b1) + s2 * (s2 + b2) + squares
        alpha[i] = 1.0 / denominator if denominator > 1e-9 else 0.0
        count[i] = starts[i + 1] - starts[i]


@nb.njit(parallel=True, fastmath=True, cache=True)
def velocity_divergence(velocity, boundary_velocity, mass, boundary_volume, n_fluid, starts,
                        indices, gradients, rest_density, out):
    """``(Dρ/Dt)_i / ρ0 = Σ_j V_j (v_i − v_j)·∇W_ij + Σ_b V_b (v_i − v_b)·∇W_ib``, 1/s.

    ``boundary_velocity`` (m, 3): the samples' velocities (zero for a static wall; a
    kinematic body's, Akinci et al. 2012's moving boundaries). ``gradients`` from
    :func:`densities_and_gradients`.
    """
    for i in nb.prange(n_fluid):
        total = 0.0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            if j < n_fluid:
                volume = mass[j] / rest_density
                v0 = velocity[i, 0] - velocity[j, 0]
                v1 = velocity[i, 1] - velocity[j, 1]
                v2 = velocity[i, 2] - velocity[j, 2]
            else:
                b = j - n_fluid
                volume = boundary_volume[b]
                v0 = velocity[i, 0] - boundary_velocity[b, 0]
                v1 = velocity[i, 1] - boundary_velocity[b, 1]
                v2 = velocity[i, 2] - boundary_velocity[b, 2]
            total += volume * (v0 * gradients[q, 0] + v1 * gradients[q, 1]
                               + v2 * gradients[q, 2])
        out[i] = total


@nb.njit(parallel=True, fastmath=True, cache=True)
def apply_pressure(mass, boundary_volume, n_fluid, starts, indices, gradients,
                   rest_density, stiffness, scale, velocity):
    """``v_i −= scale (Σ_j V_j (k_i + k_j) ∇W_ij + Σ_b V_b 2 k_i ∇W_ib)`` (DFSPH corrections).

    ``k`` is the pressure value ``κ̂`` of the solve times its time factor (see
    motes.sph.dfsph). Boundary samples carry the mirrored pressure ``k_b = k_i``
    (Akinci et al. 2012, as in the WCSPH force): a zero normal pressure gradient at the
    wall, so that the pressure next to a floor is the hydrostatic ρgH (SPlisHSPlasH's
    DFSPH counts ``k_i`` once, which treats the wall as a zero-pressure region and
    doubles the pressure of the fluid's bottom row).
    ``gradients`` from :func:`densities_and_gradients`.
    """
    for i in nb.prange(n_fluid):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        ki = stiffness[i]
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            if j < n_fluid:
                weight = mass[j] / rest_density * (ki + stiffness[j])
            else:
                weight = boundary_volume[j - n_fluid] * 2.0 * ki
            a0 += weight * gradients[q, 0]
            a1 += weight * gradients[q, 1]
            a2 += weight * gradients[q, 2]
        velocity[i, 0] -= scale * a0
        velocity[i, 1] -= scale * a1
        velocity[i, 2] -= scale * a2


# Not fastmath: with it, this kernel compiled in the process and the same kernel loaded
# from Numba's cache gave different round-off (a WCSPH dam break's safety-net count 1,107
# against 914), so a first run and every later one differed.
@nb.njit(parallel=True, cache=True)
def pressure_accelerations(mass, density, pressure, boundary_volume, n_fluid, starts,
                           indices, gradients, rest_density, out):
    """Symmetric pressure acceleration (Becker & Teschner 2007), boundary pressure mirrored.

    ``a_i = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W_ij − Σ_b ρ0 V_b (p_i/ρ_i² + p_i/ρ0²) ∇W_ib``
    (Akinci et al. 2012); ``gradients`` from :func:`densities_and_gradients`.
    """
    for i in nb.prange(n_fluid):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        pi = pressure[i] / (density[i] * density[i])
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            g0, g1, g2 = gradients[q, 0], gradients[q, 1], gradients[q, 2]
            if j < n_fluid:
                factor = mass[j] * (pi + pressure[j] / (density[j] * density[j]))
            else:
                factor = rest_density * boundary_volume[j - n_fluid] * (
                    pi + pressure[i] / (rest_density * rest_density))
            a0 -= factor * g0
            a1 -= factor * g1
            a2 -= factor * g2
        out[i, 0] = a0
        out[i, 1] = a1
        out[i, 2] = a2


@nb.njit(parallel=True, fastmath=True, cache=True)
def viscosity_accelerations(position, velocity, boundary_velocity, mass, density,
                            boundary_volume, n_fluid, starts, indices, gradients, h, viscosity,
                            boundary_viscosity, dim, out):
    """Laminar viscosity of kinematic viscosity ν by Monaghan's (2005) Laplacian estimate.

    ``a_i = 2(d+2) ν Σ_j (m_j/ρ_j) (v_ij·x_ij)/(|x_ij|² + 0.01 h²) ∇W_ij``, plus the same
    term with ``ν_b`` against boundary samples moving at ``boundary_velocity`` (m, 3)
    (Akinci et al. 2012's friction; ``ν_b = 0`` is free slip). Adds into ``out``;
    ``gradients`` from :func:`densities_and_gradients`.
    """
    for i in nb.prange(n_fluid):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            d0 = position[i, 0] - position[j, 0]
            d1 = position[i, 1] - position[j, 1]
            d2 = position[i, 2] - position[j, 2]
            r2 = d0 * d0 + d1 * d1 + d2 * d2
            g0, g1, g2 = gradients[q, 0], gradients[q, 1], gradients[q, 2]
            if j < n_fluid:
                v0 = velocity[i, 0] - velocity[j, 0]
                v1 = velocity[i, 1] - velocity[j, 1]
                v2 = velocity[i, 2] - velocity[j, 2]
                weight = viscosity * mass[j] / density[j]
            else:
                b = j - n_fluid
                v0 = velocity[i, 0] - boundary_velocity[b, 0]
                v1 = velocity[i, 1] - boundary_velocity[b, 1]
                v2 = velocity[i, 2] - boundary_velocity[b, 2]
                weight = boundary_viscosity * boundary_volume[b]
            factor = 2.0 * (dim + 2) * weight * (v0 * d0 + v1 * d1 + v2 * d2) / (
                r2 + 0.01 * h * h)
            a0 += factor * g0
            a1 += factor * g1
            a2 += factor * g2
        out[i, 0] += a0
        out[i, 1] += a1
        out[i, 2] += a2


@nb.njit(parallel=True, fastmath=True, cache=True)
def xsph_velocities(position, velocity, mass, density, n_fluid, starts, indices, h, sigma,
                    strength, out):
    """XSPH smoothing (Monaghan 1989): ``v̂_i = v_i + ε Σ_j (m_j/ρ_j)(v_j − v_i) W_ij``."""
    for i in nb.prange(n_fluid):
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            if j >= n_fluid:
                continue
            d0 = position[i, 0] - position[j, 0]
            d1 = position[i, 1] - position[j, 1]
            d2 = position[i, 2] - position[j, 2]
            w, _ = _cubic(math.sqrt(d0 * d0 + d1 * d1 + d2 * d2), h, sigma)
            weight = strength * mass[j] / density[j] * w
            s0 += weight * (velocity[j, 0] - velocity[i, 0])
            s1 += weight * (velocity[j, 1] - velocity[i, 1])
            s2 += weight * (velocity[j, 2] - velocity[i, 2])
        out[i, 0] = velocity[i, 0] + s0
        out[i, 1] = velocity[i, 1] + s1
        out[i, 2] = velocity[i, 2] + s2


@nb.njit(cache=True)
def bin_static(points, lower, cell, dims):
    """Sort static samples into a dense grid of cells: ``(order, offsets)``.

    ``offsets`` (cells + 1,) delimits each cell's run in ``order``; cells are numbered
    x-major over ``dims`` (3 entries; 1 along unused axes).
    """
    count = points.shape[0]
    total = dims[0] * dims[1] * dims[2]
    key = np.empty(count, dtype=np.int64)
    for p in range(count):
        c0 = min(max(int((points[p, 0] - lower[0]) / cell), 0), dims[0] - 1)
        c1 = min(max(int((points[p, 1] - lower[1]) / cell), 0), dims[1] - 1)
        c2 = min(max(int((points[p, 2] - lower[2]) / cell), 0), dims[2] - 1)
        key[p] = (c0 * dims[1] + c1) * dims[2] + c2
    offsets = np.zeros(total + 1, dtype=np.int64)
    for p in range(count):
        offsets[key[p] + 1] += 1
    for c in range(total):
        offsets[c + 1] += offsets[c]
    # A counting sort, stable as a merge sort and O(count): moving bodies re-bin every
    # sample each step (4.5 ms at 68,000 with argsort).
    order = np.empty(count, dtype=np.int64)
    filled = offsets[:-1].copy()
    for p in range(count):
        order[filled[key[p]]] = p
        filled[key[p]] += 1
    return order, offsets


@nb.njit(inline="always")
def _static_cell_range(x, lower, cell, dims, k):
    c = int(np.floor((x - lower[k]) / cell))
    return max(c - 1, 0), min(c + 1, dims[k] - 1)


@nb.njit(inline="always")
def _scan_static(i, position, n_fluid, samples, order, offsets, lower, cell, dims, radius_sq,
                 out, slot, write):
    """Static samples within the radius of fluid particle i: counted, and written from
    ``out[slot]`` as ``n_fluid + sample`` when ``write``; returns the count."""
    found = 0
    a0, b0 = _static_cell_range(position[i, 0], lower, cell, dims, 0)
    a1, b1 = _static_cell_range(position[i, 1], lower, cell, dims, 1)
    a2, b2 = _static_cell_range(position[i, 2], lower, cell, dims, 2)
    for c0 in range(a0, b0 + 1):
        for c1 in range(a1, b1 + 1):
            for c2 in range(a2, b2 + 1):
                c = (c0 * dims[1] + c1) * dims[2] + c2
                for q in range(offsets[c], offsets[c + 1]):
                    b = order[q]
                    d0 = position[i, 0] - samples[b, 0]
                    d1 = position[i, 1] - samples[b, 1]
                    d2 = position[i, 2] - samples[b, 2]
                    if d0 * d0 + d1 * d1 + d2 * d2 < radius_sq:
                        if write:
                            out[slot + found] = n_fluid + b
                        found += 1
    return found


@nb.njit(parallel=True, fastmath=True, cache=True)
def merge_static_neighbours(position, n_fluid, fluid_starts, fluid_indices, samples, order,
                            offsets, lower, cell, dims, radius, storage):
    """CSR ``(starts, indices)`` of each fluid particle — its fluid neighbours, then the
    static samples within ``radius`` (as ``n_fluid + sample``; static cells are ≥ radius
    wide) — and ``storage``, which ``indices`` heads: the one given if long enough, else
    a new one with 10 % to spare, for the caller to pass next step."""
    radius_sq = radius * radius
    counts = np.zeros(n_fluid + 1, dtype=np.int64)
    none = np.empty(0, dtype=np.int64)
    for i in nb.prange(n_fluid):
        counts[i + 1] = fluid_starts[i + 1] - fluid_starts[i] + _scan_static(
            i, position, n_fluid, samples, order, offsets, lower, cell, dims, radius_sq,
            none, 0, False)
    starts = np.cumsum(counts)
    if storage.shape[0] < starts[-1]:
        storage = np.empty(starts[-1] + starts[-1] // 10, dtype=np.int64)
    indices = storage[: starts[-1]]
    for i in nb.prange(n_fluid):
        slot = starts[i]
        for q in range(fluid_starts[i], fluid_starts[i + 1]):
            indices[slot] = fluid_indices[q]
            slot += 1
        _scan_static(i, position, n_fluid, samples, order, offsets, lower, cell, dims,
                     radius_sq, indices, slot, True)
    return starts, indices, storage


@nb.njit(fastmath=True, cache=True)
def tait_pressure(density, rest_density, stiffness, exponent, out):
    """``p = B ((max(ρ/ρ0, 1))^γ − 1)``, Pa (Becker & Teschner 2007, clamped at ρ0).

    Serial: a parallel region costs more to start than this loop takes.
    """
    for i in range(density.shape[0]):
        ratio = max(density[i] / rest_density, 1.0)
        out[i] = stiffness * (ratio**exponent - 1.0)


@nb.njit(cache=True)
def max_speed(velocity):
    """Largest ``|v_i|`` of velocities (n, 3), m/s (0 for none)."""
    largest = 0.0
    for i in range(velocity.shape[0]):
        square = velocity[i, 0] ** 2 + velocity[i, 1] ** 2 + velocity[i, 2] ** 2
        if square > largest:
            largest = square
    return math.sqrt(largest)


@nb.njit(parallel=True, fastmath=True, cache=True)
def boundary_pair_forces(mass, coefficient, boundary_volume, n_fluid, starts, indices,
                         gradients, out):
    """Force on each boundary sample b from each fluid neighbour i, per listed pair:
    ``f_ib = m_i c_i V_b ∇W_ib`` — minus the force the sample's pressure put on the
    particle (Akinci et al. 2012: equal and opposite). ``c_i`` is the solver's pressure
    coefficient of the particle; fluid–fluid pairs get zero. ``out`` is (pairs, 3)."""
    for i in nb.prange(n_fluid):
        scale = mass[i] * coefficient[i]
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            if j < n_fluid:
                out[q, 0] = 0.0
                out[q, 1] = 0.0
                out[q, 2] = 0.0
            else:
                weight = scale * boundary_volume[j - n_fluid]
                out[q, 0] = weight * gradients[q, 0]
                out[q, 1] = weight * gradients[q, 1]
                out[q, 2] = weight * gradients[q, 2]


@nb.njit(parallel=True, fastmath=True, cache=True)
def boundary_viscous_pair_forces(position, velocity, boundary_velocity, mass, boundary_volume,
                                 n_fluid, starts, indices, gradients, h, boundary_viscosity,
                                 dim, out):
    """Viscous force on each boundary sample b from each fluid neighbour i, per listed pair:
    minus ``m_i`` times the sample's term in :func:`viscosity_accelerations` (equal and
    opposite). Fluid–fluid pairs get zero; ``out`` is (pairs, 3)."""
    for i in nb.prange(n_fluid):
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            if j < n_fluid:
                out[q, 0] = 0.0
                out[q, 1] = 0.0
                out[q, 2] = 0.0
                continue
            b = j - n_fluid
            d0 = position[i, 0] - position[j, 0]
            d1 = position[i, 1] - position[j, 1]
            d2 = position[i, 2] - position[j, 2]
            v0 = velocity[i, 0] - boundary_velocity[b, 0]
            v1 = velocity[i, 1] - boundary_velocity[b, 1]
            v2 = velocity[i, 2] - boundary_velocity[b, 2]
            factor = -mass[i] * 2.0 * (dim + 2) * boundary_viscosity * boundary_volume[b] * (
                v0 * d0 + v1 * d1 + v2 * d2) / (d0 * d0 + d1 * d1 + d2 * d2 + 0.01 * h * h)
            out[q, 0] = factor * gradients[q, 0]
            out[q, 1] = factor * gradients[q, 1]
            out[q, 2] = factor * gradients[q, 2]
