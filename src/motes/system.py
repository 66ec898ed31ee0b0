"""ParticleSystem: particles, forces and colliders as one phase-space ODE system."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motes.collide import Collider
from motes.forces.base import ConservativeForce, Force, ForceContext
from motes.forces.fields import Gravity
from motes.state import Particles

__all__ = ["ParticleSystem"]


@dataclass(kw_only=True)
class ParticleSystem:
    """Witkin & Baraff's particle system: ``ẋ = v``, ``v̇ = f/m``.

    The state vector is the particles' block ``[x, v]`` (see :class:`Particles`);
    :meth:`derivative` clears the force accumulator, lets every force add into it and
    writes ``[v, f/m]``. Colliders run between steps (:meth:`post_step`).

    Parameters
    ----------
    particles : Particles
    forces : sequence of Force
    colliders : sequence of Collider

    Notes
    -----
    Colliders decide resting contact from the speed that the system's :class:`Gravity`
    forces add in one step (see :func:`motes._collide_kernels._respond`).
    """

    particles: Particles
    forces: Sequence[Force] = ()
    colliders: Sequence[Collider] = ()

    def __post_init__(self) -> None:
        self.forces = list(self.forces)
        self.colliders = list(self.colliders)
        for force in self.forces:
            if not isinstance(force, Force):
                raise TypeError(f"{force!r} has no accumulate(ctx, out) method")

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
        )

    def forces_at(self, t: float, y: NDArray[np.float64], out: NDArray[np.float64]) -> None:
        """Total force (N) on each particle at state ``y``, written into ``out`` (n, d)."""
        out.fill(0.0)
        ctx = self.context(t, y)
        for force in self.forces:
            force.accumulate(ctx, out)

    def derivative(self, t: float, y: NDArray[np.float64], out: NDArray[np.float64]) -> None:
        """Write ``[v, f/m]`` for state ``y`` into ``out``."""
        n, d = self.particles.n, self.particles.dim
        size = n * d
        out[:size] = y[size : 2 * size]
        accumulator = out[size : 2 * size].reshape(n, d)
        self.forces_at(t, y, accumulator)
        accumulator /= self.particles.mass[:, None]

    def post_step(self, t: float, dt: float) -> bool:
        """Resolve collisions after a step; return True if any particle was touched."""
        if not self.colliders:
            return False
        gravity = sum(
            float(np.linalg.norm(f.acceleration)) for f in self.forces if isinstance(f, Gravity)
        )
        contacts = 0
        for collider in self.colliders:
            contacts += collider.apply(
                self.particles.position, self.particles.velocity, gravity * dt
            )
        return contacts > 0

    def kinetic_energy(self) -> float:
        """``Σ ½ m v²``, J."""
        v = self.particles.velocity
        return float(0.5 * np.sum(self.particles.mass * np.einsum("ij,ij->i", v, v)))

    def potential_energy(self, t: float = 0.0) -> float:
        """Sum of the conservative forces' energies, J."""
        ctx = self.context(t, self.state())
        return float(sum(f.energy(ctx) for f in self.forces if isinstance(f, ConservativeForce)))

    def momentum(self) -> NDArray[np.float64]:
        """Total linear momentum, shape (d,), kg·m/s."""
        return np.asarray(self.particles.mass @ self.particles.velocity)
