"""Small shared solvers: the filtered, Jacobi-preconditioned conjugate gradient.

Used by implicit integration (Baraff & Witkin's backward Euler) and by hard constraints
(the Lagrange multipliers of Witkin 1997).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from motes.linalg import _kernels

if TYPE_CHECKING:  # SciPy's sparse modules are imported where used (start-up time)
    import scipy.sparse as sp

__all__ = ["CGResult", "filtered_cg"]


@dataclass(frozen=True, slots=True)
class CGResult:
    """Solution and convergence record of :func:`filtered_cg`."""

    x: NDArray[np.float64]
    iterations: int
    residual: float
    """Final ‖S(b − A x)‖ over the reference max(‖S b‖, scale) (0 when both vanish)."""
    converged: bool


def filtered_cg(apply: Callable[[NDArray[np.float64]], NDArray[np.float64]] | sp.spmatrix,
                b: NDArray[np.float64], free: NDArray[np.float64] | None = None,
                diagonal: NDArray[np.float64] | None = None, tolerance: float = 1e-8,
                max_iterations: int | None = None,
                x0: NDArray[np.float64] | None = None, scale: float = 0.0,
                preconditioner: Callable[[NDArray[np.float64]], NDArray[np.float64]] | None
                = None) -> CGResult:
    """Solve ``S A S x = S b`` by preconditioned conjugate gradient (Baraff & Witkin 1998, §5.3).

    ``S`` is the filter ``diag(free)`` with 1 for free and 0 for constrained unknowns: it
    is applied to every search direction, so constrained unknowns stay exactly at their
    start value (0: a pinned particle's velocity does not change) whatever the iteration
    count. ``diagonal`` is the Jacobi preconditioner (the diagonal of A); ``preconditioner``
    (``r ↦ P⁻¹ r``, symmetric positive definite, e.g. a
    :class:`~motes.linalg.factor.ReusedFactorization`) replaces it.

    Parameters
    ----------
    apply : callable or scipy.sparse matrix
        ``p ↦ A p`` for a symmetric positive (semi-)definite A, shape (N,) → (N,), or A
        itself (then the loop runs compiled, :func:`motes.linalg._kernels.filtered_cg_csr`).
    b : ndarray, shape (N,)
    free : ndarray, shape (N,), optional
        The filter (all ones when omitted).
    tolerance : float
        Stop when ``‖S r‖ ≤ tolerance · max(‖S b‖, scale)``.
    scale : float
        A floor for the residual's reference, for right-hand sides that vanish at an
        equilibrium (where a purely relative test would chase round-off).
    """
    import scipy.sparse as sp
    size = b.shape[0]
    mask = np.ones(size) if free is None else np.asarray(free, dtype=np.float64)
    inverse = np.ones(size) if diagonal is None else 1.0 / np.where(diagonal > 0, diagonal, 1.0)
    limit = max_iterations if max_iterations is not None else max(10, 2 * size)
    x = np.zeros(size) if x0 is None else mask * x0
    if sp.issparse(apply) and preconditioner is None:
        matrix = sp.csr_matrix(apply)
        iterations, residual = _kernels.filtered_cg_csr(
            matrix.indptr.astype(np.int64), matrix.indices.astype(np.int64),
            matrix.data.astype(np.float64), np.ascontiguousarray(b, dtype=np.float64), mask,
            inverse, x, float(tolerance), int(limit), float(scale))
        return CGResult(x=x, iterations=int(iterations), residual=float(residual),
                        converged=residual <= tolerance)
    if sp.issparse(apply):
        matrix = sp.csr_matrix(apply)
        operator: Callable[[NDArray[np.float64]], NDArray[np.float64]] = matrix.dot
    else:
        assert callable(apply)
        operator = apply
    precondition = preconditioner or (lambda r: inverse * r)
    filtered_b = mask * b
    scale = max(float(np.linalg.norm(filtered_b)), scale)
    if scale == 0.0:
        return CGResult(x=x, iterations=0, residual=0.0, converged=True)
    r = filtered_b - mask * operator(x)
    z = mask * precondition(r)
    p = z.copy()
    rz = float(r @ z)
    residual = float(np.linalg.norm(r)) / scale
    iterations = 0
    while residual > tolerance and iterations < limit:
        q = mask * operator(p)
        curvature = float(p @ q)
        if curvature <= 0.0:
            break  # not positive definite along p: stop with the best iterate so far
        alpha = rz / curvature
        x += alpha * p
        r -= alpha * q
        residual = float(np.linalg.norm(r)) / scale
        iterations += 1
        z = mask * precondition(r)
        rz_next = float(r @ z)
        p = z + (rz_next / rz) * p
        rz = rz_next
    return CGResult(x=x, iterations=iterations, residual=residual,
                    converged=residual <= tolerance)
