"""Build ``model = "md"`` scenes: a lattice in a periodic box with LJ forces."""

from __future__ import annotations

import numpy as np

from motes.forces import LennardJones
from motes.md.lattice import lattice
from motes.md.observables import thermo
from motes.md.velocity import thermal_velocities
from motes.neighbors.grid import Domain, NeighborSearch
from motes.particles.system import ParticleSystem
from motes.scene.built import BuiltScene
from motes.scene.md.schema import MDScene
from motes.state import FieldSpec, Particles
from motes.world import World
from motes.world.simulation import Simulation

__all__ = ["build_md_scene"]


def build_md_scene(scene: MDScene) -> BuiltScene:
    """Atoms on ``scene.lattice`` at ``scene.temperature`` (velocities from ``scene.seed``)."""
    position, upper = lattice(scene.lattice.kind, scene.lattice.density, scene.lattice.cells)
    n, dim = position.shape
    rng = np.random.default_rng(scene.seed)
    mass = np.full(n, scene.mass)
    velocity = thermal_velocities(mass, dim, scene.temperature, rng)
    particles = Particles(dim, capacity=n, fields={
        "color": FieldSpec(shape=(3,), default=0.8),
        "radius": FieldSpec(default=0.5 * scene.potential.sigma)})
    particles.add(position, velocity, mass, color=np.array([0.35, 0.65, 0.95]))
    domain = Domain(lower=np.zeros(dim), upper=upper, periodic=[True] * dim)
    potential = scene.potential
    system = ParticleSystem(
        particles=particles,
        forces=[LennardJones(epsilon=potential.epsilon, sigma=potential.sigma,
                             cutoff=potential.cutoff, shift=potential.shift)],
        neighbors=NeighborSearch(domain=domain, skin=scene.skin, every=scene.neighbor_every,
                                 check=scene.neighbor_check),
    )
    simulation = Simulation(system=system, method=scene.method, dt=scene.dt,
                            fps=1.0 / (scene.thermo_every * scene.dt))

    def observables(world: World) -> dict[str, float | int]:
        line = thermo(system, world.t)
        search = system.neighbors
        assert search is not None
        return {"step": world.steps, "time": world.t, "temp": line.temp, "pe": line.pe,
                "ke": line.ke, "etotal": line.etotal, "press": line.press,
                "builds": search.builds, "dangerous": search.dangerous}

    bounds = np.zeros((2, 3))
    bounds[1, :dim] = upper
    return BuiltScene(world=simulation, bounds=bounds, spheres=np.zeros((0, 4)),
                      segments=np.zeros((0, 2, 3)), frames=scene.steps // scene.thermo_every,
                      checkpoint_every=scene.checkpoint_every, observables=observables,
                      conserved="etotal")
