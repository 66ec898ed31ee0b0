"""Divergence-free SPH (Bender & Koschier 2017): two velocity solves a step."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.sph import _kernels
from motes.sph.free_bodies import BodyResponse
from motes.sph.solver import (
    FULL_NEIGHBOURHOOD,
    PressureSolver,
    hydrostatic_boundary,
    sample_forces,
)

if TYPE_CHECKING:
    from motes.sph.neighbourhood import Neighbourhood

__all__ = ["DFSPH"]


@dataclass(kw_only=True)
class DFSPH(PressureSolver):
    """Divergence-free SPH (Bender & Koschier, "Divergence-Free SPH for Incompressible and
    Viscous Fluids", TVCG 2017).

    Two solves per step share the factor ``α_i = 1/(|Σ_j V_j∇W_ij|² +
    Σ_j |V_j∇W_ij|²)`` (ρ0 factored out; eq. 9): the **divergence solve** at the start of
    the step drives ``Dρ/Dt`` to zero, the **constant-density solve** after the
    non-pressure forces drives the predicted density ``ρ*/ρ0 = ρ/ρ0 + Δt Σ V_j v_ij·∇W_ij``
    to one. Each iteration changes ``κ̂_i`` by a Chebyshev-accelerated Jacobi update built
    from ``s_i α_i / Δt^k``, keeping ``κ̂_i ≥ 0`` (``s`` the residual; no divergence
    correction for particles with too few neighbours), and moves the velocities by
    ``Δv_i = −Δt Σ_j V_j (κ̂_i + κ̂_j) ∇W_ij − 2 Δt Σ_b V_b κ̂_i ∇W_ib`` (the boundary
    carries the mirrored pressure). Both start from the previous
    step's pressures (warm start).

    Parameters
    ----------
    density_tolerance : float
        Mean relative density error that ends the constant-density solve (0.01 %).
    divergence_tolerance : float
        Mean ``Δt · Dρ/Dt / ρ0`` that ends the divergence solve (0.1 %).
    min_iterations, max_iterations : int
        Bounds of each solve.
    divergence : bool
        Run the divergence solve at all.
    relaxation : float
        ω of the relaxed Jacobi update ``δk = ω α s`` of the first iterations. The Jacobi
        iteration matrix ``diag(α) A`` of a fluid at rest on a lattice has eigenvalues up
        to 2.08 (2-D) and 2.50 (3-D) (measured, ``tests/sph``): beyond 2, the unrelaxed
        loop (ω = 1, as in SPlisHSPlasH) amplifies the highest-frequency pressure mode.
        ω = 0.6 damps every mode.
    jacobi_iterations : int
        Jacobi iterations before a solve that has not converged switches to Chebyshev.
    spectrum : tuple of float
        ``(low, high)``: the interval the Chebyshev iteration assumes for the eigenvalues
        of ``diag(α) A``. ``high`` must bound them; modes below ``low`` still converge,
        only more slowly. Chebyshev pays off only over many iterations (over [0.01, 2.8]
        five iterations reduce the worst mode by just 16 %, Jacobi's 0.4 per iteration
        does better on local errors), hence Jacobi first. In a resting column 20 spacings
        tall the density solve averages 16 iterations where Jacobi alone took 79 and hit
        its limit every third step. Where a crowd has modes above ``high`` (an impact:
        the 195,000-particle dam break's block landing on the floor) the error grows; a
        solve whose error passes twice its best goes back to its best pressure and goes
        on with ``high`` 1.5 times larger.
    warm_start : float
        Fraction of the last step's pressure the density solve starts from (the
        divergence solve starts from half that).
    strong_coupling : bool
        Move the free rigid bodies of the neighbourhood with the pressure inside both
        solves (:mod:`motes.sph.free_bodies`); off, they feel it only after the step
        (Akinci et al. 2012's weak coupling, unstable for a body lighter than the fluid
        it moves with).
    """

    name: ClassVar[str] = "dfsph"
    density_tolerance: float = 1e-4
    divergence_tolerance: float = 1e-3
    min_iterations: int = 2
    max_iterations: int = 100
    divergence: bool = True
    relaxation: float = 0.6
    jacobi_iterations: int = 8
    spectrum: tuple[float, float] = (0.01, 2.8)
    warm_start: float = 1.0
    strong_coupling: bool = True
    density_iterations: int = field(init=False, default=0)
    divergence_iterations: int = field(init=False, default=0)
    density_residual: float = field(init=False, default=0.0)
    pressure: NDArray[np.float64] = field(init=False, repr=False,
                                          default_factory=lambda: np.zeros(0))
    """The pressure of the last constant-density solve, ``p_i = κ̂_i ρ_i² / ρ0``, Pa."""
    _alpha: NDArray[np.float64] = field(init=False, repr=False,
                                        default_factory=lambda: np.zeros(0))
    _count: NDArray[np.int64] = field(init=False, repr=False,
                                      default_factory=lambda: np.zeros(0, np.int64))
    _density_pressure: NDArray[np.float64] = field(init=False, repr=False,
                                                   default_factory=lambda: np.zeros(0))
    _divergence_pressure: NDArray[np.float64] = field(init=False, repr=False,
                                                      default_factory=lambda: np.zeros(0))
    _ids: NDArray[np.int64] = field(init=False, repr=False,
                                    default_factory=lambda: np.zeros(0, np.int64))
    _response: BodyResponse | None = field(init=False, repr=False, default=None)
    _hydrostatic_forces: NDArray[np.float64] | None = field(init=False, repr=False,
                                                            default=None)
    _response_hood: Neighbourhood | None = field(init=False, repr=False, default=None)

    def __post_init__(self) -> None:
        if not (self.density_tolerance > 0 and self.divergence_tolerance > 0):
            raise ValueError("tolerances must be > 0")
        if not 0 < self.relaxation < 2:
            raise ValueError(f"relaxation must be in (0, 2), got {self.relaxation}")
        if self.jacobi_iterations < 0:
            raise ValueError(f"jacobi_iterations must be ≥ 0, got {self.jacobi_iterations}")
        low, high = self.spectrum
        if not 0 < low < high:
            raise ValueError(f"spectrum must be (low, high) with 0 < low < high, got "
                             f"{self.spectrum}")
        if not 1 <= self.min_iterations <= self.max_iterations:
            raise ValueError("need 1 ≤ min_iterations ≤ max_iterations")

    def _factors(self, hood: Neighbourhood) -> None:
        n = hood.n
        self._alpha, self._count = np.empty(n), np.empty(n, np.int64)
        _kernels.dfsph_factors(hood.mass, hood.boundary_volume, n, hood.starts, hood.indices,
                               hood.gradients, hood.rest_density, self._alpha, self._count)
        self._follow(hood.ids)

    def _follow(self, ids: NDArray[np.int64]) -> None:
        """Keep the warm start with its particles: survivors of births and deaths keep
        their pressure, newcomers start from none."""
        if self._ids.shape == ids.shape and np.array_equal(self._ids, ids):
            return
        for name in ("_density_pressure", "_divergence_pressure"):
            memory = getattr(self, name)
            carried = np.zeros(ids.shape[0])
            if memory.shape[0] == self._ids.shape[0] and memory.shape[0]:
                # Ids only grow and removal keeps order: both lists are sorted by birth.
                order = np.argsort(self._ids, kind="stable")
                place = np.searchsorted(self._ids[order], ids)
                place = np.minimum(place, len(order) - 1)
                found = self._ids[order][place] == ids
                carried[found] = memory[order[place[found]]]
            setattr(self, name, carried)
        self._ids = ids.copy()

    def _solve(self, hood: Neighbourhood, velocity: NDArray[np.float64], dt: float,
               memory: NDArray[np.float64], warm_start: float,
               source: NDArray[np.float64] | None, tolerance: float,
               active: NDArray[np.bool_] | None, min_iterations: int,
               response: BodyResponse | None) -> tuple[int, float]:
        """The shared projected Chebyshev-Jacobi loop; returns iterations and the final error.

        ``k = κ̂ Δt²`` starts from ``warm_start × memory × Δt²`` and ends in ``memory`` as
        ``κ̂`` (carrying k itself would scale the pressure by (Δt_old/Δt)² whenever the
        step changes: a frame's closing half steps started at 4× the pressure, a jitter
        of ±60 % in a resting column). The residual is ``s = source + Δt div v`` for the
        density solve (``source`` = ρ/ρ0 − 1) and ``Δt div v`` for the divergence solve
        (``source`` None); each iteration sets ``k ← max(k + d, 0)`` and moves the
        velocities by ``−(1/Δt) Σ V (δk_i + δk_j) ∇W`` for the change δk, where the
        direction ``d`` mixes the last change and the preconditioned residual ``α s`` with
        Chebyshev's weights for the spectrum (``d = α s / θ`` at first: Jacobi relaxed by
        1/θ); an iteration that raises the error restarts the recurrence. Keeping ``k ≥ 0``
        rather than clamping the residual (SPlisHSPlasH) lets an over-pressure left by the
        warm start relax again, so the whole pressure can be carried over without compounding; the
        fluid still never pulls (no tension at the free surface). The error is the mean
        complementarity residual: compression anywhere, expansion where k > 0. With free
        bodies (``response``) every change also moves them, and the residual sees their
        samples' new velocities (strong coupling, :mod:`motes.sph.free_bodies`).
        """
        mass, volume, n = hood.mass, hood.boundary_volume, hood.n
        starts, indices, gradients = hood.starts, hood.indices, hood.gradients
        rest = hood.rest_density
        moving = hood.boundary_velocity if response is None else response.velocity
        divergence = np.empty(n)

        def push(change: NDArray[np.float64]) -> None:
            _kernels.apply_pressure(mass, volume, n, starts, indices, gradients, rest,
                                             change, 1.0 / dt, velocity)
            if response is not None:
                response.push(change, dt)

        def residual_of() -> NDArray[np.float64]:
            _kernels.velocity_divergence(velocity, moving, mass, volume, n, starts,
                                         indices, gradients, rest, divergence)
            residual = dt * divergence if source is None else source + dt * divergence
            if active is not None:
                residual[~active] = 0.0
            return residual

        def error_of(residual: NDArray[np.float64]) -> float:
            if not n:
                return 0.0
            return float(np.where(pressure > 0, np.abs(residual),
                                  np.maximum(residual, 0.0)).mean())

        # The memory is κ̂ = k / Δt², the pressure itself: a step of another size (the two
        # half steps that end a frame) starts from the same pressure, not the same k.
        pressure = warm_start * memory * dt**2
        if active is not None:
            pressure[~active] = 0.0
        if np.any(pressure):
            push(pressure)
        residual = residual_of()
        iterations, error = 0, error_of(residual)
        # Relaxed Jacobi first: it damps the local (high-frequency) errors that most steps
        # have fastest. A solve still short of the tolerance after `jacobi_iterations` is
        # left with the slow, column-wide modes, and continues with Chebyshev's
        # semi-iteration on diag(α) A (Saad, "Iterative Methods for Sparse Linear
        # Systems", 2003, Alg. 12.1) over the spectrum [low, high]: θ its centre, δ its
        # half width.
        low, high = self.spectrum
        centre, half_width = (high + low) / 2, (high - low) / 2
        sigma = centre / half_width
        rho, direction = 0.0, self.relaxation * residual * self._alpha
        best, best_pressure = error, pressure.copy()
        while iterations < self.max_iterations and (
                iterations < min_iterations or error > tolerance):
            updated = np.maximum(pressure + direction, 0.0)
            change = updated - pressure
            push(change)
            pressure = updated
            iterations += 1
            residual = residual_of()
            error, last_error = error_of(residual), error
            if error < best:
                best, best_pressure = error, pressure.copy()
            elif error > 2.0 * best and iterations >= self.jacobi_iterations:
                # Diverging: a crowd (an impact) has modes above the assumed spectrum,
                # which Chebyshev's weights amplify. Back to the best pressure, and on
                # over a spectrum half as wide again.
                push(best_pressure - pressure)
                pressure = best_pressure.copy()
                residual = residual_of()
                error = best
                high *= 1.5
                centre, half_width = (high + low) / 2, (high - low) / 2
                sigma, rho = centre / half_width, 0.0
            preconditioned = residual * self._alpha
            if iterations < self.jacobi_iterations:
                direction = self.relaxation * preconditioned
            elif rho == 0.0 or error > last_error:
                # Start (or restart, when the κ ≥ 0 projection moved the active set and
                # the error rose) the Chebyshev recurrence from its first step.
                rho, direction = 1.0 / sigma, preconditioned / centre
            else:
                rho_next = 1.0 / (2.0 * sigma - rho)
                direction = (rho_next * rho) * change + (2.0 * rho_next / half_width) * (
                    preconditioned)
                rho = rho_next
        memory[:] = pressure / dt**2
        return iterations, error

    def _free_bodies(self, hood: Neighbourhood) -> BodyResponse | None:
        """The step's free bodies, followed from the divergence solve into the density
        solve."""
        if hood.free_bodies is None or not self.strong_coupling:
            return None
        if self._response is None or self._response_hood is not hood:
            self._response, self._response_hood = BodyResponse(hood), hood
        return self._response

    def divergence_solve(self, hood: Neighbourhood, velocity: NDArray[np.float64],
                         dt: float) -> None:
        self._factors(hood)
        response = self._free_bodies(hood)
        if not self.divergence or hood.n == 0:
            self.divergence_iterations = 0
            return
        # Particles near the free surface lack neighbours; their divergence is not physical.
        active = self._count >= FULL_NEIGHBOURHOOD[hood.dim]
        self.divergence_iterations, _ = self._solve(
            hood, velocity, dt, self._divergence_pressure, 0.5 * self.warm_start, None,
            self.divergence_tolerance, active, min_iterations=1, response=response)

    def density_solve(self, hood: Neighbourhood, velocity: NDArray[np.float64],
                      dt: float) -> None:
        if self._alpha.shape[0] != hood.n:
            self._factors(hood)
        if hood.n == 0:
            return
        floor = (self._density_pressure if self._density_pressure.shape[0] == hood.n
                 else np.zeros(hood.n))
        hydrostatic = hydrostatic_boundary(hood, floor)
        self._hydrostatic_forces = None
        if hydrostatic is not None:
            velocity += dt * hydrostatic[0]
            self._hydrostatic_forces = hydrostatic[1]
        source = hood.density / hood.rest_density - 1.0
        response = self._free_bodies(hood)
        if response is not None:
            response.accelerate(dt)  # the bodies' gravity, as the fluid's came before
            if self._hydrostatic_forces is not None:
                response.kick(dt * self._hydrostatic_forces)
        self.density_iterations, self.density_residual = self._solve(
            hood, velocity, dt, self._density_pressure, self.warm_start, source,
            self.density_tolerance, None, self.min_iterations, response)
        self._response = self._response_hood = None
        # Δv = −Δt Σ m_j/ρ0 (κ̂_i + κ̂_j) ∇W matches −Δt Σ m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W.
        self.pressure = self._density_pressure * hood.density**2 / hood.rest_density

    def boundary_forces(self, hood: Neighbourhood) -> NDArray[np.float64]:
        # Both solves moved particle i by −(1/Δt) V_b 2 k_i ∇W_ib with k = κ̂ Δt² in all
        # (warm start and every iteration's change add up to the final k): a force
        # −m_i V_b 2 κ̂_i ∇W_ib.
        if hood.n == 0 or self._density_pressure.shape[0] != hood.n:
            return np.zeros((len(hood.boundary_volume), 3))
        memory = self._density_pressure.copy()
        if self._divergence_pressure.shape[0] == hood.n:
            memory += self._divergence_pressure
        forces = sample_forces(hood, 2.0 * memory)
        if self._hydrostatic_forces is not None:
            forces += self._hydrostatic_forces
        return forces

    def summary(self) -> dict[str, Any]:
        return {"density_iterations": self.density_iterations,
                "divergence_iterations": self.divergence_iterations,
                "predicted_density_error": self.density_residual}

    def get_state(self) -> dict[str, Any]:
        return {"density_pressure": self._density_pressure.copy(),
                "divergence_pressure": self._divergence_pressure.copy(),
                "ids": self._ids.copy()}

    def set_state(self, state: dict[str, Any]) -> None:
        self._density_pressure = np.array(state["density_pressure"], dtype=np.float64)
        self._divergence_pressure = np.array(state["divergence_pressure"], dtype=np.float64)
        self._ids = np.array(state.get("ids", np.zeros(0)), dtype=np.int64)

    def reset(self) -> None:
        self._density_pressure = np.zeros(0)
        self._divergence_pressure = np.zeros(0)
        self._ids = np.zeros(0, np.int64)
