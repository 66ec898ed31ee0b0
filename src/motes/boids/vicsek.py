"""The Vicsek model: self-driven particles that align with their neighbours, with noise.

Vicsek, Czirók, Ben-Jacob, Cohen & Shochet, "Novel Type of Phase Transition in a System of
Self-Driven Particles", PRL 75, 1226 (1995). Every step each particle takes the mean
heading of the particles within radius r (itself included) plus a uniform perturbation in
[−η/2, η/2], and moves at constant speed v. In motes the move is a step of
``symplectic_euler`` with no forces (``x ← x + v Δt``) and the heading update is this
projection, so ``x(t+Δt) = x(t) + v(θ(t)) Δt`` with θ(t) from the positions at t.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from motes.boids import _kernels
from motes.particles.operators import Operator, StepContext
from motes.state import Particles

__all__ = ["VicsekAlignment"]


@dataclass(kw_only=True)
class VicsekAlignment(Operator):
    """Vicsek's heading rule as a between-step operator (2-D).

    Parameters
    ----------
    radius : float
        Interaction radius r.
    speed : float
        Constant speed v.
    noise : float
        Noise amplitude η (2π: complete disorder): headings are perturbed by U(−η/2, η/2).
    seed : int
        The perturbations are a hash of (seed, particle id, step): the same run on any
        thread count and after a resume.
    """

    radius: float = 1.0
    speed: float = 0.03
    noise: float = 0.0
    seed: int = 0
    steps: int = field(default=0)

    def __post_init__(self) -> None:
        if not (self.radius > 0 and self.speed > 0):
            raise ValueError("Vicsek radius and speed must be > 0")
        if not 0 <= self.noise <= 4 * np.pi:
            raise ValueError(f"Vicsek noise must be in [0, 4π], got {self.noise}")

    def apply(self, particles: Particles, step: StepContext) -> bool:
        search = step.search
        if particles.dim != 2:
            raise ValueError("the Vicsek model is 2-D")
        if search is None:
            raise ValueError("the Vicsek model needs the system's NeighborSearch")
        position, velocity = particles.position, particles.velocity
        lists = search.query(position, self.radius)
        domain = search.domain
        periodic = (np.asarray(domain.periodic, dtype=np.bool_) if domain is not None
                    else np.zeros(2, dtype=np.bool_))
        box = domain.lengths if domain is not None else np.ones(2)
        headings = np.empty_like(velocity)
        self.steps += 1
        _kernels.vicsek_headings(position, velocity, particles.id, lists.starts, lists.indices,
                                 periodic, box, float(self.radius), float(self.speed),
                                 float(self.noise), int(self.seed) % (2**62), self.steps,
                                 headings)
        velocity[:] = headings
        return True

    def get_state(self) -> dict[str, Any]:
        """The step counter (it keys the noise)."""
        return {"steps": self.steps}

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore :meth:`get_state`."""
        self.steps = int(state["steps"])
