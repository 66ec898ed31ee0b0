"""Prescribed (kinematic) motion of boundaries: the projection that moves an obstacle's
samples along keyframes (:class:`motes.keyframes.Keyframes`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from motes.keyframes import Keyframes

if TYPE_CHECKING:
    from motes.neighbors.grid import NeighborSearch
    from motes.sph.fluid import SPHFluid
    from motes.state import Particles

__all__ = ["MovingBoundary"]


@dataclass(kw_only=True, eq=False)
class MovingBoundary:
    """Moves boundary samples ``start … start + k − 1`` of a fluid along a path: a kinematic
    obstacle (a :class:`motes.projections.Projection`, run between steps).

    At every call, and when a checkpoint is restored, the samples are put at
    ``rest + path.at(t)`` with the path's velocity (:meth:`SPHFluid.move_boundary`),
    so the next step's fluid is pushed and dragged by them.

    Parameters
    ----------
    fluid : SPHFluid
    start : int
        Index of the obstacle's first boundary sample.
    rest : array_like, shape (k, d)
        Where the samples are at offset zero, m.
    path : Keyframes
        The samples' offset from ``rest`` over time, m.
    """

    fluid: SPHFluid
    start: int
    rest: NDArray[np.float64]
    path: Keyframes
    _time: float = field(init=False, default=0.0)

    def __post_init__(self) -> None:
        self.rest = np.asarray(self.rest, dtype=np.float64).reshape(-1, self.fluid.dim)
        if self.path.dim != self.fluid.dim:
            raise ValueError(f"a {self.fluid.dim}-D obstacle needs a {self.fluid.dim}-D path")
        self._move(0.0)

    def positions(self, t: float) -> NDArray[np.float64]:
        """The samples at time t, shape (k, d), m."""
        return np.asarray(self.rest + self.path.at(t))

    def _move(self, t: float) -> None:
        self.fluid.move_boundary(self.start, self.positions(t), self.path.velocity(t))

    def apply(self, particles: Particles, t: float, search: NeighborSearch | None) -> bool:
        self._time = t
        self._move(t)
        return False  # the particles are untouched

    def get_state(self) -> dict[str, Any]:
        return {"time": self._time}

    def set_state(self, state: dict[str, Any]) -> None:
        self._time = float(state["time"])
        self._move(self._time)
