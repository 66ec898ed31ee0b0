"""Implicit integration: linearised backward Euler and the filtered conjugate gradient.

Backward Euler, ``y₁ = y₀ + h f(t₁, y₁)``, linearised with one Newton step about ``y₀``
(Baraff & Witkin, "Large Steps in Cloth Simulation", SIGGRAPH 1998):

    (I − h J) Δy = h f(t₀, y₀),   J = ∂f/∂y at y₀.

It is first order and L-stable: stiff springs that make explicit methods blow up at any
useful step are damped instead. A system with particle structure may take the step itself
(:class:`LinearlyImplicitSystem`: the reduced ``(M − h ∂f/∂v − h² ∂f/∂x) Δv = h (f₀ + h
∂f/∂x v₀)`` solved by :func:`filtered_cg`); any other system gets a finite-difference
Jacobian (dense for small systems, matrix-free GMRES for large ones).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from motes.ode import _kernels
from motes.ode.base import OdeSystem, StepInfo, Stepper

__all__ = ["BackwardEuler", "CGResult", "LinearlyImplicitSystem", "filtered_cg"]

DENSE_LIMIT = 400
"""Generic systems up to this many unknowns build their Jacobian column by column."""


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
                x0: NDArray[np.float64] | None = None, scale: float = 0.0) -> CGResult:
    """Solve ``S A S x = S b`` by preconditioned conjugate gradient (Baraff & Witkin 1998, §5.3).

    ``S`` is the filter ``diag(free)`` with 1 for free and 0 for constrained unknowns: it
    is applied to every search direction, so constrained unknowns stay exactly at their
    start value (0: a pinned particle's velocity does not change) whatever the iteration
    count. ``diagonal`` is the Jacobi preconditioner (the diagonal of A).

    Parameters
    ----------
    apply : callable or scipy.sparse matrix
        ``p ↦ A p`` for a symmetric positive (semi-)definite A, shape (N,) → (N,), or A
        itself (then the loop runs compiled, :func:`motes.ode._kernels.filtered_cg_csr`).
    b : ndarray, shape (N,)
    free : ndarray, shape (N,), optional
        The filter (all ones when omitted).
    tolerance : float
        Stop when ``‖S r‖ ≤ tolerance · max(‖S b‖, scale)``.
    scale : float
        A floor for the residual's reference, for right-hand sides that vanish at an
        equilibrium (where a purely relative test would chase round-off).
    """
    size = b.shape[0]
    mask = np.ones(size) if free is None else np.asarray(free, dtype=np.float64)
    inverse = np.ones(size) if diagonal is None else 1.0 / np.where(diagonal > 0, diagonal, 1.0)
    limit = max_iterations if max_iterations is not None else max(10, 2 * size)
    x = np.zeros(size) if x0 is None else mask * x0
    if sp.issparse(apply):
        matrix = sp.csr_matrix(apply)
        iterations, residual = _kernels.filtered_cg_csr(
            matrix.indptr.astype(np.int64), matrix.indices.astype(np.int64),
            matrix.data.astype(np.float64), np.ascontiguousarray(b, dtype=np.float64), mask,
            inverse, x, float(tolerance), int(limit), float(scale))
        return CGResult(x=x, iterations=int(iterations), residual=float(residual),
                        converged=residual <= tolerance)
    assert callable(apply)
    filtered_b = mask * b
    scale = max(float(np.linalg.norm(filtered_b)), scale)
    if scale == 0.0:
        return CGResult(x=x, iterations=0, residual=0.0, converged=True)
    r = filtered_b - mask * apply(x)
    z = mask * inverse * r
    p = z.copy()
    rz = float(r @ z)
    residual = float(np.linalg.norm(r)) / scale
    iterations = 0
    while residual > tolerance and iterations < limit:
        q = mask * apply(p)
        curvature = float(p @ q)
        if curvature <= 0.0:
            break  # not positive definite along p: stop with the best iterate so far
        alpha = rz / curvature
        x += alpha * p
        r -= alpha * q
        residual = float(np.linalg.norm(r)) / scale
        iterations += 1
        z = mask * inverse * r
        rz_next = float(r @ z)
        p = z + (rz_next / rz) * p
        rz = rz_next
    return CGResult(x=x, iterations=iterations, residual=residual,
                    converged=residual <= tolerance)


@runtime_checkable
class LinearlyImplicitSystem(OdeSystem, Protocol):
    """A system that takes a linearised backward-Euler step itself, using its structure."""

    def implicit_euler_step(self, t: float, y: NDArray[np.float64], dt: float,
                            out: NDArray[np.float64], tolerance: float,
                            guess: NDArray[np.float64] | None = None) -> CGResult:
        """Write ``y₁`` into ``out``; return the linear solve's record.

        ``guess`` is a starting point for the unknowns of the linear solve (the previous
        step's solution: velocity changes vary slowly, so warm starts save iterations).
        """


class BackwardEuler(Stepper):
    """Linearised backward Euler (one Newton step), first order, L-stable.

    Parameters
    ----------
    tolerance : float
        Relative residual of the linear solve. The step itself errs by O(h²), so a solve
        much tighter than that buys nothing; stiff cloth needs hundreds of CG iterations
        at 1e-8 and a fraction of them at the default.

    Attributes
    ----------
    last_solve : CGResult or None
        Record of the most recent structured solve (particle systems).
    """

    name: ClassVar[str] = "backward_euler"
    order: ClassVar[int] = 1

    def __init__(self, tolerance: float = 1e-5) -> None:
        self.tolerance = tolerance
        self.last_solve: CGResult | None = None
        self._guess: NDArray[np.float64] | None = None
        self._out: NDArray[np.float64] | None = None
        self._f: NDArray[np.float64] | None = None

    def step(self, system: OdeSystem, t: float, y: NDArray[np.float64], dt: float
             ) -> tuple[NDArray[np.float64], StepInfo]:
        if self._out is None or self._out.shape != y.shape:
            self._out = np.empty_like(y)
            self._f = np.empty_like(y)
        out, f0 = self._out, self._f
        assert f0 is not None
        if isinstance(system, LinearlyImplicitSystem):
            guess = self._guess if self._guess is not None and (
                2 * self._guess.shape[0] == y.shape[0]) else None
            self.last_solve = system.implicit_euler_step(t, y, dt, out, self.tolerance, guess)
            self._guess = self.last_solve.x.copy()
            return out, StepInfo(accepted=True, nfev=1 + self.last_solve.iterations)
        system.derivative(t, y, f0)
        nfev = 1
        size = y.shape[0]
        epsilon = np.sqrt(np.finfo(float).eps) * (1.0 + float(np.linalg.norm(y)))
        shifted = np.empty_like(y)
        column = np.empty_like(y)

        def jacobian_times(v: NDArray[np.float64]) -> NDArray[np.float64]:
            nonlocal nfev
            norm = float(np.linalg.norm(v))
            if norm == 0.0:
                return np.zeros_like(v)
            step = epsilon / norm
            np.multiply(v, step, out=shifted)
            np.add(shifted, y, out=shifted)
            system.derivative(t, shifted, column)
            nfev += 1
            return (column - f0) / step

        if size <= DENSE_LIMIT:
            jacobian = np.empty((size, size))
            unit = np.zeros(size)
            for k in range(size):
                unit[k] = 1.0
                jacobian[:, k] = jacobian_times(unit)
                unit[k] = 0.0
            delta = np.linalg.solve(np.eye(size) - dt * jacobian, dt * f0)
        else:
            operator = spla.LinearOperator((size, size), dtype=np.float64,
                                           matvec=lambda v: v - dt * jacobian_times(v))
            delta, _ = spla.gmres(operator, dt * f0, rtol=self.tolerance, atol=0.0)
        np.add(y, delta, out=out)
        return out, StepInfo(accepted=True, nfev=nfev)

    def reset(self) -> None:
        self._guess = None

    def get_state(self) -> dict[str, Any]:
        """The warm start of the next linear solve (so a resume continues bit for bit)."""
        return {} if self._guess is None else {"guess": self._guess.copy()}

    def set_state(self, state: dict[str, Any]) -> None:
        guess = state.get("guess")
        self._guess = None if guess is None else np.asarray(guess, dtype=np.float64).copy()
