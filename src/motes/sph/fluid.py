"""A weakly compressible SPH fluid with Akinci boundary particles, as a motes force.

Becker & Teschner, "Weakly compressible SPH for free surface flows", SCA 2007: the Tait
equation ``p = B ((ρ/ρ0)^γ − 1)``, γ = 7, ``B = ρ0 c_s² / γ``; densities clamped at ρ0 (no
tension at the free surface, as SPlisHSPlasH does). Boundaries are static samples with
Akinci et al. 2012 volumes. The fluid is evaluated as one force on the system's particles
(all of them fluid), so any integrator and any other motes force combine with it;
``symplectic_euler`` with a step below ``0.4 h / c_s`` is the usual choice.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.forces.base import ForceContext
from motes.forces.pair import three_columns
from motes.neighbors.grid import NeighborSearch
from motes.sph import _kernels
from motes.sph.kernels import KERNELS

__all__ = ["WCSPHFluid", "wall_samples"]


def wall_samples(lower: ArrayLike, upper: ArrayLike, spacing: float, layers: int = 2,
                 open_top: bool = True) -> NDArray[np.float64]:
    """Boundary particles on the walls of a box container (inside at ``lower``–``upper``).

    ``layers`` rows of samples ``spacing`` apart just outside the walls (the top left open
    when ``open_top``; the last axis is "up").
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    dim = lower.shape[0]
    pad = layers * spacing
    axes = [np.arange(lower[k] - pad + 0.5 * spacing, upper[k] + pad, spacing)
            for k in range(dim)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dim)
    inside = np.all((grid > lower) & (grid < upper), axis=1)
    above = grid[:, -1] > upper[-1] if open_top else np.zeros(len(grid), bool)
    return np.asarray(grid[~inside & ~above])


@dataclass(kw_only=True)
class WCSPHFluid:
    """Weakly compressible SPH (Tait equation) on every particle of a system.

    Parameters
    ----------
    spacing : float
        Particle spacing (diameter) of the fluid sampling, m; the kernel support is
        ``h = 2 × spacing`` (cubic spline, as SPlisHSPlasH).
    rest_density : float
        ρ0, kg/m^d.
    sound_speed : float
        c_s, m/s: about 10 × the fastest flow speed keeps density errors near 1 %.
    viscosity : float
        Kinematic artificial viscosity ν, m²/s.
    boundary : array_like, shape (m, d)
        Static boundary samples (see :func:`wall_samples`).
    dim : int
        Spatial dimension of the fluid (2 or 3).
    """

    spacing: float
    dim: int = 3
    rest_density: float = 1000.0
    sound_speed: float = 20.0
    viscosity: float = 1e-3
    boundary: ArrayLike = field(default_factory=lambda: np.zeros((0, 3)))
    exponent: float = 7.0
    density: NDArray[np.float64] = field(init=False, repr=False,
                                         default_factory=lambda: np.zeros(0))
    pressure: NDArray[np.float64] = field(init=False, repr=False,
                                          default_factory=lambda: np.zeros(0))
    _boundary: NDArray[np.float64] = field(init=False, repr=False)
    _volumes: NDArray[np.float64] = field(init=False, repr=False)
    _search: NeighborSearch = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (self.spacing > 0 and self.rest_density > 0 and self.sound_speed > 0):
            raise ValueError("spacing, rest_density and sound_speed must be > 0")
        if self.dim not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, got {self.dim}")
        self._boundary = three_columns(np.asarray(self.boundary, dtype=np.float64).reshape(
            -1, np.asarray(self.boundary).shape[-1] if np.size(self.boundary) else 3))
        self._search = NeighborSearch(skin=0.0)
        self._volumes = np.zeros(len(self._boundary))
        if len(self._boundary):
            # V_b = 1 / Σ_k W_bk (Akinci et al. 2012) is the "density" of the boundary
            # samples alone, each of unit mass.
            count = len(self._boundary)
            lists = NeighborSearch().build(self._boundary[:, : self.dim], self.support)
            number_density = np.empty(count)
            _kernels.densities(self._boundary, np.ones(count), np.zeros(0), count,
                               lists.starts, lists.indices, self.support,
                               self._sigma(self.dim), self.rest_density, number_density)
            self._volumes = 1.0 / number_density

    @property
    def support(self) -> float:
        """Kernel support h, m."""
        return 2.0 * self.spacing

    def _sigma(self, dim: int) -> float:
        return KERNELS["cubic"].normalisation[dim] / self.support**dim

    @property
    def stiffness(self) -> float:
        """Tait's B = ρ0 c_s² / γ, Pa."""
        return self.rest_density * self.sound_speed**2 / self.exponent

    def evaluate(self, ctx: ForceContext) -> NDArray[np.float64]:
        """Accelerations (n, 3) at ``ctx``; leaves ``density`` and ``pressure`` per particle."""
        n, dim = ctx.n, ctx.dim
        position = np.concatenate([three_columns(ctx.position), self._boundary])
        velocity = three_columns(ctx.velocity)
        lists = self._search.build(position[:, :dim], self.support)
        h, sigma = self.support, self._sigma(dim)
        self.density = np.empty(n)
        _kernels.densities(position, ctx.mass, self._volumes, n, lists.starts, lists.indices,
                           h, sigma, self.rest_density, self.density)
        ratio = np.maximum(self.density / self.rest_density, 1.0)
        self.pressure = self.stiffness * (ratio**self.exponent - 1.0)
        acceleration = np.empty((n, 3))
        _kernels.accelerations(position, velocity, ctx.mass, self.density, self.pressure,
                               self._volumes, n, lists.starts, lists.indices, h, sigma,
                               self.rest_density, self.viscosity, dim, acceleration)
        return acceleration

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        """Add ``m a`` of pressure and viscosity into ``out`` (n, d), newtons."""
        if ctx.n == 0:
            return
        out += ctx.mass[:, None] * self.evaluate(ctx)[:, : ctx.dim]

    def stable_step(self) -> float:
        """The acoustic CFL limit ``0.4 h / c_s``, s."""
        return 0.4 * self.support / self.sound_speed

    def state_summary(self) -> dict[str, Any]:
        """Mean and max relative density error of the last evaluation (compression only)."""
        error = np.maximum(self.density / self.rest_density - 1.0, 0.0)
        return {"mean_density_error": float(error.mean()) if error.size else 0.0,
                "max_density_error": float(error.max()) if error.size else 0.0}
