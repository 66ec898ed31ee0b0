"""Baraff & Witkin's implicit step for particle systems: the solver, apart from the model.

The system (:class:`~motes.particles.ParticleSystem`) supplies forces, their Jacobians and
the pinned particles; this module assembles and solves the linearised backward-Euler step
(*Large Steps in Cloth Simulation*, SIGGRAPH 1998).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from motes.forces.jacobians import DifferentiableForce
from motes.linalg import CGResult, ReusedFactorization, filtered_cg

if TYPE_CHECKING:  # SciPy's sparse modules are imported where used (start-up time)
    import scipy.sparse as sp

    from motes.particles.system import ParticleSystem

__all__ = ["implicit_euler_step"]


def _inertia(particles: Any) -> sp.csr_matrix:
    """M of the solve, (n·d, n·d): ``m_i I`` per particle, plus ``m_a,i a_i a_iᵀ`` where
    the particles have the ``added_mass`` m_a (kg) and unit ``added_axis`` a (n, d)
    fields — fluid that moves with a particle along an axis only (a sheet's normal:
    :class:`motes.coupling.ClothFluid`). Forces see the masses alone."""
    import scipy.sparse as sp
    n, d = particles.n, particles.dim
    matrix = sp.diags(np.repeat(particles.mass, d), format="csr")
    if "added_mass" not in particles.field_names:
        return matrix
    added, axis = particles.field("added_mass"), particles.field("added_axis")
    block = added[:, None, None] * axis[:, :, None] * axis[:, None, :]  # (n, d, d)
    rows = (np.arange(n)[:, None, None] * d + np.arange(d)[None, :, None]).repeat(d, axis=2)
    cols = rows.transpose(0, 2, 1)
    extra = sp.csr_matrix((block.ravel(), (rows.ravel(), cols.ravel())), shape=matrix.shape)
    return (matrix + extra).tocsr()


def _plus(total: sp.csr_matrix | None, term: sp.csr_matrix) -> sp.csr_matrix:
    """``total + term``, keeping the other's pattern where one has no entries (gravity's
    Jacobians are zero: adding them would give the springs' a pattern of its own)."""
    if total is None or total.nnz == 0:
        return term
    return total if term.nnz == 0 else total + term


def _system_matrix(inertia: sp.csr_matrix, damping: sp.csr_matrix | None,
                   stiffness: sp.csr_matrix | None, h: float) -> sp.csr_matrix:
    """``A = M − h D − h² K`` as CSR. Where D and K share their pattern (a force's
    Jacobians on one :class:`~motes.forces.jacobians.BlockPattern`) their entries are
    combined directly: SciPy's sparse sums merge the patterns entry by entry, ~4 ms each
    for a 100 × 100 cloth."""
    import scipy.sparse as sp
    if (damping is not None and stiffness is not None and damping.has_sorted_indices
            and stiffness.has_sorted_indices and np.array_equal(damping.indptr, stiffness.indptr)
            and np.array_equal(damping.indices, stiffness.indices)):
        data = -h * damping.data - (h * h) * stiffness.data
        forces = sp.csr_matrix((data, stiffness.indices, stiffness.indptr),
                               shape=stiffness.shape)
        return (inertia + forces).tocsr()
    matrix = inertia
    if damping is not None:
        matrix = matrix - h * damping
    if stiffness is not None:
        matrix = matrix - (h * h) * stiffness
    return matrix.tocsr()


