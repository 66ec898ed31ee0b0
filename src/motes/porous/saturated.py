"""Steady Darcy flow through the saturated part of a porous lattice.

Where the pores are full, water cannot be stored: what flows in must flow out at once,
so the potential Φ there obeys the steady two-point Darcy balance (a discrete Laplace
equation, Bear 1972 §5.10)

``Σ_j C_ij (Φ_j − Φ_i) = 0``  for every saturated sample i,

with C the face conductance ``ρ_w K d^(dim−2) / μ`` between sample centres. Its boundary
values are what the saturated zone touches: an unsaturated neighbour's potential (the wet
front, where suction pulls), and the open faces given a potential: under a fluid, the
fluid's ``Φ_f = p_f − ρ_w g·x_f``, in the air where water seeps out, the air's (half a
sample off: conductance 2C). Buffered water is storage in its own sample: it refills the
pores as they drain and does not drive the flow. Without storage the
pressure of a pond reaches the wet front at once, which buffered head (storage ``b =
ψ d^(dim−1)/g``) would take seconds to carry (:class:`motes.porous.PorousBody`).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.sparse.linalg import spsolve

__all__ = ["saturated_potential"]


def saturated_potential(faces: NDArray[np.int64], saturated: NDArray[np.bool_],
                        potential: NDArray[np.float64], face_potential: NDArray[np.float64],
                        conductance: float) -> NDArray[np.float64]:
    """Φ with its saturated samples' values replaced by the steady solution, Pa, (n,).

    Parameters
    ----------
    faces : ndarray of int, shape (n, 2·dim)
        Face neighbours (−1: an open face).
    saturated : ndarray of bool, shape (n,)
    potential : ndarray, shape (n,)
        Φ now, Pa: the boundary values of unsaturated neighbours.
    face_potential : ndarray, shape (n, 2·dim)
        Φ of each open face that water crosses (under fluid, or seeping into the air),
        Pa; NaN where no water crosses.
    conductance : float
        C, kg/(s·Pa) (per metre in 2-D).
    """
    index = np.flatnonzero(saturated)
    if index.size == 0:
        return potential
    n, m = len(potential), len(index)
    local = np.full(n, -1, dtype=np.int64)
    local[index] = np.arange(m)
    near = faces[index]
    inner = near >= 0
    other = np.where(inner, local[np.maximum(near, 0)], -1)
    both = inner & (other >= 0)  # saturated neighbours: unknowns on both sides
    front = inner & (other < 0)  # unsaturated neighbours: their potential
    wet = ~inner & np.isfinite(face_potential[index])
    c = conductance
    diagonal = c * (both.sum(axis=1) + front.sum(axis=1) + 2 * wet.sum(axis=1))
    rhs = c * (np.where(front, potential[np.maximum(near, 0)], 0.0).sum(axis=1)
               + 2 * np.where(wet, face_potential[index], 0.0).sum(axis=1))
    # A zone that touches nothing keeps its potential (a tiny tie, 1e-12 of a face).
    diagonal += 1e-12 * c
    rhs += 1e-12 * c * potential[index]
    rows = np.repeat(np.arange(m), both.sum(axis=1))
    cols = other[both]
    matrix = sp.csr_matrix((np.full(len(rows), -c), (rows, cols)), shape=(m, m))
    matrix = matrix + sp.diags(diagonal)
    out = potential.copy()
    out[index] = spsolve(matrix.tocsc(), rhs)
    return out
