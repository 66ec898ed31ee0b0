"""Numba kernels of porous-body water transport (see :mod:`motes.porous.body`).

Two-point fluxes between lattice face neighbours i, j (a finite-volume Darcy law): the
water moved into i in a step is ``F_ij = C k_r(S_up) (Φ_j − Φ_i) Δt`` with the upstream
particle's relative permeability ``k_r = S_up^n`` (a dry particle lends nothing) and
``C = ρ_w K d^(dim−2) / μ``. Each particle gathers its own pairs, so the two views of a
pair are exact negatives and the total is conserved to round-off.
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(parallel=True, fastmath=True, cache=True)
def donor_scale(potential, total, saturation, faces, conductance, exponent, dt, out):
    """The fraction of its planned outflow each particle can pay from ``total`` (≤ 1), kg/kg."""
    for i in nb.prange(potential.shape[0]):
        given = 0.0
        for k in range(faces.shape[1]):
            j = faces[i, k]
            if j >= 0 and potential[i] > potential[j]:
                given += conductance * saturation[i]**exponent * (potential[i] - potential[j])
        given *= dt
        out[i] = min(1.0, total[i] / given) if given > 0 else 1.0


@nb.njit(parallel=True, fastmath=True, cache=True)
def face_fluxes(potential, saturation, faces, conductance, exponent, dt, scale, out):
    """Net water each particle takes (> 0) or gives (< 0) in ``dt``, kg (kg/m in 2-D).

    Each pair's flux is scaled by its donor's ``scale`` (:func:`donor_scale`), so no
    particle gives more than it holds.
    """
    for i in nb.prange(potential.shape[0]):
        change = 0.0
        for k in range(faces.shape[1]):
            j = faces[i, k]
            if j < 0:
                continue
            difference = potential[j] - potential[i]
            if difference > 0:
                change += scale[j] * saturation[j]**exponent * difference
            else:
                change += scale[i] * saturation[i]**exponent * difference
        out[i] = conductance * dt * change


@nb.njit(parallel=True, fastmath=True, cache=True)
def sheet_transport(steps, dt, water, drip, capacity, area, elevation, velocity, neighbours,
                    conductance, lowest, reservoir, entry_suction, exponent, density,
                    mobility, gravity, thickness, momentum, supplied):
    """``steps`` explicit steps of ``dt`` of a porous sheet's water (:mod:`motes.porous.sheet`).

    Each step: the potential ``Φ = −p_e (1 − S) + ψ + ρ_w |g| e`` (``elevation`` e, m,
    the nodes' height against gravity); the donor scales; the two-point fluxes along the
    listed edges (``conductance`` (n, k), kg/(s·Pa), each flux at its donor's velocity
    into ``momentum`` (n, 3)); the lowest saturated nodes' seepage into ``drip`` at
    ``ρ_w (K/μ) (ρ_w |g| + ψ/h) A``; the reservoir nodes refilled, what they took added to
    ``supplied`` (n,). ``mobility`` is K/μ, m²/(Pa·s). Arrays are updated in place.
    """
    n = water.shape[0]
    mobile = np.empty(n)  # k_r(S) = S^n, once per node and step (pow is dear)
    potential = np.empty(n)
    head = np.empty(n)
    scale = np.empty(n)
    change = np.empty(n)
    for _ in range(steps):
        for i in nb.prange(n):
            s = min(max(water[i] / capacity[i], 0.0), 1.0)
            mobile[i] = s**exponent
            head[i] = gravity * max(water[i] - capacity[i], 0.0) / area[i]
            potential[i] = -entry_suction * (1.0 - s) + head[i] + density * gravity * elevation[i]
        for i in nb.prange(n):
            given = 0.0
            for k in range(neighbours.shape[1]):
                j = neighbours[i, k]
                if j >= 0 and potential[i] > potential[j]:
                    given += conductance[i, k] * mobile[i] * (potential[i] - potential[j])
            given *= dt
            scale[i] = min(1.0, water[i] / given) if given > 0 else 1.0
        for i in nb.prange(n):
            total = 0.0
            p0 = 0.0
            p1 = 0.0
            p2 = 0.0
            for k in range(neighbours.shape[1]):
                j = neighbours[i, k]
                if j < 0:
                    continue
                difference = potential[j] - potential[i]
                if difference > 0:  # j gives
                    flux = conductance[i, k] * dt * scale[j] * mobile[j] * difference
                    p0 += flux * velocity[j, 0]
                    p1 += flux * velocity[j, 1]
                    p2 += flux * velocity[j, 2]
                else:
                    flux = conductance[i, k] * dt * scale[i] * mobile[i] * difference
                    p0 += flux * velocity[i, 0]
                    p1 += flux * velocity[i, 1]
                    p2 += flux * velocity[i, 2]
                total += flux
            change[i] = total
            momentum[i, 0] += p0
            momentum[i, 1] += p1
            momentum[i, 2] += p2
        for i in nb.prange(n):
            w = water[i] + change[i]
            if lowest[i] and w >= capacity[i] and w > 0:
                rate = density * mobility * (density * gravity + head[i] / thickness) * area[i]
                seep = min(rate * dt, w)
                w -= seep
                drip[i] += seep  # still on the node: it leaves when a drop falls
            w = max(w, 0.0)
            if reservoir[i]:
                supplied[i] += capacity[i] - w
                w = capacity[i]
            water[i] = w


sheet_transport_serial = nb.njit(fastmath=True, cache=True)(sheet_transport.py_func)
""":func:`sheet_transport` on one thread: for small sheets, where starting the threads
four times a step costs more than the work (the choice depends on the size only, so
results never depend on the thread count)."""
