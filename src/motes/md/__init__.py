"""Molecular-dynamics helpers: lattices, thermal velocities, observables."""

from motes.md.lattice import lattice
from motes.md.observables import Thermo, radial_distribution, thermo
from motes.md.velocity import degrees_of_freedom, temperature, thermal_velocities

__all__ = ["Thermo", "degrees_of_freedom", "lattice", "radial_distribution", "temperature",
           "thermal_velocities", "thermo"]
