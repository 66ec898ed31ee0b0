"""ParticleSystem: particles, forces and colliders as one phase-space ODE system."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.contact.colliders import Collider
from motes.forces.base import ConservativeForce, Force, ForceContext, UniformAcceleration
from motes.forces.constraints import ConstraintSolver
from motes.linalg import CGResult, ReusedFactorization
from motes.neighbors.grid import NeighborSearch
from motes.ode.tableau import ButcherTableau
from motes.particles.emit import Emitter
from motes.particles.fused import PointwisePlan, explicit_rk_step, pointwise_plan
from motes.particles.implicit import implicit_euler_step
from motes.particles.life import Life
from motes.particles.operators import Collisions, Operator, StepContext
from motes.state import Particles

__all__ = ["ParticleSystem"]

@dataclass(kw_only=True)
class ParticleSystem:
    """Witkin & Baraff's particle system: ``ẋ = v``, ``v̇ = f/m``.

    The state vector is the particles' block ``[x, v]`` (see :class:`Particles`);
    :meth:`derivative` clears the force accumulator, lets every force add into it and
    writes ``[v, f/m]``. Between-step operators (colliders, projections, life, emitters:
    :mod:`motes.particles.operators`) run after every step in one ordered list
    (:meth:`post_step`).

    Parameters
    ----------
    particles : Particles
    forces : sequence of Force
    colliders : sequence of Collider
    neighbors : NeighborSearch, optional
        Shared by every spatial force; its domain's periodic axes wrap positions after
        each step.
    emitters : sequence of Emitter
        Give birth to particles between steps (Reeves' generation).
    life : Life, optional
        Ages, kills and ramps particles between steps (needs the emitters' fields).
    projections : sequence of Operator
        Rules that reset state after each step, after the colliders (speed limits, the
        Vicsek heading rule, nozzles, drains).
    constraints : ConstraintSolver, optional
        Hard constraints (rods, wires, pins): their Lagrange-multiplier forces are added
        after the applied forces in every evaluation.
    operators : sequence of Operator, optional
        The between-step operators in the order they run, given explicitly. Without it
        they are made from the lists above, in Reeves' order: the life's contact sensor,
        the colliders (:class:`~motes.particles.operators.Collisions`), the projections,
        the life (the old age and die), the emitters (then the new are born).

    Notes
    -----
    Colliders decide resting contact from the speed that the system's uniform
    accelerations (:class:`motes.forces.base.UniformAcceleration`: gravity) add in one
    step (see :func:`motes.contact._kernels._respond`).
    """

    particles: Particles
    forces: Sequence[Force] = ()
    colliders: Sequence[Collider] = ()
    neighbors: NeighborSearch | None = None
    emitters: Sequence[Emitter] = ()
    life: Life | None = None
    projections: Sequence[Operator] = ()
    constraints: ConstraintSolver | None = None
    operators: Sequence[Operator] = ()

    def __post_init__(self) -> None:
        self.forces = list(self.forces)
        self.colliders = list(self.colliders)
        self.projections = list(self.projections)
        self.emitters = list(self.emitters)
        if self.operators and (self.colliders or self.projections or self.emitters
                               or self.life is not None):
            raise ValueError("give the operators as one ordered list or as colliders, "
                             "projections, life and emitters, not both")
        if not self.operators:
            life = [] if self.life is None else [self.life]
            sensor = [self.life.sensor()] if self.life is not None else []
            collisions = [Collisions(self.colliders)] if self.colliders else []
            self.operators = [*sensor, *collisions, *self.projections, *life, *self.emitters]
        self.operators = list(self.operators)
        for force in self.forces:
            if not isinstance(force, Force):
                raise TypeError(f"{force!r} has no accumulate(ctx, out) method")
        self.fused_plan: PointwisePlan | None = pointwise_plan(self.forces)

    def collider_contacts(self) -> list[int]:
        """Contacts each of :attr:`colliders` has resolved since the system was built."""
        counts = [0] * len(self.colliders)
        for operator in self.operators:
            if isinstance(operator, Collisions):
                for collider, made in zip(operator.colliders, operator.contacts, strict=True):
                    for k, mine in enumerate(self.colliders):
                        if mine is collider:
                            counts[k] += made
        return counts

    @property
    def dim(self) -> int:
        """Spatial dimension."""
        return self.particles.dim

    def state(self) -> NDArray[np.float64]:
        """Phase-space state ``[x, v]``, shape (2·n·d,); a view of the particles' block."""
        return self.particles.state()

    def set_state(self, y: NDArray[np.float64]) -> None:
        """Copy ``y`` into the particles' block."""
        self.particles.set_state(y)

    def context(self, t: float, y: NDArray[np.float64]) -> ForceContext:
        """A force context for state vector ``y`` at time ``t``."""
        n, d = self.particles.n, self.particles.dim
        size = n * d
        return ForceContext(
            t=t,
            position=y[:size].reshape(n, d),
            velocity=y[size : 2 * size].reshape(n, d),
            mass=self.particles.mass,
            particles=self.particles,
            search=self.neighbors,
        )

    def forces_at(self, t: float, y: NDArray[np.float64], out: NDArray[np.float64]) -> None:
        """Total force (N) on each particle at state ``y``, written into ``out`` (n, d)."""
        out.fill(0.0)
        ctx = self.context(t, y)
        for force in self.forces:
            force.accumulate(ctx, out)
        if self.constraints is not None:
            self.constraints.add_forces(ctx.position, ctx.velocity, ctx.mass, out)

    def derivative(self, t: float, y: NDArray[np.float64], out: NDArray[np.float64]) -> None:
        """Write ``[v, f/m]`` for state ``y`` into ``out``."""
        n, d = self.particles.n, self.particles.dim
        size = n * d
        out[:size] = y[size : 2 * size]
        accumulator = out[size : 2 * size].reshape(n, d)
        self.forces_at(t, y, accumulator)
        accumulator /= self.particles.mass[:, None]
        pinned = self.pinned
        if pinned is not None:
            accumulator[pinned] = 0.0
            out[:size].reshape(n, d)[pinned] = 0.0

    @property
    def pinned(self) -> NDArray[np.bool_] | None:
        """Particles held in place (the ``pinned`` field is non-zero), or None."""
        if "pinned" not in self.particles.field_names:
            return None
        return np.asarray(self.particles.field("pinned") > 0)

    def implicit_euler_step(self, t: float, y: NDArray[np.float64], dt: float,
                            out: NDArray[np.float64], tolerance: float,
                            guess: NDArray[np.float64] | None = None,
                            factor: ReusedFactorization | None = None) -> CGResult:
        """Baraff & Witkin's linearised backward Euler
        (:func:`motes.particles.implicit.implicit_euler_step`)."""
        return implicit_euler_step(self, t, y, dt, out, tolerance, guess, factor)

    def explicit_rk_step(self, tableau: ButcherTableau, t: float, y: NDArray[np.float64],
                         dt: float, out: NDArray[np.float64]) -> NDArray[np.float64] | None:
        """A whole explicit Runge–Kutta step in one fused kernel, if every force is
        pointwise (:func:`motes.particles.fused.explicit_rk_step`)."""
        return explicit_rk_step(self, tableau, t, y, dt, out)

    def post_step(self, t: float, dt: float) -> bool:
        """After a step: wrap periodic axes, then run every operator in order.

        Returns True if any operator changed the state (wrapping changes no physics, so it
        does not invalidate a stepper's cached derivative).
        """
        if self.neighbors is not None:
            self.neighbors.step()
            if self.neighbors.domain is not None:
                self.neighbors.domain.wrap(self.particles.position)
        uniform = sum(f.uniform_acceleration() for f in self.forces
                      if isinstance(f, UniformAcceleration))
        step = StepContext(t=t, dt=dt, search=self.neighbors, resting_speed=uniform * dt)
        changed = False
        for operator in self.operators:
            changed = operator.apply(self.particles, step) or changed
        return changed

    def operator_state(self) -> dict[str, Any]:
        """Every operator's memory and the neighbour search's, for checkpoints (particles
        are saved apart)."""
        # Keyed by position: a checkpoint stores dicts as groups (their arrays as datasets)
        # but lists as JSON.
        return {"operators": {str(k): op.get_state() for k, op in enumerate(self.operators)},
                "neighbors": {} if self.neighbors is None else self.neighbors.get_state()}

    def restore_operator_state(self, state: dict[str, Any]) -> None:
        """Restore :meth:`operator_state`."""
        saved = state.get("operators", {})
        if len(saved) != len(self.operators):
            raise ValueError(f"the checkpoint holds {len(saved)} operators, the system has "
                             f"{len(self.operators)}")
        for k, operator in enumerate(self.operators):
            operator.set_state(saved[str(k)])
        if self.neighbors is not None and state.get("neighbors"):
            self.neighbors.set_state(state["neighbors"])

    def kinetic_energy(self) -> float:
        """``Σ ½ m v²``, J."""
        v = self.particles.velocity
        return float(0.5 * np.sum(self.particles.mass * np.einsum("ij,ij->i", v, v)))

    def potential_energy(self, t: float = 0.0) -> float:
        """Sum of the conservative forces' energies, J."""
        ctx = self.context(t, self.state())
        return float(sum(f.energy(ctx) for f in self.forces if isinstance(f, ConservativeForce)))

    def virial(self, t: float = 0.0) -> float:
        """``W = Σ_pairs r_ij·f_ij`` of the forces that report one (pair forces), J."""
        ctx = self.context(t, self.state())
        return float(sum(f.virial(ctx) for f in self.forces if hasattr(f, "virial")))

    def energy_and_virial(self, t: float = 0.0) -> tuple[float, float]:
        """:meth:`potential_energy` and :meth:`virial` (the same sums, in the same order),
        each pair force evaluated once for both."""
        ctx = self.context(t, self.state())
        energy: float = 0
        virial: float = 0
        for force in self.forces:
            if hasattr(force, "energy_and_virial"):
                e, w = force.energy_and_virial(ctx)
            else:
                e = force.energy(ctx) if isinstance(force, ConservativeForce) else 0.0
                w = force.virial(ctx) if hasattr(force, "virial") else 0.0
            if isinstance(force, ConservativeForce):
                energy += e
            if hasattr(force, "virial"):
                virial += w
        return float(energy), float(virial)

    def momentum(self) -> NDArray[np.float64]:
        """Total linear momentum, shape (d,), kg·m/s."""
        return np.asarray(self.particles.mass @ self.particles.velocity)
