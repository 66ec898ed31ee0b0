"""Force Jacobians ∂f/∂x and ∂f/∂v as sparse matrices, for implicit integration.

How to give a force a Jacobian
------------------------------
Add ``jacobians(ctx, definite=False) -> (K, D)`` returning ``K = ∂f/∂x`` and ``D = ∂f/∂v``
as ``scipy.sparse`` matrices of shape (n·d, n·d) in the particle-major layout of the state
(row ``i·d + k`` is component k of particle i). With ``definite=True`` return the
symmetric, negative semi-definite approximation an implicit solver wants (Baraff & Witkin
1998 drop the non-symmetric damping term and clamp compressed springs); tests compare the
exact ones against finite differences. Forces without the method are differentiated by
finite differences (matrix-free, along each search direction) by :mod:`motes.ode.implicit`.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from motes.forces.base import ForceContext

__all__ = ["DifferentiableForce", "block_matrix", "spring_jacobians"]


@runtime_checkable
class DifferentiableForce(Protocol):
    """A force that knows its own Jacobians."""

    def jacobians(self, ctx: ForceContext, definite: bool = False
                  ) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """``(∂f/∂x, ∂f/∂v)``, each (n·d, n·d)."""


def block_matrix(pairs: NDArray[np.int64], blocks: NDArray[np.float64], n: int
                 ) -> sp.csr_matrix:
    """Assemble pair blocks ``B`` (m, d, d): ``+B`` on (a, a), (b, b), ``−B`` on (a, b), (b, a).

    The pattern of a pair force whose Jacobian on ``a`` w.r.t. ``x_a`` is ``B`` and
    w.r.t. ``x_b`` is ``−B`` (and symmetrically for ``b``).
    """
    m, d, _ = blocks.shape
    a, b = pairs[:, 0], pairs[:, 1]
    k = np.arange(d)
    rows_local = np.repeat(k, d)
    cols_local = np.tile(k, d)

    def indices(p: NDArray[np.int64], q: NDArray[np.int64]) -> tuple[NDArray[np.int64], ...]:
        return ((p[:, None] * d + rows_local[None, :]).ravel(),
                (q[:, None] * d + cols_local[None, :]).ravel())

    flat = blocks.reshape(m, d * d)
    rows, cols, values = [], [], []
    for p, q, sign in ((a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)):
        r, c = indices(p, q)
        rows.append(r)
        cols.append(c)
        values.append((sign * flat).ravel())
    return sp.csr_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(n * d, n * d))


def spring_jacobians(position: NDArray[np.float64], velocity: NDArray[np.float64],
                     pairs: NDArray[np.int64], rest: NDArray[np.float64],
                     stiffness: NDArray[np.float64], damping: NDArray[np.float64],
                     definite: bool = False) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Jacobians of damped springs ``f_a = −[k_s(L − r) + k_d (l̇·n̂)] n̂`` (Witkin & Baraff).

    With ``l = x_a − x_b``, ``L = |l|``, ``n̂ = l/L``, ``P = I − n̂n̂ᵀ``:

    * ``∂f_a/∂x_a = −k_s [(1 − r/L) P + n̂n̂ᵀ] − (k_d/L) [n̂ l̇ᵀ P + (l̇·n̂) P]``
    * ``∂f_a/∂v_a = −k_d n̂n̂ᵀ``

    and the ``b`` blocks follow from ``f_b = −f_a``. ``definite`` drops the damping term of
    ``∂f/∂x`` (not symmetric) and clamps ``1 − r/L`` at 0 under compression, so that
    ``−K`` is positive semi-definite (Baraff & Witkin 1998, §5).
    """
    n, d = position.shape
    a, b = pairs[:, 0], pairs[:, 1]
    l = position[a] - position[b]  # noqa: E741 - the paper's symbol
    ldot = velocity[a] - velocity[b]
    length = np.linalg.norm(l, axis=1)
    unit = l / length[:, None]
    outer = unit[:, :, None] * unit[:, None, :]
    projector = np.eye(d)[None] - outer
    ratio = 1.0 - rest / length
    if definite:
        ratio = np.maximum(ratio, 0.0)
    stiff = -stiffness[:, None, None] * (ratio[:, None, None] * projector + outer)
    if not definite:
        along = np.einsum("mi,mi->m", ldot, unit)
        ldot_p = np.einsum("mj,mjk->mk", ldot, projector)
        stiff -= (damping / length)[:, None, None] * (
            unit[:, :, None] * ldot_p[:, None, :] + along[:, None, None] * projector)
    damp = -damping[:, None, None] * outer
    return block_matrix(pairs, stiff, n), block_matrix(pairs, damp, n)
