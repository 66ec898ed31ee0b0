"""The model contract: one physical thing with its own state and its own step.

How to add a model
------------------
Subclass :class:`Model` and give it a ``name`` (its group ``models/<name>/`` in
``run.h5``). Implement

* :meth:`Model.step` — advance by exactly ``dt`` from ``t``: what a coupled world calls,
  in lockstep with the other models, between its couplings' phases;
* :meth:`Model.state_dict` / :meth:`Model.load_state_dict` — everything the model needs to
  continue bit for bit (arrays, counters, generator states; nested dicts of arrays and
  JSON-able scalars), at a frame boundary.

Override what applies: :meth:`Model.advance` when the model runs alone faster or
differently than step after step (an adaptive ODE driver), :meth:`Model.stable_dt` when
the model limits the step (a CFL rule), :meth:`Model.frame_arrays` for what a frame
stores and draws (:meth:`Model.frame_groups` for several groups), :meth:`Model.diagnostics`
for columns of ``diagnostics.csv``, and the books (:meth:`Model.mass`,
:meth:`Model.momentum`, :meth:`Model.kinetic_energy`, :meth:`Model.potential_energy`) so
conservation checks can be written once for every model. A model never imports another
model: what two models exchange goes through a :class:`motes.world.Coupling` and a plain
record (:class:`motes.geometry.BoundarySamples`).
Then build it from a scene (:mod:`motes.scene`) and add the scene to the built-in ones:
the parametrised scene tests (a few frames, resume bit for bit) pick it up.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["Model"]


class Model(ABC):
    """Base of every model of a :class:`motes.world.World`.

    Attributes
    ----------
    name : str
        Unique within a world; the run file's ``models/<name>/`` group.
    dim : int
        Spatial dimension, 2 or 3.
    steps : int
        Steps taken so far.
    """

    name: str
    dim: int
    steps: int = 0

    @abstractmethod
    def step(self, t: float, dt: float) -> None:
        """Advance the model by exactly ``dt`` (s) from time ``t`` (s)."""

    def advance(self, t: float, t_end: float) -> None:
        """Advance from ``t`` to exactly ``t_end`` on the model's own step policy.

        What an uncoupled world calls, once a frame. The default takes steps of
        :meth:`stable_dt` (the whole interval when the model sets no limit), the last one
        shortened to land on ``t_end``.
        """
        while t < t_end and not math.isclose(t, t_end, rel_tol=1e-12, abs_tol=1e-12):
            dt = min(self.stable_dt(), t_end - t)
            self.step(t, dt)
            t += dt

    def stable_dt(self) -> float:
        """The largest step the model takes stably now, s (inf: no limit)."""
        return math.inf

    @abstractmethod
    def state_dict(self) -> dict[str, Any]:
        """Everything needed to continue bit for bit (at a frame boundary)."""

    @abstractmethod
    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore :meth:`state_dict`."""

    def count(self) -> int:
        """Particles or samples the model has now."""
        return 0

    def frame_arrays(self) -> dict[str, NDArray[Any]]:
        """Per-frame arrays for ``run.h5`` (``position`` (k, d) first, then fields)."""
        return {}

    def frame_groups(self) -> dict[str, dict[str, NDArray[Any]]]:
        """The run file's groups for this model per frame, by name: one,
        ``models/<name>/``, holding :meth:`frame_arrays` (a model of several named things,
        such as rigid bodies, gives one group each)."""
        arrays = self.frame_arrays()
        return {self.name: arrays} if arrays else {}

    def diagnostics(self, t: float) -> dict[str, float | int]:
        """Columns of ``diagnostics.csv`` at time ``t``."""
        return {}

    def mass(self) -> float:
        """Total mass, kg (kg/m in 2-D)."""
        return 0.0

    def momentum(self) -> NDArray[np.float64]:
        """Total linear momentum, shape (d,), kg·m/s."""
        return np.zeros(self.dim)

    def kinetic_energy(self) -> float:
        """Kinetic energy, J."""
        return 0.0

    def potential_energy(self, t: float = 0.0) -> float:
        """Potential energy of the model's conservative forces, J."""
        return 0.0
