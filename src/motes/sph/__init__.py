"""Smoothed particle hydrodynamics: kernels, boundaries, the fluid, pressure solvers, stepping.

Build a :class:`SPHFluid` (spacing, rest density, boundary samples from
:mod:`motes.sph.boundary`), put the fluid particles (mass ``fluid.particle_mass``) in a
:class:`motes.particles.system.ParticleSystem` with the external forces, and step it by an
:class:`SPHStepper` with a pressure solver from :data:`PRESSURE_SOLVERS`, as a
:class:`FluidModel` in a world.
"""

from motes.sph.boundary import container_samples, fluid_block
from motes.sph.fluid import SPHFluid
from motes.sph.kernels import KERNELS, Kernel
from motes.sph.model import FluidModel
from motes.sph.neighbourhood import Neighbourhood
from motes.sph.pressure import DFSPH, PRESSURE_SOLVERS, WCSPH, PressureSolver
from motes.sph.stepper import SPHStepper

__all__ = ["DFSPH", "KERNELS", "PRESSURE_SOLVERS", "WCSPH", "FluidModel", "Kernel", "Neighbourhood",
           "PressureSolver",
           "SPHFluid", "SPHStepper", "container_samples", "fluid_block"]
