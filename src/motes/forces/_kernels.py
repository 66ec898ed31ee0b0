"""Numba kernels of the built-in forces, field forces and radial pair forces (the latter
gathered per particle over CSR neighbour lists). Each gathers into the particle it
updates."""

from __future__ import annotations

import numba as nb
import numpy as np
from numpy.typing import NDArray

from motes.forces._cosine import cosine
from motes.neighbors.images import image_lengths, nearest


@nb.njit(parallel=True, fastmath=True, cache=True, error_model="numpy")
def add_uniform_acceleration(
    mass: NDArray[np.float64], acceleration: NDArray[np.float64], out: NDArray[np.float64]
) -> None:
    """``out[i] += m_i g``."""
    for i in nb.prange(out.shape[0]):
        for k in range(out.shape[1]):
            out[i, k] += mass[i] * acceleration[k]


@nb.njit(parallel=True, fastmath=True, cache=True, error_model="numpy")
def add_linear_drag(
    velocity: NDArray[np.float64], coefficient: float, out: NDArray[np.float64]
) -> None:
    """``out[i] -= k_d v_i``."""
    for i in nb.prange(out.shape[0]):
        for k in range(out.shape[1]):
            out[i, k] -= coefficient * velocity[i, k]


@nb.njit(inline="always")
def _spring_force_on_a(
    position: NDArray[np.float64],
    velocity: NDArray[np.float64],
    a: int,
    b: int,
    rest_length: float,
    stiffness: float,
    damping: float,
    force: NDArray[np.float64],
) -> None:
    dim = position.shape[1]
    length_sq = 0.0
    for k in range(dim):
        length_sq += (position[a, k] - position[b, k]) ** 2
    length = np.sqrt(length_sq)
    if length == 0.0:
        for k in range(dim):
            force[k] = 0.0
        return
    rate = 0.0
    for k in range(dim):
        rate += (velocity[a, k] - velocity[b, k]) * (position[a, k] - position[b, k])
    magnitude = -(stiffness * (length - rest_length) + damping * rate / length) / length
    for k in range(dim):
        force[k] = magnitude * (position[a, k] - position[b, k])


@nb.njit(parallel=True, cache=True, error_model="numpy")
def add_damped_springs(
    position: NDArray[np.float64],
    velocity: NDArray[np.float64],
    pairs: NDArray[np.int64],
    rest_length: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    damping: NDArray[np.float64],
    offsets: NDArray[np.int64],
    incident: NDArray[np.int64],
    out: NDArray[np.float64],
) -> None:
    """Damped springs gathered per particle over its incident springs (CSR ``offsets``)."""
    dim = position.shape[1]
    for i in nb.prange(out.shape[0]):
        force = np.empty(dim)
        for q in range(offsets[i], offsets[i + 1]):
            s = incident[q]
            a, b = pairs[s, 0], pairs[s, 1]
            _spring_force_on_a(
                position, velocity, a, b, rest_length[s], stiffness[s], damping[s], force
            )
            sign = 1.0 if a == i else -1.0
            for k in range(dim):
                out[i, k] += sign * force[k]


@nb.njit(inline="always")
def uniform_acceleration_pointwise(t, x, v, m, base, d, params, acc):
    """Pointwise gravity: ``a += g`` with ``params = g``."""
    for k in range(d):
        acc[base + k] += params[k]


@nb.njit(inline="always")
def linear_drag_pointwise(t, x, v, m, base, d, params, acc):
    """Pointwise drag: ``a −= (k_d/m) v`` with ``params = (k_d,)``."""
    rate = params[0] / m
    for k in range(d):
        acc[base + k] -= rate * v[base + k]


@nb.njit(cache=True, inline="always")
def _mode_cosine(params, base, x0, x1, x2, t):
    """``cos(k·x + φ + ω t)`` of the flow's mode whose parameters start at ``base``:
    ``k`` (3), ``k × a`` (3), ``φ``, ``ω``."""
    return cosine(params[base] * x0 + params[base + 1] * x1 + params[base + 2] * x2
                  + params[base + 6] + params[base + 7] * t)


@nb.njit(cache=True, inline="always")
def _flow(t, x0, x1, x2, dim, params):
    """Velocity of the divergence-free random flow (see ``CurlNoise``) at one point."""
    modes = int(params[1])
    u0 = 0.0
    u1 = 0.0
    u2 = 0.0
    for m in range(modes):
        base = 2 + 8 * m
        c = _mode_cosine(params, base, x0, x1, x2, t)
        u0 += c * params[base + 3]
        u1 += c * params[base + 4]
        u2 += c * params[base + 5]
    return u0, u1, u2


