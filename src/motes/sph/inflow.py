"""Inflow (a nozzle) for SPH fluids: layers of lattice particles fed in at a set speed."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.particles.operators import Operator, StepContext
from motes.sph.fluid import SPHFluid
from motes.state import Particles

__all__ = ["Inflow"]


def _orthonormal(direction: NDArray[np.float64]) -> NDArray[np.float64]:
    """Unit vectors spanning the plane across ``direction``, shape (dim − 1, dim)."""
    dim = direction.shape[0]
    basis = np.linalg.svd(direction.reshape(1, dim))[2]
    return np.asarray(basis[1:])


@dataclass(kw_only=True, eq=False)
class Inflow(Operator):
    """A nozzle that feeds fluid particles in at ``speed`` along ``direction``.

    Between steps (a :class:`motes.particles.operators.Operator`), whenever the last layer
    has moved one spacing out of the nozzle, a new layer of lattice particles appears at
    the nozzle's mouth with the inflow velocity — a slot of ``width`` in 2-D, a disc of
    diameter ``width`` in 3-D — so the jet leaves as a continuous block of fluid at the
    rest spacing. Feeding runs from ``start`` to ``stop`` (s).

    Parameters
    ----------
    fluid : SPHFluid
        The fluid fed (its spacing, particle mass and solver memory).
    center : array_like, shape (dim,)
        Centre of the nozzle's mouth, m.
    direction : array_like, shape (dim,)
        Flow direction (normalised here).
    width : float
        Slot width (2-D) or disc diameter (3-D), m.
    speed : float
        Inflow speed, m/s.
    start, stop : float
        Feeding window, s.
    color : tuple of float
        Colour of the new particles.
    """

    fluid: SPHFluid
    center: NDArray[np.float64]
    direction: NDArray[np.float64]
    width: float
    speed: float
    start: float = 0.0
    stop: float = float("inf")
    color: tuple[float, float, float] = (0.25, 0.55, 0.95)
    emitted: int = field(init=False, default=0)
    _time: float = field(init=False, default=0.0)
    _travelled: float = field(init=False, default=0.0)

    def __post_init__(self) -> None:
        dim = self.fluid.dim
        self.center = np.asarray(self.center, dtype=np.float64).reshape(dim)
        direction = np.asarray(self.direction, dtype=np.float64).reshape(dim)
        if not np.linalg.norm(direction) > 0:
            raise ValueError("inflow direction must not be zero")
        self.direction = direction / np.linalg.norm(direction)
        if not (self.width >= self.fluid.spacing and self.speed > 0
                and self.stop > self.start):
            raise ValueError("inflow needs width ≥ spacing, speed > 0 and stop > start")
        self._layer = self._layer_offsets()
        # The first layer leaves the mouth as feeding starts.
        self._travelled = self.fluid.spacing

    def _layer_offsets(self) -> NDArray[np.float64]:
        """One layer's offsets from the centre, across the flow, shape (k, dim)."""
        spacing, half = self.fluid.spacing, 0.5 * self.width
        across = _orthonormal(self.direction)
        steps = np.arange(-half + 0.5 * spacing, half, spacing)
        grids = np.meshgrid(*([steps] * across.shape[0]), indexing="ij")
        coordinates = np.stack([g.ravel() for g in grids], axis=1)
        if across.shape[0] == 2:  # a disc in 3-D
            coordinates = coordinates[np.linalg.norm(coordinates, axis=1) <= half]
        return np.asarray(coordinates @ across)

    def apply(self, particles: Particles, step: StepContext) -> bool:
        t = step.t
        last, self._time = self._time, t
        begin, end = max(last, self.start), min(t, self.stop)
        if end <= begin:
            return False
        self._travelled += self.speed * (end - begin)
        spacing, layers = self.fluid.spacing, []
        while self._travelled >= spacing:
            self._travelled -= spacing
            # The layer born ``travelled`` ago has moved that far out of the mouth.
            layers.append(self.center + self._layer + self._travelled * self.direction)
        if not layers:
            return False
        born = np.concatenate(layers)
        count = len(born)
        colors = {"color": np.array(self.color)} if "color" in particles.field_names else {}
        particles.add(born, np.tile(self.speed * self.direction, (count, 1)),
                      self.fluid.particle_mass, **colors)
        self.emitted += count
        return True

    def get_state(self) -> dict[str, Any]:
        return {"time": self._time, "travelled": self._travelled, "emitted": self.emitted}

    def set_state(self, state: dict[str, Any]) -> None:
        self._time = float(state["time"])
        self._travelled = float(state["travelled"])
        self.emitted = int(state["emitted"])
