"""Implicit integration: linearised backward Euler and the filtered conjugate gradient.

Backward Euler, ``y₁ = y₀ + h f(t₁, y₁)``, linearised with one Newton step about ``y₀``
(Baraff & Witkin, "Large Steps in Cloth Simulation", SIGGRAPH 1998):

    (I − h J) Δy = h f(t₀, y₀),   J = ∂f/∂y at y₀.

It is first order and L-stable: stiff springs that make explicit methods blow up at any
useful step are damped instead. A system with particle structure may take the step itself
(:class:`LinearlyImplicitSystem`: the reduced ``(M − h ∂f/∂v − h² ∂f/∂x) Δv = h (f₀ + h
∂f/∂x v₀)`` solved by :func:`motes.linalg.filtered_cg`); any other system gets a finite-difference
Jacobian (dense for small systems, matrix-free GMRES for large ones).
"""

from __future__ import annotations

from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from motes.linalg import CGResult, ReusedFactorization
from motes.ode.base import OdeSystem, StepInfo, Stepper

__all__ = ["BackwardEuler", "LinearlyImplicitSystem"]

DENSE_LIMIT = 400
"""Generic systems up to this many unknowns build their Jacobian column by column."""


@runtime_checkable
class LinearlyImplicitSystem(OdeSystem, Protocol):
    """A system that takes a linearised backward-Euler step itself, using its structure."""

    def implicit_euler_step(self, t: float, y: NDArray[np.float64], dt: float,
                            out: NDArray[np.float64], tolerance: float,
                            guess: NDArray[np.float64] | None = None,
                            factor: ReusedFactorization | None = None) -> CGResult:
        """Write ``y₁`` into ``out``; return the linear solve's record.

        ``guess`` is a starting point for the unknowns of the linear solve (the previous
        step's solution: velocity changes vary slowly, so warm starts save iterations);
        ``factor`` an earlier step's factorisation to precondition it with (the stepper
        keeps it from step to step).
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
        self._factor = ReusedFactorization()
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
            self.last_solve = system.implicit_euler_step(t, y, dt, out, self.tolerance, guess,
                                                         self._factor)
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
            import scipy.sparse.linalg as spla  # only here: 0.1 s of every start-up

            operator = spla.LinearOperator((size, size), dtype=np.float64,
                                           matvec=lambda v: v - dt * jacobian_times(v))
            delta, _ = spla.gmres(operator, dt * f0, rtol=self.tolerance, atol=0.0)
        np.add(y, delta, out=out)
        return out, StepInfo(accepted=True, nfev=nfev)

    def reset(self) -> None:
        self._guess = None
        self._factor = ReusedFactorization()

    def get_state(self) -> dict[str, Any]:
        """The warm start of the next linear solve and the factorisation preconditioning it
        (so a resume continues bit for bit)."""
        state: dict[str, Any] = {} if self._guess is None else {"guess": self._guess.copy()}
        factor = self._factor.get_state()
        if factor:
            state["factor"] = factor
        return state

    def set_state(self, state: dict[str, Any]) -> None:
        guess = state.get("guess")
        self._guess = None if guess is None else np.asarray(guess, dtype=np.float64).copy()
        self._factor.set_state(state.get("factor", {}))
