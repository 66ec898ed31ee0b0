"""Build ``model = "particles"`` scenes: the same objects a Python script would make."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from motes.forces.base import Force
from motes.forces.constraints import ConstraintSolver
from motes.neighbors.grid import NeighborSearch
from motes.particles.system import ParticleSystem
from motes.scene.built import BuiltScene
from motes.scene.particles.emitters import build_emitters, build_life
from motes.scene.particles.forces import ForceBuild
from motes.scene.particles.groups import GroupBuild
from motes.scene.particles.schema import ParticleScene
from motes.state import FieldSpec, Particles
from motes.world.simulation import Simulation

__all__ = ["build_particle_scene"]

_LIFE_FIELDS = {
    "age": FieldSpec(), "lifetime": FieldSpec(default=np.inf),
    "tint": FieldSpec(shape=(3,), default=0.9), "alpha": FieldSpec(default=1.0),
    "alpha_birth": FieldSpec(default=1.0), "radius_birth": FieldSpec(default=0.01),
    "generation": FieldSpec(default=0.0)}
"""The per-particle fields of emitted particles (Reeves' attributes)."""


def _particle_fields(scene: ParticleScene) -> dict[str, FieldSpec]:
    fields = {"color": FieldSpec(shape=(3,), default=0.9), "radius": FieldSpec(default=0.01)}
    for group in scene.particles:
        fields.update({name: FieldSpec(default=0.0) for name in group.fields})
    if scene.emitters or scene.rings:
        fields.update(_LIFE_FIELDS)
    return fields


def _bounds(scene: ParticleScene, particles: Particles) -> NDArray[np.float64]:
    """The region worth framing: the first container box, or everything that can move
    padded by a tenth."""
    containers = [box for c in scene.colliders if (box := c.container()) is not None]
    points = [particles.position]
    reaches = [*(g.reach() for g in scene.particles), *(c.reach() for c in scene.constraints),
               *(c.reach() for c in scene.colliders)]
    points.extend(reach for reach in reaches if reach is not None)
    for rings in scene.rings:
        reach = rings.radius + rings.child.speed * rings.child.lifetime
        points.append(np.array([np.array(rings.center) - reach, np.array(rings.center) + reach]))
    for emitter in scene.emitters:
        # Where emitted particles can get to: their speed times their lifetime, roughly.
        reach = 0.5 * (emitter.speed + emitter.speed_variation) * (
            emitter.lifetime + emitter.lifetime_variation) + max(emitter.size)
        center = np.array(emitter.center)
        points.append(np.array([center - reach, center + reach]))
    if containers:
        lower, upper = np.array(containers[0][0]), np.array(containers[0][1])
    else:
        cloud = np.concatenate(points)
        lower, upper = cloud.min(axis=0), cloud.max(axis=0)
        pad = 0.1 * max(float(np.max(upper - lower)), 1e-3)
        lower, upper = lower - pad, upper + pad
    bounds = np.zeros((2, 3))
    bounds[0, : scene.dim], bounds[1, : scene.dim] = lower, upper
    return bounds


def _props(scene: ParticleScene) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Geometry to draw: solid spheres, the edges of boxes and the wires (3-D coordinates)."""
    spheres = [row for c in scene.colliders for row in c.spheres(scene.dim)]
    segments = np.array([edge for c in scene.colliders for edge in c.segments(scene.dim)],
                        dtype=np.float64).reshape(-1, 2, 3)
    wires = [c.segments(scene.dim) for c in scene.constraints]
    wires = [w for w in wires if len(w)]
    if wires:
        segments = np.concatenate([segments, *wires])
    return np.array(spheres, dtype=np.float64).reshape(-1, 4), segments


def build_particle_scene(scene: ParticleScene) -> BuiltScene:
    """Particles, emitters, forces and colliders of a ``model = "particles"`` scene."""
    particles = Particles(scene.dim, capacity=max(scene.particle_count(), 16),
                          fields=_particle_fields(scene))
    build = GroupBuild(particles=particles, rng=np.random.default_rng(scene.seed))
    emitting = bool(scene.emitters or scene.rings)
    for group in scene.particles:
        start = particles.n
        group.add(build)
        if emitting:
            # Placed particles keep their colour and size under the life ramps.
            particles.field("tint")[start:] = particles.field("color")[start:]
            particles.field("radius_birth")[start:] = particles.field("radius")[start:]
    context = ForceBuild(particles=particles, seed=scene.seed)
    forces: list[Force] = [spec.build(context) for spec in scene.forces]
    forces.extend(build.lattice_springs)
    forces.extend(build.sheet_springs)
    constraints = [*build.constraints, *(c.build(particles) for c in scene.constraints)]
    solver = None
    if constraints:
        solver = ConstraintSolver(constraints=constraints,
                                  stiffness=scene.constraint_feedback.stiffness,
                                  damping=scene.constraint_feedback.damping)
    spatial = any(spec.spatial for spec in scene.forces)
    colliders = [spec.build() for spec in scene.colliders]
    system = ParticleSystem(
        particles=particles, forces=forces, colliders=colliders,
        neighbors=NeighborSearch(skin=scene.neighbor_skin) if spatial else None,
        emitters=build_emitters(scene.emitters, scene.rings, scene.seed),
        life=build_life(scene.life, scene.seed, colliders) if emitting else None,
        constraints=solver)
    settings = scene.simulation
    simulation = Simulation(system=system, method=settings.method, dt=settings.dt,
                            rtol=settings.rtol, atol=settings.atol, fps=settings.fps)
    spheres, segments = _props(scene)
    return BuiltScene(world=simulation, bounds=_bounds(scene, particles), spheres=spheres,
                      segments=segments, frames=settings.frames,
                      checkpoint_every=settings.checkpoint_every)
