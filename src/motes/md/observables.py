"""Thermodynamic observables in LAMMPS' conventions for LJ reduced units, and g(r)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motes.md.velocity import degrees_of_freedom, temperature
from motes.neighbors.grid import Domain, NeighborSearch
from motes.particles.system import ParticleSystem

__all__ = ["Thermo", "radial_distribution", "thermo"]


@dataclass(frozen=True)
class Thermo:
    """One thermo line: ``temp``, energies per atom (``thermo_modify norm yes``), ``press``."""

    temp: float
    pe: float
    ke: float
    etotal: float
    press: float


def thermo(system: ParticleSystem, t: float = 0.0) -> Thermo:
    """Temperature, per-atom potential/kinetic/total energy and virial pressure.

    ``P = (N_f T + W) / (d V)`` with ``N_f = dN − d`` and ``W = Σ_pairs r·f``, as LAMMPS'
    ``compute pressure`` with its default temperature compute.
    """
    particles = system.particles
    n, dim = particles.n, particles.dim
    if system.neighbors is None or system.neighbors.domain is None:
        raise ValueError("thermo needs a system with a periodic domain (for the volume)")
    temp = temperature(particles.velocity, particles.mass)
    energy, virial = system.energy_and_virial(t)
    pe = energy / n
    ke = system.kinetic_energy() / n
    volume = system.neighbors.domain.volume
    press = (degrees_of_freedom(n, dim) * temp + virial) / (dim * volume)
    return Thermo(temp=temp, pe=pe, ke=ke, etotal=pe + ke, press=press)


def radial_distribution(position: NDArray[np.float64], domain: Domain, r_max: float,
                        bins: int = 100) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """g(r) of a periodic system: bin centres and values, normalised by the ideal gas."""
    n, dim = position.shape
    lists = NeighborSearch(domain=domain).build(position, r_max)
    owner = np.repeat(np.arange(n), np.diff(lists.starts))
    r = np.linalg.norm(domain.displacement(position[owner], position[lists.indices]), axis=1)
    counts, edges = np.histogram(r, bins=bins, range=(0.0, r_max))
    shell = (np.pi * (edges[1:] ** 2 - edges[:-1] ** 2) if dim == 2
             else 4.0 / 3.0 * np.pi * (edges[1:] ** 3 - edges[:-1] ** 3))
    density = n / domain.volume
    return 0.5 * (edges[1:] + edges[:-1]), counts / (n * density * shell)
