"""Build the flocking scenes: ``model = "vicsek"`` and ``model = "flock"``."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from motes.boids import Flock, Goal, VicsekAlignment
from motes.boids.observables import cluster_count, nearest_neighbor_distance, polarization
from motes.contact.colliders import Box, Plane, Sphere
from motes.neighbors.grid import Domain, NeighborSearch
from motes.particles.projections import SpatialSort, SpeedLimit
from motes.particles.system import ParticleSystem
from motes.scene.built import BuiltScene, box_edges
from motes.scene.flock.schema import (
    FlockScene,
    VicsekScene,
)
from motes.state import FieldSpec, Particles
from motes.world import World
from motes.world.simulation import Simulation

__all__ = ["build_flock_scene", "build_vicsek_scene"]


def _random_directions(rng: np.random.Generator, count: int, dim: int) -> NDArray[np.float64]:
    """Unit vectors uniform on the circle or sphere, shape (count, dim)."""
    if dim == 2:
        angle = rng.uniform(0.0, 2.0 * np.pi, count)
        return np.column_stack([np.cos(angle), np.sin(angle)])
    direction = rng.normal(size=(count, 3))
    return direction / np.linalg.norm(direction, axis=1, keepdims=True)


def _flock_row(world: World, radius: float, domain: Domain | None
               ) -> dict[str, float | int]:
    particles = world.primary.frame_arrays()
    position, velocity = particles["position"], particles["velocity"]
    return {"frame": world.frame, "step": world.steps, "time": world.t,
            "polarization": polarization(velocity),
            "nn_distance": nearest_neighbor_distance(position, domain),
            "clusters": cluster_count(position, radius, domain)}


def build_vicsek_scene(scene: VicsekScene) -> BuiltScene:
    """N particles at random positions and headings (from ``scene.seed``) in the box."""
    rng = np.random.default_rng(scene.seed)
    particles = Particles(2, capacity=scene.count, fields={
        "color": FieldSpec(shape=(3,), default=0.8),
        "radius": FieldSpec(default=scene.particle_radius)})
    position = rng.uniform(0.0, scene.box, (scene.count, 2))
    particles.add(position, scene.speed * _random_directions(rng, scene.count, 2), 1.0,
                  color=np.array([0.95, 0.75, 0.3]))
    domain = Domain(lower=[0.0, 0.0], upper=[scene.box] * 2, periodic=[True, True])
    system = ParticleSystem(
        particles=particles, neighbors=NeighborSearch(domain=domain),
        projections=[VicsekAlignment(radius=scene.radius, speed=scene.speed,
                                     noise=scene.noise, seed=scene.seed)])
    simulation = Simulation(system=system, method="symplectic_euler", dt=scene.dt,
                            fps=1.0 / (scene.output_every * scene.dt))
    bounds = np.array([[0.0, 0.0, 0.0], [scene.box, scene.box, 0.0]])
    return BuiltScene(world=simulation, bounds=bounds, spheres=np.zeros((0, 4)),
                      segments=box_edges(bounds), frames=scene.steps // scene.output_every,
                      checkpoint_every=scene.checkpoint_every,
                      observables=lambda sim: _flock_row(sim, scene.radius, domain))


def build_flock_scene(scene: FlockScene) -> BuiltScene:
    """Boids with random headings in the start box, steering by ``[flock]``."""
    dim, settings = scene.dim, scene.flock
    rng = np.random.default_rng(scene.seed)
    particles = Particles(dim, capacity=scene.count, fields={
        "color": FieldSpec(shape=(3,), default=0.8),
        "radius": FieldSpec(default=scene.boid_radius), "leader": FieldSpec(default=0.0)})
    position = rng.uniform(scene.lower, scene.upper, (scene.count, dim))
    velocity = scene.speed * _random_directions(rng, scene.count, dim)
    leader = (np.arange(scene.count) < scene.leaders).astype(np.float64)
    color = np.where(leader[:, None] > 0, scene.leader_color, scene.color)
    particles.add(position, velocity, 1.0, color=color, leader=leader)
    obstacles: list[Sphere | Plane | Box] = [o.build() for o in scene.obstacles]
    domain = None
    if scene.world is not None and scene.periodic:
        domain = Domain(lower=scene.world.lower, upper=scene.world.upper, periodic=[True] * dim)
    elif scene.world is not None:
        obstacles.append(Box(lower=scene.world.lower, upper=scene.world.upper, inside=True))
    # [flock] names Flock's parameters one for one; min_speed goes to the speed limit.
    steering = settings.model_dump(exclude={"min_speed", "migrate"})
    flock = Flock(**steering, obstacles=obstacles,
                  goals=[Goal(**g.model_dump()) for g in scene.goals],
                  migrate=settings.migrate or [1.0] + [0.0] * (dim - 1), seed=scene.seed)
    system = ParticleSystem(
        particles=particles, forces=[flock],
        neighbors=NeighborSearch(domain=domain, skin=scene.neighbor_skin),
        projections=[SpatialSort(every=20, cell=settings.radius),
                     SpeedLimit(minimum=settings.min_speed, maximum=settings.max_speed)])
    run = scene.simulation
    simulation = Simulation(system=system, method=run.method, dt=run.dt, rtol=run.rtol,
                            atol=run.atol, fps=run.fps)
    bounds = np.zeros((2, 3))
    if scene.world is not None:
        bounds[0, :dim], bounds[1, :dim] = scene.world.lower, scene.world.upper
    else:
        bounds[0, :dim], bounds[1, :dim] = scene.lower, scene.upper
    spheres = np.array([row for s in scene.obstacles for row in s.spheres(dim)],
                       dtype=np.float64).reshape(-1, 4)
    segments = [np.zeros((0, 2, 3)), *(shape.segments(dim) for shape in scene.obstacles)]
    return BuiltScene(world=simulation, bounds=bounds, spheres=spheres,
                      segments=np.concatenate(segments), frames=run.frames,
                      checkpoint_every=run.checkpoint_every,
                      observables=lambda sim: _flock_row(sim, settings.radius, domain))
