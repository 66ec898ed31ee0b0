"""The contract of an SPH pressure solver (:class:`PressureSolver`), and the boundary
reactions every solver reports.

How to add a pressure solver
----------------------------
Subclass :class:`PressureSolver`, set ``name``, and implement :meth:`~PressureSolver.
density_solve`: given the fluid's :class:`~motes.sph.neighbourhood.Neighbourhood` (neighbour
lists, densities and kernel gradients at the step's start positions) and the velocities
after the non-pressure forces, change the velocities in place so that moving by them keeps
the density at ρ0. Override :meth:`~PressureSolver.divergence_solve` if the solver also
corrects the velocity field at the start of the step, :meth:`~PressureSolver.max_step`
if it limits the step (an acoustic CFL), and :meth:`get_state` / :meth:`set_state` for
what it carries between steps (a warm start: key it by the neighbourhood's particle ids,
which survive births and deaths). Then add it to :data:`motes.sph.pressure.PRESSURE_SOLVERS`;
the generic tests in ``tests/sph`` run every registered solver on the hydrostatic column.

All arrays are (n, 3), z = 0 in 2-D.
"""
from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.sph import _kernels

if TYPE_CHECKING:
    from motes.sph.neighbourhood import Neighbourhood

__all__ = ["PressureSolver", "sample_forces"]


class PressureSolver(ABC):
    """Makes the velocity field of an SPH fluid incompressible."""

    name: ClassVar[str]

    def divergence_solve(  # noqa: B027 - an optional stage, none by default
            self, hood: Neighbourhood, velocity: NDArray[np.float64], dt: float) -> None:
        """Correct ``velocity`` at the start of the step (before non-pressure forces)."""

    @abstractmethod
    def density_solve(self, hood: Neighbourhood, velocity: NDArray[np.float64],
                      dt: float) -> None:
        """Correct the predicted ``velocity`` so that ``x + dt v`` has density ρ0."""

    def max_step(self, spacing: float) -> float:
        """A step limit of the solver's own for a fluid of this spacing, s (none by default)."""
        return math.inf

    def summary(self) -> dict[str, Any]:
        """Numbers worth logging about the last step (iterations, residuals)."""
        return {}

    def boundary_forces(self, hood: Neighbourhood) -> NDArray[np.float64]:
        """The pressure force the fluid put on each boundary sample in the last step,
        (m, 3), N: minus what the samples' pressure did to the fluid, pair by pair."""
        raise NotImplementedError(f"{self.name} does not report forces on boundaries")

    def get_state(self) -> dict[str, Any]:
        """What the solver carries between steps, for checkpoints."""
        return {}

    def set_state(self, state: dict[str, Any]) -> None:  # noqa: B027 - nothing by default
        """Restore :meth:`get_state`."""

    def reset(self) -> None:  # noqa: B027 - nothing by default
        """Forget per-particle memory."""


def sample_forces(hood: Neighbourhood, coefficient: NDArray[np.float64]
                   ) -> NDArray[np.float64]:
    """Sum the per-pair reactions ``m_i c_i V_b ∇W_ib`` onto the samples, (m, 3)."""
    pairs = np.empty((hood.indices.shape[0], 3))
    _kernels.boundary_pair_forces(hood.mass, np.ascontiguousarray(coefficient),
                                  hood.boundary_volume, hood.n, hood.starts, hood.indices,
                                  hood.gradients, pairs)
    return hood.onto_samples(pairs)
