"""Numba kernels of the SPH fluid: gathers per fluid particle over fluid and boundary neighbours.

Arrays are (n, 3) (z = 0 in 2-D). Neighbour lists come from one search over the fluid
particles followed by the boundary particles: indices ``≥ n_fluid`` are boundary samples.
The cubic spline kernel (support h) is inlined: ``W = σ/h^d f(q)``, see motes.sph.kernels.
"""

from __future__ import annotations

import math

import numba as nb


@nb.njit(inline="always")
def _cubic(r, h, sigma):
    q = r / h
    if q >= 1.0:
        return 0.0, 0.0
    if q <= 0.5:
        return sigma * (6.0 * q**3 - 6.0 * q**2 + 1.0), sigma / h * (18.0 * q * q - 12.0 * q)
    return sigma * 2.0 * (1.0 - q) ** 3, -sigma / h * 6.0 * (1.0 - q) ** 2


@nb.njit(parallel=True, fastmath=True, cache=True)
def densities(position, mass, boundary_volume, n_fluid, starts, indices, h, sigma,
              rest_density, out):
    """``ρ_i = m_i W(0) + Σ_j m_j W_ij + Σ_b ρ0 V_b W_ib`` (Akinci et al. 2012)."""
    for i in nb.prange(n_fluid):
        w0, _ = _cubic(0.0, h, sigma)
        total = mass[i] * w0
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            d0 = position[i, 0] - position[j, 0]
            d1 = position[i, 1] - position[j, 1]
            d2 = position[i, 2] - position[j, 2]
            w, _ = _cubic(math.sqrt(d0 * d0 + d1 * d1 + d2 * d2), h, sigma)
            if j < n_fluid:
                total += mass[j] * w
            else:
                total += rest_density * boundary_volume[j - n_fluid] * w
        out[i] = total


@nb.njit(parallel=True, fastmath=True, cache=True)
def accelerations(position, velocity, mass, density, pressure, boundary_volume, n_fluid,
                  starts, indices, h, sigma, rest_density, viscosity, dim, out):
    """Pressure and viscosity accelerations (Becker & Teschner 2007; Monaghan 2005).

    Pressure: ``a_i = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W_ij − Σ_b ρ0 V_b (p_i/ρ_i² + p_i/ρ0²)
    ∇W_ib`` (boundary pressure mirrored, Akinci et al. 2012). Viscosity: ``a_i = 2(d+2) ν
    Σ_j (m_j/ρ_j) (v_ij·x_ij)/(|x_ij|² + 0.01 h²) ∇W_ij`` (fluid neighbours; boundaries at
    rest, with their pseudo-mass, give the no-slip walls).
    """
    for i in nb.prange(n_fluid):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        pi = pressure[i] / (density[i] * density[i])
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            d0 = position[i, 0] - position[j, 0]
            d1 = position[i, 1] - position[j, 1]
            d2 = position[i, 2] - position[j, 2]
            r2 = d0 * d0 + d1 * d1 + d2 * d2
            r = math.sqrt(r2)
            if r >= h or r == 0.0:
                continue
            _, dw = _cubic(r, h, sigma)
            g0, g1, g2 = dw * d0 / r, dw * d1 / r, dw * d2 / r
            if j < n_fluid:
                factor = -mass[j] * (pi + pressure[j] / (density[j] * density[j]))
                v0 = velocity[i, 0] - velocity[j, 0]
                v1 = velocity[i, 1] - velocity[j, 1]
                v2 = velocity[i, 2] - velocity[j, 2]
                neighbour_mass = mass[j] / density[j]
            else:
                pseudo = rest_density * boundary_volume[j - n_fluid]
                factor = -pseudo * (pi + pressure[i] / (rest_density * rest_density))
                v0 = velocity[i, 0]
                v1 = velocity[i, 1]
                v2 = velocity[i, 2]
                neighbour_mass = pseudo / rest_density
            visc = 2.0 * (dim + 2) * viscosity * neighbour_mass * (
                v0 * d0 + v1 * d1 + v2 * d2) / (r2 + 0.01 * h * h)
            a0 += (factor + visc) * g0
            a1 += (factor + visc) * g1
            a2 += (factor + visc) * g2
        out[i, 0] = a0
        out[i, 1] = a1
        out[i, 2] = a2

