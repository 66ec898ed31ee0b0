"""The contract of an SPH pressure solver (:class:`PressureSolver`), the boundary
reactions every solver reports, and the boundary pressure's hydrostatic part they share.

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

from motes.sph import _boundary_kernels, _kernels

if TYPE_CHECKING:
    from motes.sph.neighbourhood import Neighbourhood

__all__ = ["FULL_NEIGHBOURHOOD", "PressureSolver", "hydrostatic_boundary", "hydrostatic_density",
           "sample_forces"]

FULL_NEIGHBOURHOOD: dict[int, int] = {2: 7, 3: 20}
"""Fewest neighbours (fluid and samples) of a particle inside the fluid, by dimension (a
whole support holds about 13 in 2-D and 33 in 3-D); fewer: spray or the free surface."""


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


def hydrostatic_boundary(hood: Neighbourhood, floor: NDArray[np.float64]
                         ) -> tuple[NDArray[np.float64], NDArray[np.float64] | None] | None:
    """The acceleration of the samples' hydrostatic pressure beyond the mirrored one, (n, 3),
    m/s², and with free bodies about the reaction on every sample, (m, 3), N; None when
    the neighbourhood has no gravity.

    A sample b seen from particle i carries ``p_b/ρ0 = p_i/ρ0 + g·(x_b − x_i)``, not 0 or
    above (Adami, Hu & Adams, "A generalized wall boundary condition for smoothed particle
    hydrodynamics", JCP 2012, eq. 27, taking i as the sample's one fluid neighbour): the
    pressure gradient along a wall is then whole for the particles beside it. The mirrored
    part ``p_i`` stays in each solver's own pressure term (in DFSPH, inside its solve); this
    part depends on the geometry only and is applied as a force before the solve. ``floor``
    (n,) is each particle's ``p_i/ρ0`` (DFSPH: the last step's, as its warm start), which
    keeps ``p_b ≥ 0`` for samples above the free surface. Only the samples that
    :attr:`~motes.sph.neighbourhood.Neighbourhood.hydrostatic` names take it, and only
    particles inside the fluid (:data:`FULL_NEIGHBOURHOOD`): spray and a surge's tip are
    not in hydrostatic balance (with them, a dam break's tip reached the floor's plane).
    """
    if hood.gravity is None:
        return None
    hydrostatic = hood.hydrostatic
    if hydrostatic is None:
        hydrostatic = np.ones(len(hood.boundary_volume), dtype=np.bool_)
    out = np.zeros((hood.n, 3))
    with_reactions = hood.free_bodies is not None
    pairs = np.empty((hood.indices.shape[0] if with_reactions else 1, 3))
    _boundary_kernels.hydrostatic_boundary_accelerations(
        hood.position, hood.mass, hood.boundary_volume, hydrostatic, hood.n, hood.starts,
        hood.indices, hood.gradients, hood.gravity, np.ascontiguousarray(floor),
        FULL_NEIGHBOURHOOD[hood.dim], out, pairs, with_reactions)
    return out, (hood.onto_samples(pairs) if with_reactions else None)


def hydrostatic_density(hood: Neighbourhood, pressure: NDArray[np.float64], stiffness: float,
                        exponent: float) -> NDArray[np.float64]:
    """The particles' densities (n,), kg/m³, with each sample's density following its
    hydrostatic pressure through Tait's equation (Adami, Hu & Adams 2012, eq. 28), for a
    weakly compressible solver whose samples take the hydrostatic part; ``hood.density``
    itself when they do not.

    The samples are frozen fluid at ρ0, but water at depth d is compressed by about
    ``g d / c_s²`` (0.5 % at the bottom of a pool with Becker & Teschner's c_s); beside a
    wall the samples dilute that, the water there reads less pressure than at the same
    depth inside, and a resting pool turns over (up beside the walls). ``pressure`` (n,),
    Pa, is the state equation's from ``hood.density``: one explicit pass, so no state
    carries over between steps.
    """
    if hood.gravity is None:
        return hood.density
    hydrostatic = hood.hydrostatic
    if hydrostatic is None:
        hydrostatic = np.ones(len(hood.boundary_volume), dtype=np.bool_)
    density = hood.density.copy()
    _boundary_kernels.hydrostatic_sample_densities(
        hood.position, hood.boundary_volume, hydrostatic, hood.n, hood.starts, hood.indices,
        hood.support, hood.sigma, hood.rest_density, hood.gravity, pressure, stiffness,
        exponent, FULL_NEIGHBOURHOOD[hood.dim], density)
    return density
