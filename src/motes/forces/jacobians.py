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

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from motes.forces import _kernels
from motes.forces.base import ForceContext

if TYPE_CHECKING:  # SciPy's sparse modules are imported where used (start-up time)
    import scipy.sparse as sp

__all__ = ["BlockPattern", "DifferentiableForce", "block_matrix", "spring_jacobians"]


@runtime_checkable
class DifferentiableForce(Protocol):
    """A force that knows its own Jacobians."""

    def jacobians(self, ctx: ForceContext, definite: bool = False
                  ) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """``(∂f/∂x, ∂f/∂v)``, each (n·d, n·d)."""


def _block_entries(pairs: NDArray[np.int64], d: int
                   ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Rows and columns of every entry of the pair blocks, in the order of
    :func:`_block_values`: the blocks on (a, a), (b, b), (a, b), (b, a), each row-major."""
    a, b = pairs[:, 0], pairs[:, 1]
    k = np.arange(d)
    rows_local, cols_local = np.repeat(k, d), np.tile(k, d)
    rows, cols = [], []
    for p, q in ((a, a), (b, b), (a, b), (b, a)):
        rows.append((p[:, None] * d + rows_local[None, :]).ravel())
        cols.append((q[:, None] * d + cols_local[None, :]).ravel())
    return np.concatenate(rows), np.concatenate(cols)


def _block_values(blocks: NDArray[np.float64]) -> NDArray[np.float64]:
    """``+B, +B, −B, −B`` flattened, matching :func:`_block_entries`."""
    flat = blocks.reshape(-1)
    return np.concatenate([flat, flat, -flat, -flat])


def block_matrix(pairs: NDArray[np.int64], blocks: NDArray[np.float64], n: int
                 ) -> sp.csr_matrix:
    """Assemble pair blocks ``B`` (m, d, d): ``+B`` on (a, a), (b, b), ``−B`` on (a, b), (b, a).

    The pattern of a pair force whose Jacobian on ``a`` w.r.t. ``x_a`` is ``B`` and
    w.r.t. ``x_b`` is ``−B`` (and symmetrically for ``b``). A force assembled every step
    keeps a :class:`BlockPattern` instead (same matrix, without re-sorting the entries).
    """
    import scipy.sparse as sp
    d = blocks.shape[1]
    rows, cols = _block_entries(pairs, d)
    return sp.csr_matrix((_block_values(blocks), (rows, cols)), shape=(n * d, n * d))


@dataclass(frozen=True)
class BlockPattern:
    """The CSR structure of :func:`block_matrix` for fixed pairs, computed once.

    The pairs' ``4m`` blocks — (a, a), (b, b), (a, b), (b, a) of every pair — fall on ``U``
    distinct block positions (p, q); block ``u`` sums the pair blocks
    ``sources[starts[u]:starts[u + 1]]`` (index ``role · m + pair``, ascending) and its
    entry (i, j) lies at data slot ``base[u] + i · stride[u] + j`` of the CSR matrix
    (column indices sorted, duplicates merged). Assembling new blocks is then one compiled
    gather in a fixed order instead of a sort of every entry each step.
    """

    indptr: NDArray[np.int64]
    indices: NDArray[np.int64]
    starts: NDArray[np.int64]
    sources: NDArray[np.int64]
    base: NDArray[np.int64]
    stride: NDArray[np.int64]
    size: int

    @classmethod
    def of(cls, pairs: NDArray[np.int64], n: int, d: int) -> BlockPattern:
        pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        a, b = pairs[:, 0], pairs[:, 1]
        p, q = np.concatenate([a, b, a, b]), np.concatenate([a, b, b, a])
        keys, which, counts = np.unique(p * n + q, return_inverse=True, return_counts=True)
        block_row, block_col = keys // n, keys % n
        per_row = np.bincount(block_row, minlength=n)  # blocks in each block row
        first = np.concatenate([[0], np.cumsum(per_row)])  # block CSR of the rows
        stride = per_row[block_row] * d  # scalar entries in each row of block u
        base = first[block_row] * d * d + (np.arange(len(keys)) - first[block_row]) * d
        indptr = np.concatenate([[0], np.cumsum(np.repeat(per_row * d, d))])
        local = np.arange(d)
        slots = (base[:, None, None] + local[None, :, None] * stride[:, None, None]
                 + local[None, None, :])
        indices = np.empty(len(keys) * d * d, dtype=np.int64)
        indices[slots.ravel()] = np.broadcast_to(
            block_col[:, None, None] * d + local[None, None, :], slots.shape).ravel()
        starts = np.concatenate([[0], np.cumsum(counts)])
        sources = np.argsort(which.ravel(), kind="stable")
        return cls(indptr.astype(np.int64), indices, starts.astype(np.int64),
                   sources.astype(np.int64), base.astype(np.int64), stride.astype(np.int64),
                   n * d)

    def matrix(self, blocks: NDArray[np.float64]) -> sp.csr_matrix:
        """:func:`block_matrix` of ``blocks`` (m, d, d) on this pattern."""
        import scipy.sparse as sp
        data = np.empty(len(self.indices))
        _kernels.gather_blocks(np.ascontiguousarray(blocks, dtype=np.float64), self.starts,
                               self.sources, self.base, self.stride, data)
        return sp.csr_matrix((data, self.indices, self.indptr), shape=(self.size, self.size))


def spring_jacobians(position: NDArray[np.float64], velocity: NDArray[np.float64],
                     pairs: NDArray[np.int64], rest: NDArray[np.float64],
                     stiffness: NDArray[np.float64], damping: NDArray[np.float64],
                     definite: bool = False, pattern: BlockPattern | None = None
                     ) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Jacobians of damped springs ``f_a = −[k_s(L − r) + k_d (l̇·n̂)] n̂`` (Witkin & Baraff).

    With ``l = x_a − x_b``, ``L = |l|``, ``n̂ = l/L``, ``P = I − n̂n̂ᵀ``:

    * ``∂f_a/∂x_a = −k_s [(1 − r/L) P + n̂n̂ᵀ] − (k_d/L) [n̂ l̇ᵀ P + (l̇·n̂) P]``
    * ``∂f_a/∂v_a = −k_d n̂n̂ᵀ``

    and the ``b`` blocks follow from ``f_b = −f_a``. ``definite`` drops the damping term of
    ``∂f/∂x`` (not symmetric) and clamps ``1 − r/L`` at 0 under compression, so that
    ``−K`` is positive semi-definite (Baraff & Witkin 1998, §5). ``pattern`` (these pairs'
    :class:`BlockPattern`) saves re-sorting the entries.
    """
    n, d = position.shape
    m = len(pairs)
    stiff, damp = np.empty((m, d, d)), np.empty((m, d, d))
    _kernels.spring_jacobian_blocks(np.ascontiguousarray(position, dtype=np.float64),
                                    np.ascontiguousarray(velocity, dtype=np.float64),
                                    np.ascontiguousarray(pairs, dtype=np.int64), rest,
                                    stiffness, damping, definite, stiff, damp)
    if pattern is None:
        return block_matrix(pairs, stiff, n), block_matrix(pairs, damp, n)
    return pattern.matrix(stiff), pattern.matrix(damp)
