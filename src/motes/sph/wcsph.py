"""Weakly compressible SPH (Becker & Teschner 2007): pressure from a state equation."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.sph import _kernels
from motes.sph.solver import (
    PressureSolver,
    hydrostatic_boundary,
    hydrostatic_density,
    sample_forces,
)

if TYPE_CHECKING:
    from motes.sph.neighbourhood import Neighbourhood

__all__ = ["WCSPH"]


@dataclass(kw_only=True)
class WCSPH(PressureSolver):
    """Weakly compressible SPH: pressure from the Tait equation (Becker & Teschner 2007).

    ``p = B ((ρ/ρ0)^γ − 1)``, ``B = ρ0 c_s² / γ``, γ = 7, with densities clamped at ρ0
    (no tension at the free surface, as SPlisHSPlasH); the symmetric pressure
    acceleration with mirrored boundary pressure (Akinci et al. 2012) is added as
    ``v += Δt a_p`` — with the stepper's ``x += Δt v`` after it, symplectic Euler. Samples
    that take the hydrostatic part also take the density it implies
    (:func:`~motes.sph.solver.hydrostatic_density`), so that water compressed by its depth
    reads its density beside a wall too.

    Parameters
    ----------
    sound_speed : float
        c_s, m/s: ten times the fastest flow keeps density errors near 1 % (the error is
        about (v/c_s)²).
    exponent : float
        γ.
    courant : float
        λ of the acoustic step limit ``Δt ≤ λ · spacing / c_s``.
    """

    name: ClassVar[str] = "wcsph"
    sound_speed: float = 20.0
    exponent: float = 7.0
    courant: float = 0.4
    pressure: NDArray[np.float64] = field(init=False, repr=False,
                                          default_factory=lambda: np.zeros(0))
    _hydrostatic_forces: NDArray[np.float64] | None = field(init=False, repr=False,
                                                            default=None)
    _density: NDArray[np.float64] = field(init=False, repr=False,
                                          default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        if not (self.sound_speed > 0 and self.exponent > 0 and self.courant > 0):
            raise ValueError("sound_speed, exponent and courant must be > 0")

    def stiffness(self, rest_density: float) -> float:
        """Tait's B = ρ0 c_s² / γ, Pa."""
        return rest_density * self.sound_speed**2 / self.exponent

    def density_solve(self, hood: Neighbourhood, velocity: NDArray[np.float64],
                      dt: float) -> None:
        if self.pressure.shape != hood.density.shape:
            self.pressure = np.empty_like(hood.density)
        stiffness = self.stiffness(hood.rest_density)
        _kernels.tait_pressure(hood.density, hood.rest_density, stiffness, self.exponent,
                               self.pressure)
        self._density = hydrostatic_density(hood, self.pressure, stiffness, self.exponent)
        if self._density is not hood.density:
            _kernels.tait_pressure(self._density, hood.rest_density, stiffness, self.exponent,
                                   self.pressure)
        acceleration = np.empty((hood.n, 3))
        _kernels.pressure_accelerations(hood.mass, self._density, self.pressure,
                                        hood.boundary_volume, hood.n, hood.starts,
                                        hood.indices, hood.gradients, hood.rest_density,
                                        acceleration)
        hydrostatic = hydrostatic_boundary(hood, self.pressure / hood.rest_density)
        self._hydrostatic_forces = None
        if hydrostatic is not None:
            acceleration += hydrostatic[0]
            self._hydrostatic_forces = hydrostatic[1]
        velocity += dt * acceleration

    def max_step(self, spacing: float) -> float:
        return self.courant * spacing / self.sound_speed

    def boundary_forces(self, hood: Neighbourhood) -> NDArray[np.float64]:
        # a_i from sample b is −ρ0 V_b (p_i/ρ_i² + p_i/ρ0²) ∇W_ib (mirrored pressure).
        rest = hood.rest_density
        coefficient = rest * (self.pressure / self._density**2 + self.pressure / rest**2)
        forces = sample_forces(hood, coefficient)
        if self._hydrostatic_forces is not None:
            forces += self._hydrostatic_forces
        return forces