def implicit_euler_step(system: ParticleSystem, t: float, y: NDArray[np.float64], dt: float,
                        out: NDArray[np.float64], tolerance: float,
                        guess: NDArray[np.float64] | None = None,
                        factor: ReusedFactorization | None = None) -> CGResult:
    """Linearised backward Euler in Baraff & Witkin's reduced form (SIGGRAPH 1998, §3).

    Writes ``[x₁, v₁]`` into ``out`` and returns the linear solve's record; ``guess`` warm
    starts the solve (the last step's Δv), ``factor`` preconditions it with an earlier
    step's factorised matrix where every force has a Jacobian.

    ``(M − h D − h² K) Δv = h (f₀ + h K v₀)``, ``v₁ = v₀ + Δv``, ``x₁ = x₀ + h v₁``, with
    ``K = ∂f/∂x`` and ``D = ∂f/∂v`` (M holds, beside the masses, the fluid a particle
    drags along where a coupling says so: :func:`_inertia`): analytic (and made definite)
    for forces that are :class:`~motes.forces.jacobians.DifferentiableForce`,
    finite-difference directional derivatives for the others. Solved by
    :func:`motes.linalg.filtered_cg` with the pinned particles filtered out (their velocity
    does not change), preconditioned by ``factor`` or else by the diagonal (Jacobi).
    """
    if system.constraints is not None:
        raise ValueError("backward_euler does not handle hard constraints; use an "
                         "explicit method (rk4) or pinned particles")
    n, d = system.particles.n, system.particles.dim
    size = n * d
    x0, v0 = y[:size], y[size : 2 * size]
    ctx = system.context(t, y)
    f0 = np.zeros((n, d))
    single = np.empty((n, d))
    base = np.zeros((n, d))  # the Jacobian-less forces at y, for their differences
    largest = 0.0  # the largest single force: the scale of the solve's residual
    stiffness, damping = None, None
    others = []
    for force in system.forces:
        single.fill(0.0)
        force.accumulate(ctx, single)
        f0 += single
        largest = max(largest, float(np.linalg.norm(single)))
        if isinstance(force, DifferentiableForce):
            k, c = force.jacobians(ctx, definite=True)
            stiffness, damping = _plus(stiffness, k), _plus(damping, c)
        else:
            others.append(force)
            base += single
    f0_flat = f0.reshape(-1)
    inertia = _inertia(system.particles)
    epsilon = np.sqrt(np.finfo(float).eps) * (1.0 + float(np.linalg.norm(x0)))

    def other_derivative(dx: NDArray[np.float64], dv: NDArray[np.float64]
                         ) -> NDArray[np.float64]:
        """Directional derivative of the Jacobian-less forces along (dx, dv)."""
        norm = float(np.sqrt(dx @ dx + dv @ dv))
        if not others or norm == 0.0:
            return np.zeros(size)
        step = epsilon / norm
        shifted = np.concatenate([x0 + step * dx, v0 + step * dv])
        moved = system.context(t, shifted)
        total = np.zeros((n, d))
        for force in others:
            force.accumulate(moved, total)
        return np.asarray((total - base).reshape(-1) / step)

    def apply(p: NDArray[np.float64]) -> NDArray[np.float64]:
        result = inertia @ p
        if damping is not None:
            result -= dt * (damping @ p)
        if stiffness is not None:
            result -= dt * dt * (stiffness @ p)
        if others:
            result -= dt * other_derivative(dt * p, p)
        return np.asarray(result)

    rhs = dt * f0_flat
    if stiffness is not None:
        rhs += dt * dt * (stiffness @ v0)
    if others:
        rhs += dt * dt * other_derivative(v0, np.zeros(size))
    diagonal = inertia.diagonal().copy()
    if damping is not None:
        diagonal -= dt * damping.diagonal()
    if stiffness is not None:
        diagonal -= dt * dt * stiffness.diagonal()
    pinned = system.pinned
    free = None if pinned is None else np.repeat(~pinned, d).astype(np.float64)
    operator: Any = apply
    preconditioner = None
    if not others:
        # Every force has a Jacobian: assemble A once and let the compiled CG run.
        operator = _system_matrix(inertia, damping, stiffness, dt)
        if factor is not None:
            preconditioner = factor.preconditioner(operator, free)
    solve = filtered_cg(operator, rhs, free=free, diagonal=diagonal, tolerance=tolerance,
                        x0=guess, scale=dt * largest, preconditioner=preconditioner)
    if preconditioner is not None and factor is not None:
        factor.solved(solve.iterations)
    velocity = out[size : 2 * size]
    np.add(v0, solve.x, out=velocity)
    np.add(x0, dt * velocity, out=out[:size])
    return solve
