"""A sparse factorisation reused as the conjugate-gradient preconditioner of later systems.

A stiff cloth's backward-Euler matrix ``M − h D − h² K`` has h² k/m in the thousands, and a
Jacobi-preconditioned CG needs hundreds of iterations per step on it. The matrix changes
slowly from step to step (the springs turn a little), so the exact factorisation of one
step's matrix is a near-perfect preconditioner for the next ones: measured on the
100 × 100 cloth of ``benchmarks/bench_cloth.py``, one factorisation kept for 15 steps
(1/60 s) left 1–3 CG iterations a step, against 140–310 with Jacobi. It is refactored when
a solve needs more than ``refresh_iterations`` (the cloth has moved on) or the free
unknowns change.

The factorisation is SuperLU's (``scipy.sparse.linalg.splu``, minimum-degree ordering of
``Aᵀ + A``, symmetric mode: diagonal pivots, so for a symmetric positive-definite matrix
it is its exact inverse — itself symmetric positive definite, as CG requires). It runs on
one thread and is deterministic; checkpoints keep the matrix it was built from, so a
resumed run rebuilds the same factorisation and continues bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:  # SciPy's sparse modules are imported where used (start-up time)
    import scipy.sparse as sp

__all__ = ["ReusedFactorization"]


@dataclass(kw_only=True)
class ReusedFactorization:
    """The preconditioner of :func:`motes.linalg.filtered_cg` for a sequence of systems.

    Parameters
    ----------
    refresh_iterations : int
        A solve that needed more CG iterations than this refactors at the next one.
    max_unknowns : int
        Larger systems are not factored (its fill would grow past memory); they keep the
        Jacobi preconditioner.
    """

    refresh_iterations: int = 10
    max_unknowns: int = 200_000
    factorizations: int = 0
    _matrix: sp.csr_matrix | None = field(default=None, repr=False)
    _free: NDArray[np.bool_] | None = field(default=None, repr=False)
    _lu: Any = field(default=None, repr=False)
    _stale: bool = field(default=False, repr=False)

    def preconditioner(self, matrix: sp.csr_matrix, free: NDArray[np.float64] | None
                       ) -> Callable[[NDArray[np.float64]], NDArray[np.float64]] | None:
        """``r ↦ A₀⁻¹ r`` on the free unknowns (0 on the others) for the system ``matrix``
        (A, CSR, symmetric positive definite on the free unknowns), A₀ the last matrix
        factored; None where the system is too large to factor."""
        size = matrix.shape[0]
        if size > self.max_unknowns:
            return None
        mask = np.ones(size, dtype=bool) if free is None else np.asarray(free) > 0
        if (self._lu is None or self._stale or self._free is None
                or not np.array_equal(mask, self._free)):
            self._factor(matrix, mask)
        lu, index = self._lu, np.flatnonzero(mask)

        def apply(r: NDArray[np.float64]) -> NDArray[np.float64]:
            z = np.zeros(size)
            z[index] = lu.solve(r[index])
            return z

        return apply

    def solved(self, iterations: int) -> None:
        """Record how many iterations the last preconditioned solve took."""
        self._stale = iterations > self.refresh_iterations

    def _factor(self, matrix: sp.csr_matrix, mask: NDArray[np.bool_]) -> None:
        import scipy.sparse as sp
        reduced = sp.csr_matrix(matrix)[mask][:, mask]
        self._lu = _splu(reduced)
        self._matrix, self._free, self._stale = reduced, mask.copy(), False
        self.factorizations += 1

    def get_state(self) -> dict[str, Any]:
        """The factored matrix (reduced to the free unknowns) and the free mask."""
        if self._matrix is None or self._free is None:
            return {}
        return {"indptr": self._matrix.indptr.copy(), "indices": self._matrix.indices.copy(),
                "data": self._matrix.data.copy(), "free": self._free.copy(),
                "stale": self._stale, "factorizations": self.factorizations}

    def set_state(self, state: dict[str, Any]) -> None:
        """Rebuild the factorisation of :meth:`get_state` (the same bits: SuperLU is
        deterministic)."""
        import scipy.sparse as sp
        self._lu, self._matrix, self._free, self._stale = None, None, None, False
        if not state:
            return
        free = np.asarray(state["free"], dtype=bool)
        size = int(free.sum())
        reduced = sp.csr_matrix((np.asarray(state["data"], dtype=np.float64),
                                 np.asarray(state["indices"]), np.asarray(state["indptr"])),
                                shape=(size, size))
        self._lu = _splu(reduced)
        self._matrix, self._free = reduced, free
        self._stale = bool(state["stale"])
        self.factorizations = int(state["factorizations"])


def _splu(matrix: sp.csr_matrix) -> Any:
    """SuperLU with a minimum-degree ordering of ``Aᵀ + A`` and diagonal pivots: for this
    symmetric matrix the fill of a 100 × 100 cloth is a quarter of COLAMD's, and the
    factorisation four times faster."""
    from scipy.sparse.linalg import splu

    return splu(matrix.tocsc(), permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})