@nb.njit(inline="always")
def curl_noise_pointwise(t, x, v, m, base, d, params, acc):
    """Drag towards the flow: ``a += (c/m)(u(x, t) − v)``; ``params[0] = c``."""
    x2 = x[base + 2] if d == 3 else 0.0
    u0, u1, u2 = _flow(t, x[base], x[base + 1], x2, d, params)
    rate = params[0] / m
    acc[base] += rate * (u0 - v[base])
    acc[base + 1] += rate * (u1 - v[base + 1])
    if d == 3:
        acc[base + 2] += rate * (u2 - v[base + 2])


@nb.njit(parallel=True, cache=True)
def add_buoyancy(age, lifetime, mass, lift, cooling, out):
    """``out += m (clip(1 − age/lifetime, 0, 1))^cooling · lift`` row by row (N): the
    arithmetic of ``Buoyancy``'s NumPy form, in one pass."""
    for i in nb.prange(out.shape[0]):
        heat = min(max(1.0 - age[i] / lifetime[i], 0.0), 1.0)
        # pow(h, 1) is h exactly (C99 F.9.4.4), and pow costs most of the pass.
        weight = mass[i] * (heat if cooling == 1.0 else heat**cooling)
        for k in range(out.shape[1]):
            out[i, k] += weight * lift[k]


_FLOW_CHUNK = 1024
"""Particles per task of :func:`add_curl_noise`: its flow sums stay in L1."""


