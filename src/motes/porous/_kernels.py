"""Numba kernels of porous-body water transport (see :mod:`motes.porous.body`).

Two-point fluxes between lattice face neighbours i, j (a finite-volume Darcy law): the
water moved into i in a step is ``F_ij = C k_r(S_up) (Φ_j − Φ_i) Δt`` with the upstream
particle's relative permeability ``k_r = S_up^n`` (a dry particle lends nothing) and
``C = ρ_w K d^(dim−2) / μ``. Each particle gathers its own pairs, so the two views of a
pair are exact negatives and the total is conserved to round-off.
"""

from __future__ import annotations

import numba as nb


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
