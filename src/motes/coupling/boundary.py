"""Solids seen by a fluid: their boundary samples handed to it before every fluid step."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from motes.geometry.samples import BoundarySamples
from motes.sph.fluid import SPHFluid
from motes.world.coupling import Coupling

__all__ = ["SolidBoundary"]


class SolidBoundary(Coupling):
    """Moves a fluid's boundary samples with the solids they stand for.

    Each solid's samples occupy runs of the fluid's boundary samples (one run per body,
    placed when the scene was built); at the start of every step
    (:meth:`publish`) the run is set to where the solid's :class:`BoundarySamples` are
    and how fast they move (:meth:`SPHFluid.move_boundary`), so the fluid is pushed and
    dragged by moving solids (Akinci et al. 2012; its density rate and wall friction use
    v_i − v_b).

    Parameters
    ----------
    fluid : SPHFluid
    solids : sequence of (callable, sequence of int)
        For each solid model, what gives its samples now (``model.boundary_samples``)
        and the index of each of its bodies' first sample among the fluid's.
    """

    name = "solid-boundary"

    def __init__(self, fluid: SPHFluid,
                 solids: Sequence[tuple[Callable[[], BoundarySamples], Sequence[int]]]) -> None:
        self.fluid = fluid
        self.solids = [(samples, [int(s) for s in starts]) for samples, starts in solids]

    def publish(self, t: float) -> None:
        for samples_of, starts in self.solids:
            samples = samples_of()
            if not samples.moving:
                continue
            # Bodies' samples are consecutive in body order: runs from the owner counts.
            ends = np.cumsum(np.bincount(samples.owner, minlength=len(starts)))
            begin = 0
            for start, end in zip(starts, ends, strict=True):
                self.fluid.move_boundary(start, samples.position[begin:end],
                                         samples.velocity[begin:end])
                begin = int(end)