@nb.njit(parallel=True, cache=True)
def add_curl_noise(t, position, velocity, mass, params, out):
    """Array form of :func:`curl_noise_pointwise`, forces (N) into ``out``.

    The modes are the outer loop and a chunk's particles the inner one, so the inner loop
    (a phase, :func:`~motes.forces._cosine.cosine`, three sums) vectorises; each
    particle's sums take the modes in :func:`_flow`'s order, with the same bits.
    """
    n, d = position.shape
    modes = int(params[1])
    for chunk in nb.prange((n + _FLOW_CHUNK - 1) // _FLOW_CHUNK):
        first = chunk * _FLOW_CHUNK
        count = min(n, first + _FLOW_CHUNK) - first
        u0 = np.zeros(count)
        u1 = np.zeros(count)
        u2 = np.zeros(count)
        # The chunk's coordinates as contiguous columns (z = 0 in 2-D): unit-stride loads.
        x0 = np.empty(count)
        x1 = np.empty(count)
        x2 = np.zeros(count)
        for q in range(count):
            x0[q] = position[first + q, 0]
            x1[q] = position[first + q, 1]
            if d == 3:
                x2[q] = position[first + q, 2]
        for m in range(modes):
            base = 2 + 8 * m
            a0, a1, a2 = params[base + 3], params[base + 4], params[base + 5]
            for q in range(count):
                c = _mode_cosine(params, base, x0[q], x1[q], x2[q], t)
                u0[q] += c * a0
                u1[q] += c * a1
                u2[q] += c * a2
        for q in range(count):
            i = first + q
            out[i, 0] += params[0] * (u0[q] - velocity[i, 0])
            out[i, 1] += params[0] * (u1[q] - velocity[i, 1])
            if d == 3:
                out[i, 2] += params[0] * (u2[q] - velocity[i, 2])


@nb.njit(cache=True, inline="always")
def _vortex_flow(x0, x1, x2, params):
    """Swirl about an axis: u = Ω ρ̂⊥ ρ exp(−ρ²/R²); params: c(3), axis(3), Ω, R."""
    d0, d1, d2 = x0 - params[1], x1 - params[2], x2 - params[3]
    a0, a1, a2 = params[4], params[5], params[6]
    along = d0 * a0 + d1 * a1 + d2 * a2
    r0, r1, r2 = d0 - along * a0, d1 - along * a1, d2 - along * a2
    falloff = params[7] * np.exp(-(r0 * r0 + r1 * r1 + r2 * r2) / (params[8] * params[8]))
    return (falloff * (a1 * r2 - a2 * r1), falloff * (a2 * r0 - a0 * r2),
            falloff * (a0 * r1 - a1 * r0))


@nb.njit(inline="always")
def vortex_pointwise(t, x, v, m, base, d, params, acc):
    """Drag towards the vortex flow: ``a += (c/m)(u − v)``, ``params[0] = c``."""
    x2 = x[base + 2] if d == 3 else 0.0
    u0, u1, u2 = _vortex_flow(x[base], x[base + 1], x2, params)
    rate = params[0] / m
    acc[base] += rate * (u0 - v[base])
    acc[base + 1] += rate * (u1 - v[base + 1])
    if d == 3:
        acc[base + 2] += rate * (u2 - v[base + 2])


@nb.njit(inline="always")
def attractor_pointwise(t, x, v, m, base, d, params, acc):
    """Softened pull towards a point: ``a += s (c − x) / (|c − x|² + ε²)^{3/2}``."""
    r_sq = params[d + 1] * params[d + 1]
    for k in range(d):
        r_sq += (params[1 + k] - x[base + k]) ** 2
    scale = params[0] / (r_sq * np.sqrt(r_sq))
    for k in range(d):
        acc[base + k] += scale * (params[1 + k] - x[base + k])


@nb.njit(cache=False)
def apply_pointwise(kernel, t, x, v, mass, d, params, acc):
    """Evaluate one pointwise acceleration kernel for every particle (serial helper)."""
    for i in range(mass.shape[0]):
        kernel(t, x, v, mass[i], i * d, d, params, acc)


@nb.njit(inline="always")
def wind_pointwise(t, x, v, m, base, d, params, acc):
    """Drag toward a gusting wind: ``a += (c/m)(w − v)``, ``w = ŵ (U + G g(t − x·ŵ/U))``.

    ``params = (ŵ₀, ŵ₁, ŵ₂, U, G, c, a₁, ω₁, φ₁, a₂, ω₂, φ₂, …)``; ``g`` is a sum of sines
    normalised to |g| ≤ 1, evaluated at the time the gust front passing the origin reaches x
    (gusts travel with the wind).
    """
    along = 0.0
    for k in range(d):
        along += x[base + k] * params[k]
    speed = params[3]
    delay = along / speed if speed > 0.0 else 0.0
    gust = 0.0
    for mode in range((params.shape[0] - 6) // 3):
        j = 6 + 3 * mode
        gust += params[j] * np.sin(params[j + 1] * (t - delay) + params[j + 2])
    wind = speed + params[4] * gust
    rate = params[5] / m
    for k in range(d):
        acc[base + k] += rate * (wind * params[k] - v[base + k])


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


@nb.njit(parallel=True, cache=True, error_model="numpy")
def spring_jacobian_blocks(position, velocity, pairs, rest_length, stiffness, damping,
                           definite, stiff, damp):
    """Per spring, ``∂f_a/∂x_a`` into ``stiff`` and ``∂f_a/∂v_a`` into ``damp`` (m, d, d).

    The formulas of :func:`motes.forces.jacobians.spring_jacobians` (Witkin & Baraff): with
    ``n̂ = l/L``, ``P = I − n̂n̂ᵀ``, ``stiff = −k_s [(1 − r/L) P + n̂n̂ᵀ] − (k_d/L) [n̂ l̇ᵀ P +
    (l̇·n̂) P]`` (``definite``: the last term dropped, ``1 − r/L`` clamped at 0) and
    ``damp = −k_d n̂n̂ᵀ``.
    """
    dim = position.shape[1]
    for s in nb.prange(pairs.shape[0]):
        a, b = pairs[s, 0], pairs[s, 1]
        unit = np.empty(dim)
        ldot = np.empty(dim)
        length_sq = 0.0
        for k in range(dim):
            unit[k] = position[a, k] - position[b, k]
            ldot[k] = velocity[a, k] - velocity[b, k]
            length_sq += unit[k] * unit[k]
        length = np.sqrt(length_sq)
        along = 0.0
        for k in range(dim):
            unit[k] /= length
            along += ldot[k] * unit[k]
        ratio = 1.0 - rest_length[s] / length
        if definite:
            ratio = max(ratio, 0.0)
        for i in range(dim):
            for j in range(dim):
                outer = unit[i] * unit[j]
                projector = (1.0 if i == j else 0.0) - outer
                value = -stiffness[s] * (ratio * projector + outer)
                if not definite:
                    # (l̇ᵀ P)_j = l̇_j − (l̇·n̂) n̂_j
                    value -= damping[s] / length * (
                        unit[i] * (ldot[j] - along * unit[j]) + along * projector)
                stiff[s, i, j] = value
                damp[s, i, j] = -damping[s] * outer


@nb.njit(parallel=True, cache=True)
def gather_blocks(blocks, starts, sources, base, stride, out):
    """CSR data of pair blocks: ``+B`` on (a, a) and (b, b), ``−B`` on (a, b) and (b, a).

    Block position ``u`` sums the pair blocks ``sources[starts[u]:starts[u + 1]]`` (index
    ``role · m + pair``, roles in that order, ascending: a fixed order of additions) into
    the slots ``base[u] + i · stride[u] + j`` of ``out``; see
    :class:`motes.forces.jacobians.BlockPattern`.
    """
    m, d = blocks.shape[0], blocks.shape[1]
    for u in nb.prange(base.shape[0]):
        for i in range(d):
            row = base[u] + i * stride[u]
            for j in range(d):
                out[row + j] = 0.0
        # Each source's role and pair once, then its whole block: the same additions in
        # the same order as summing entry by entry (bit for bit), without a division per
        # entry (8.0 → 4.7 ms for a 100 × 100 cloth's 1.15 × 10⁶ entries).
        for k in range(starts[u], starts[u + 1]):
            e = sources[k]
            role = e // m
            pair = e - role * m
            sign = 1.0 if role < 2 else -1.0
            for i in range(d):
                row = base[u] + i * stride[u]
                for j in range(d):
                    out[row + j] += sign * blocks[pair, i, j]
