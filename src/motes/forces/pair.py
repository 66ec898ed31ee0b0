"""Spatial interaction forces: radial pair potentials over the shared neighbour search.

Each pair force asks ``ctx.neighbors(cutoff)`` for the lists shared by every spatial
force in the evaluation, gathers per particle (both partners compute the pair, with
opposite signs, so Newton's third law holds to round-off) and reports its potential
energy and virial ``W = Σ_pairs r_ij·f_ij`` for pressure.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.forces import _kernels
from motes.forces.base import ForceContext

__all__ = ["LennardJones", "RadialPairForce", "SoftRepulsion", "periodic_box", "three_columns"]


def periodic_box(ctx: ForceContext) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """Periodic flags and box lengths of ``ctx``'s search, padded to three axes."""
    periodic, box = np.zeros(3, dtype=np.bool_), np.ones(3)
    domain = ctx.search.domain if ctx.search is not None else None
    if domain is not None:
        periodic[: ctx.dim] = domain.periodic
        box[: ctx.dim] = domain.lengths
    return periodic, box


def three_columns(values: NDArray[np.float64]) -> NDArray[np.float64]:
    """``values`` (n, d) with three columns: itself in 3-D, a zero-padded copy in 2-D."""
    if values.shape[1] == 3:
        return values
    padded = np.zeros((values.shape[0], 3))
    padded[:, : values.shape[1]] = values
    return padded


def _three_d(ctx: ForceContext, out: NDArray[np.float64]) -> tuple[
        NDArray[np.float64], NDArray[np.float64]]:
    """Positions and a force buffer with three columns (views in 3-D, padded copies in 2-D)."""
    if ctx.dim == 3:
        return ctx.position, out
    return three_columns(ctx.position), np.zeros((ctx.n, 3))


class RadialPairForce:
    """Shared plumbing of the radial pair forces.

    How to add a pair force: subclass, give ``range`` (the cutoff passed to
    ``ctx.neighbors``) and ``_kernel(position, starts, indices, periodic, box, forces,
    energy, virial)`` calling a Numba kernel in ``_kernels`` that adds forces for (n, 3)
    positions and writes each particle's share of pair energy and virial.
    """

    @property
    def range(self) -> float:
        """Interaction cutoff, m."""
        raise NotImplementedError

    def _kernel(self, *arrays: NDArray[Any]) -> None:
        raise NotImplementedError

    def _evaluate(self, ctx: ForceContext, out: NDArray[np.float64]) -> tuple[float, float]:
        lists = ctx.neighbors(self.range)
        periodic, box = periodic_box(ctx)
        position, forces = _three_d(ctx, out)
        energy, virial = np.empty(ctx.n), np.empty(ctx.n)
        self._kernel(position, lists.starts, lists.indices, periodic, box, forces, energy,
                     virial)
        if forces is not out:
            out += forces[:, : ctx.dim]
        return float(energy.sum()), float(virial.sum())

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        """Add the pair forces into ``out`` (n, d)."""
        self._evaluate(ctx, out)

    def energy(self, ctx: ForceContext) -> float:
        """Total pair energy, J."""
        return self._evaluate(ctx, np.zeros((ctx.n, ctx.dim)))[0]

    def virial(self, ctx: ForceContext) -> float:
        """``W = Σ_pairs r_ij·f_ij``, J (pressure ``P = (N_f k T + W)/(d V)``)."""
        return self._evaluate(ctx, np.zeros((ctx.n, ctx.dim)))[1]

    def energy_and_virial(self, ctx: ForceContext) -> tuple[float, float]:
        """:meth:`energy` and :meth:`virial` from one pass over the pairs."""
        return self._evaluate(ctx, np.zeros((ctx.n, ctx.dim)))


@dataclass(frozen=True, kw_only=True)
class LennardJones(RadialPairForce):
    """The Lennard-Jones potential ``V(r) = 4ε[(σ/r)¹² − (σ/r)⁶]`` (the lecture's example).

    Parameters
    ----------
    epsilon : float
        Well depth ε, J (1 in reduced units).
    sigma : float
        Zero of the potential σ, m; the minimum −ε lies at r = 2^(1/6) σ.
    cutoff : float
        Interactions beyond ``r_c`` are dropped (LAMMPS ``lj/cut``).
    shift : bool
        Subtract ``V(r_c)`` so the energy is continuous at the cutoff (forces unchanged).
    """

    epsilon: float = 1.0
    sigma: float = 1.0
    cutoff: float = 2.5
    shift: bool = False

    def __post_init__(self) -> None:
        if not (self.epsilon > 0 and self.sigma > 0 and self.cutoff > 0):
            raise ValueError("Lennard-Jones epsilon, sigma and cutoff must be > 0")

    def potential(self, r: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pair energy at distances ``r`` (without the cutoff)."""
        sr6 = (self.sigma / np.asarray(r)) ** 6
        return np.asarray(4.0 * self.epsilon * (sr6 * sr6 - sr6))

    @property
    def energy_shift(self) -> float:
        """``V(r_c)`` when shifting, else 0."""
        return float(self.potential(np.array(self.cutoff))) if self.shift else 0.0

    @property
    def range(self) -> float:
        return float(self.cutoff)

    def _kernel(self, *arrays: NDArray[Any]) -> None:
        position, starts, indices, periodic, box, forces, energy, virial = arrays
        _kernels.lennard_jones(position, starts, indices, periodic, box,
                                    float(self.epsilon), float(self.sigma), float(self.cutoff),
                                    self.energy_shift, forces, energy, virial)


@dataclass(frozen=True, kw_only=True)
class SoftRepulsion(RadialPairForce):
    """A soft linear repulsion ``f = k (1 − r/R) r̂`` for r < R: crowds, grains, blobs.

    Parameters
    ----------
    stiffness : float
        ``k``, N: the force at full overlap.
    radius : float
        Interaction range ``R``, m (twice a particle radius for touching spheres).
    """

    stiffness: float
    radius: float

    def __post_init__(self) -> None:
        if not (self.stiffness > 0 and self.radius > 0):
            raise ValueError("soft repulsion stiffness and radius must be > 0")

    @property
    def range(self) -> float:
        return float(self.radius)

    def _kernel(self, *arrays: NDArray[Any]) -> None:
        position, starts, indices, periodic, box, forces, energy, virial = arrays
        _kernels.soft_repulsion(position, starts, indices, periodic, box,
                                     float(self.stiffness), float(self.radius), forces, energy,
                                     virial)
