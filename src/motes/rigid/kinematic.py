"""Kinematic obstacles: solids carried along keyframed paths, seen by a fluid through
their boundary samples."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.geometry.keyframes import Keyframes
from motes.geometry.samples import BoundarySamples
from motes.world.model import Model

__all__ = ["KinematicObstacles"]


class KinematicObstacles(Model):
    """Rigid obstacles whose translation over time is prescribed (not dynamic).

    Each body is a set of surface samples at rest and a path (:class:`Keyframes`) of its
    offset; at time t its samples are ``rest + path.at(t)`` and move at
    ``path.velocity(t)``. A coupling hands them to a fluid (:class:`BoundarySamples`),
    which is pushed and dragged by them.

    Parameters
    ----------
    rest : sequence of array_like, shape (k_b, d)
        Each body's samples at offset zero, m.
    volume : sequence of array_like, shape (k_b,)
        Their Akinci volumes Ψ, m³ (m² in 2-D).
    paths : sequence of Keyframes
        Each body's offset over time, m.
    spacing : float
        Sample spacing, m (drawn at half of it).
    name : str
    """

    def __init__(self, rest: Sequence[NDArray[np.float64]],
                 volume: Sequence[NDArray[np.float64]], paths: Sequence[Keyframes], *,
                 spacing: float, name: str = "obstacles") -> None:
        if not len(rest) == len(volume) == len(paths) > 0:
            raise ValueError("kinematic obstacles need as many rest sample sets, volume "
                             "sets and paths, at least one")
        self.name, self.spacing = name, spacing
        self.rest = [np.asarray(r, dtype=np.float64) for r in rest]
        self.dim = self.rest[0].shape[1]
        for path in paths:
            if path.dim != self.dim:
                raise ValueError(f"a {self.dim}-D obstacle needs a {self.dim}-D path")
        self.volume = np.concatenate([np.asarray(v, dtype=np.float64) for v in volume])
        self.paths = list(paths)
        self.owner = np.concatenate([np.full(len(r), k) for k, r in enumerate(self.rest)])
        self.t = 0.0

    def positions(self, body: int, t: float) -> NDArray[np.float64]:
        """Samples of body ``body`` at time t, shape (k_b, d), m."""
        return np.asarray(self.rest[body] + self.paths[body].at(t))

    def step(self, t: float, dt: float) -> None:
        self.t = t + dt
        self.steps += 1

    def boundary_samples(self) -> BoundarySamples:
        """Every body's samples now, in body order."""
        position = np.concatenate([self.positions(k, self.t) for k in range(len(self.rest))])
        velocity = np.concatenate([np.broadcast_to(path.velocity(self.t), r.shape)
                                   for r, path in zip(self.rest, self.paths, strict=True)])
        return BoundarySamples(position=position, velocity=velocity, volume=self.volume,
                               owner=self.owner)

    def state_dict(self) -> dict[str, Any]:
        return {"time": self.t, "steps": self.steps}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.t, self.steps = float(state["time"]), int(state.get("steps", 0))

    def count(self) -> int:
        return len(self.owner)

    def frame_arrays(self) -> dict[str, NDArray[Any]]:
        position = self.boundary_samples().position
        return {"position": position,
                "color": np.tile([0.62, 0.64, 0.68], (len(position), 1)),
                "radius": np.full(len(position), 0.5 * self.spacing),
                "obstacle": self.owner.copy()}
