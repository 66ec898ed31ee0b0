"""Hard constraints by Lagrange multipliers (Witkin, "Constrained Dynamics", SIGGRAPH 1997).

Each constraint is a function ``C(x) = 0`` of the positions. Given the applied forces
``Q``, the constraint force ``Q̂ = Jᵀλ`` that keeps ``C̈ = 0`` solves

    J W Jᵀ λ = −J̇ q̇ − J W Q − k_s C − k_d Ċ,

with ``J = ∂C/∂x``, ``W = M⁻¹`` and feedback terms ``k_s C + k_d Ċ`` that pull back the
drift integration leaves. ``J W Jᵀ`` is symmetric positive definite for independent
constraints, so λ comes from :func:`motes.linalg.filtered_cg` (or, for a few
dozen constraints, a dense direct solve).

How to add a constraint
-----------------------
Write a keyword-only dataclass with ``rows(position, velocity) -> ConstraintRows`` giving the
values ``C`` and ``Ċ``, the Jacobian ``J`` in triplet form, and ``J̇ q̇``; the solver stacks
every constraint's rows. Tests check ``J`` against finite differences of ``C``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.linalg import CGResult, filtered_cg

if TYPE_CHECKING:  # SciPy's sparse modules are imported where used (start-up time)
    import scipy.sparse as sp

__all__ = ["CircleWire", "ConstraintRows", "ConstraintSolver", "Distance", "Pin"]

DENSE_CONSTRAINTS = 64
"""Up to this many scalar constraints λ comes from a dense direct solve; beyond, from the
compiled conjugate gradient on the sparse ``J W Jᵀ``."""


@dataclass(frozen=True)
class ConstraintRows:
    """``m`` scalar constraints: ``C``, ``Ċ``, ``J̇q̇`` (m,) and ``J`` as triplets."""

    value: NDArray[np.float64]
    rate: NDArray[np.float64]
    jdot_qdot: NDArray[np.float64]
    rows: NDArray[np.int64]
    columns: NDArray[np.int64]
    entries: NDArray[np.float64]


@runtime_checkable
class Constraint(Protocol):
    """Anything that reports constraint rows."""

    def rows(self, position: NDArray[np.float64], velocity: NDArray[np.float64]
             ) -> ConstraintRows:
        """The constraint values, rates and Jacobian at a state."""


def _columns(particles: NDArray[np.int64], d: int) -> NDArray[np.int64]:
    return (particles[:, None] * d + np.arange(d)[None, :]).ravel()


@dataclass(frozen=True, kw_only=True)
class Distance:
    """Rods: ``C = ½(|x_a − x_b|² − L²)`` for each pair (Witkin's form, smooth at 0).

    Parameters
    ----------
    pairs : array_like of int, shape (m, 2)
    lengths : array_like, shape (m,)
        ``L``, m.
    """

    pairs: ArrayLike
    lengths: ArrayLike

    def rows(self, position: NDArray[np.float64], velocity: NDArray[np.float64]
             ) -> ConstraintRows:
        pairs = np.asarray(self.pairs, dtype=np.int64).reshape(-1, 2)
        lengths = np.broadcast_to(np.asarray(self.lengths, dtype=np.float64), len(pairs))
        d = position.shape[1]
        a, b = pairs[:, 0], pairs[:, 1]
        l = position[a] - position[b]  # noqa: E741 - Witkin's symbol
        ldot = velocity[a] - velocity[b]
        m = len(pairs)
        rows = np.repeat(np.arange(m), 2 * d)
        columns = np.concatenate([_columns(a, d).reshape(m, d), _columns(b, d).reshape(m, d)],
                                 axis=1).ravel()
        entries = np.concatenate([l, -l], axis=1).ravel()
        return ConstraintRows(value=0.5 * (np.einsum("ij,ij->i", l, l) - lengths**2),
                              rate=np.einsum("ij,ij->i", l, ldot),
                              jdot_qdot=np.einsum("ij,ij->i", ldot, ldot),
                              rows=rows, columns=columns, entries=entries)


@dataclass(frozen=True, kw_only=True)
class CircleWire:
    """A bead on a circle: ``C = ½(|x − c|² − R²)`` (and, in 3-D, ``n·(x − c) = 0``).

    Parameters
    ----------
    particle : int
    center : sequence of float
    radius : float
    normal : sequence of float, optional
        Axis of the circle in 3-D (default z).
    """

    particle: int
    center: Sequence[float]
    radius: float
    normal: Sequence[float] | None = None

    def rows(self, position: NDArray[np.float64], velocity: NDArray[np.float64]
             ) -> ConstraintRows:
        d = position.shape[1]
        r = position[self.particle] - np.asarray(self.center, dtype=np.float64)
        v = velocity[self.particle]
        columns = _columns(np.array([self.particle]), d)
        value = [0.5 * (r @ r - self.radius**2)]
        rate = [r @ v]
        jdot = [v @ v]
        rows = [np.zeros(d, dtype=np.int64)]
        entries = [r]
        if d == 3:
            axis = np.asarray(self.normal if self.normal is not None else (0.0, 0.0, 1.0))
            axis = axis / np.linalg.norm(axis)
            value.append(axis @ r)
            rate.append(axis @ v)
            jdot.append(0.0)
            rows.append(np.ones(d, dtype=np.int64))
            entries.append(axis)
        count = len(value)
        return ConstraintRows(value=np.array(value), rate=np.array(rate),
                              jdot_qdot=np.array(jdot), rows=np.concatenate(rows),
                              columns=np.tile(columns, count), entries=np.concatenate(entries))


@dataclass(frozen=True, kw_only=True)
class Pin:
    """A particle held at a point: ``C = x − p`` (d constraints)."""

    particle: int
    point: Sequence[float]

    def rows(self, position: NDArray[np.float64], velocity: NDArray[np.float64]
             ) -> ConstraintRows:
        d = position.shape[1]
        return ConstraintRows(
            value=position[self.particle] - np.asarray(self.point, dtype=np.float64),
            rate=velocity[self.particle].copy(), jdot_qdot=np.zeros(d),
            rows=np.arange(d), columns=_columns(np.array([self.particle]), d),
            entries=np.ones(d))


@dataclass(kw_only=True)
class ConstraintSolver:
    """Adds ``Jᵀλ`` for every constraint to the applied forces (called by the system).

    Parameters
    ----------
    constraints : sequence of Constraint
    stiffness, damping : float
        Feedback ``k_s`` (1/s²) and ``k_d`` (1/s) against drift: ``C`` returns like a
        critically damped oscillator of 100 rad/s by default, fast against the motion and
        slow against the step (ω·dt = 0.1 at dt = 1 ms; RK4 needs ω·dt < 2.8).
    tolerance : float
        Relative residual of the CG solve for λ.
    """

    constraints: Sequence[Constraint]
    stiffness: float = 1e4
    damping: float = 200.0
    tolerance: float = 1e-12
    last_solve: CGResult | None = field(default=None, repr=False)

    def _rows(self, position: NDArray[np.float64], velocity: NDArray[np.float64]
              ) -> ConstraintRows:
        """Every constraint's rows stacked (row numbers offset)."""
        parts = [c.rows(position, velocity) for c in self.constraints]
        offsets = np.cumsum([0, *(len(p.value) for p in parts)])
        return ConstraintRows(
            value=np.concatenate([p.value for p in parts]),
            rate=np.concatenate([p.rate for p in parts]),
            jdot_qdot=np.concatenate([p.jdot_qdot for p in parts]),
            rows=np.concatenate([p.rows + o for p, o in zip(parts, offsets, strict=False)]),
            columns=np.concatenate([p.columns for p in parts]),
            entries=np.concatenate([p.entries for p in parts]))

    def stack(self, position: NDArray[np.float64], velocity: NDArray[np.float64]
              ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                         sp.csr_matrix]:
        """``C``, ``Ċ``, ``J̇q̇`` of all constraints and ``J`` (m, n·d)."""
        stacked = self._rows(position, velocity)
        return stacked.value, stacked.rate, stacked.jdot_qdot, _sparse(stacked, position.size)

    def add_forces(self, position: NDArray[np.float64], velocity: NDArray[np.float64],
                   mass: NDArray[np.float64], forces: NDArray[np.float64]) -> None:
        """Add the constraint forces to ``forces`` (n, d), which holds the applied ones."""
        if not self.constraints:
            return
        stacked = self._rows(position, velocity)
        count = len(stacked.value)
        inverse_mass = np.repeat(1.0 / mass, position.shape[1])
        applied = forces.reshape(-1)
        feedback = -stacked.jdot_qdot - self.stiffness * stacked.value - (
            self.damping * stacked.rate)
        if count <= DENSE_CONSTRAINTS:
            # A handful of constraints: a direct solve beats any iteration (and sparse
            # bookkeeping costs more than the arithmetic).
            dense = np.zeros((count, position.size))
            dense[stacked.rows, stacked.columns] = stacked.entries
            rhs = feedback - dense @ (inverse_mass * applied)
            matrix = (dense * inverse_mass) @ dense.T
            lam = np.asarray(np.linalg.solve(matrix, rhs), dtype=np.float64)
            residual = float(np.linalg.norm(matrix @ lam - rhs)
                             / max(float(np.linalg.norm(rhs)), 1e-300))
            self.last_solve = CGResult(x=lam, iterations=0, residual=residual, converged=True)
            forces += (dense.T @ lam).reshape(forces.shape)
            return
        jacobian = _sparse(stacked, position.size)
        rhs = feedback - jacobian @ (inverse_mass * applied)
        transposed = jacobian.T.tocsr()
        weighted = jacobian.copy()
        weighted.data = weighted.data * inverse_mass[weighted.indices]
        system = (weighted @ transposed).tocsr()
        self.last_solve = filtered_cg(system, rhs, diagonal=system.diagonal(),
                                      tolerance=self.tolerance,
                                      max_iterations=10 * len(rhs) + 10)
        forces += (transposed @ self.last_solve.x).reshape(forces.shape)

    def drift(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """``C`` of every constraint at ``position`` (velocities do not matter)."""
        return self.stack(position, np.zeros_like(position))[0]


def _sparse(stacked: ConstraintRows, size: int) -> sp.csr_matrix:
    """``J`` as CSR; the rows come in order, so the triplets are CSR order already."""
    import scipy.sparse as sp
    count = len(stacked.value)
    indptr = np.zeros(count + 1, dtype=np.int64)
    np.cumsum(np.bincount(stacked.rows, minlength=count), out=indptr[1:])
    return sp.csr_matrix((stacked.entries, stacked.columns, indptr), shape=(count, size))
