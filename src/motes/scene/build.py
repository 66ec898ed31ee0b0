"""Build the objects a scene describes: the same ones a Python script would make."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from itertools import product
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.cloth import chain_pairs, cloth_grid, mesh_springs
from motes.contact.colliders import Box, Collider, Plane, Sphere
from motes.forces import (
    Attractor,
    Buoyancy,
    CurlNoise,
    DampedSprings,
    Gravity,
    LennardJones,
    LinearDrag,
    SoftRepulsion,
    Vortex,
    Wind,
)
from motes.forces.base import Force
from motes.forces.constraints import CircleWire, Constraint, ConstraintSolver, Distance, Pin
from motes.geometry.mesh import load_mesh
from motes.neighbors.grid import NeighborSearch
from motes.particles.emit import Emitter
from motes.particles.life import Burst, Curve, Life
from motes.particles.system import ParticleSystem
from motes.scene.build_flock import build_flock_scene, build_vicsek_scene
from motes.scene.build_fluid import build_fluid_scene
from motes.scene.build_md import build_md_scene
from motes.scene.built import BuiltScene
from motes.scene.schema import (
    AttractorSpec,
    BoxGroup,
    BoxSpec,
    BuoyancySpec,
    ChainGroup,
    CircleConstraintSpec,
    ClothGroup,
    CurlNoiseSpec,
    DistanceConstraintSpec,
    DragSpec,
    EmitterSpec,
    GravitySpec,
    LatticeGroup,
    LennardJonesSpec,
    LifeSpec,
    MeshClothGroup,
    ParticleScene,
    PinConstraintSpec,
    PlaneSpec,
    PointsGroup,
    RingsSpec,
    SceneBase,
    SoftRepulsionSpec,
    SphereSpec,
    SpringsSpec,
    VortexSpec,
    WindSpec,
)
from motes.state import FieldSpec, Particles
from motes.world.simulation import Simulation

__all__ = ["SCENE_BUILDERS", "BuiltScene", "build_scene", "lattice_pairs"]


def lattice_pairs(counts: tuple[int, ...]) -> NDArray[np.int64]:
    """Neighbour pairs of a lattice: axis neighbours and face diagonals, shape (m, 2).

    Node ``(i, j[, k])`` has the C-order index of ``np.arange(prod(counts)).reshape(counts)``.
    """
    index = np.arange(int(np.prod(counts))).reshape(counts)
    dim = len(counts)
    pairs = []
    for offset in product((-1, 0, 1), repeat=dim):
        squared = sum(o * o for o in offset)
        # Each undirected offset once: the first non-zero component positive.
        if squared == 0 or squared > 2 or next(o for o in offset if o != 0) < 0:
            continue
        shifts = list(zip(offset, counts, strict=True))
        source = tuple(slice(max(0, -o), n - max(0, o)) for o, n in shifts)
        target = tuple(slice(max(0, o), n - max(0, -o)) for o, n in shifts)
        pairs.append(np.column_stack([index[source].ravel(), index[target].ravel()]))
    return np.concatenate(pairs).astype(np.int64) if pairs else np.zeros((0, 2), np.int64)


def _rotation_z(degrees: float, dim: int) -> NDArray[np.float64]:
    angle = np.radians(degrees)
    c, s = np.cos(angle), np.sin(angle)
    rotation = np.eye(dim)
    rotation[:2, :2] = [[c, -s], [s, c]]
    return rotation


@dataclass
class _Extras:
    """What groups bring besides particles: springs and hard constraints."""

    forces: list[Force] = field(default_factory=list)
    constraints: list[Constraint] = field(default_factory=list)


def _add_sheet(particles: Particles, position: NDArray[np.float64],
               pinned: NDArray[np.float64], group: ClothGroup | MeshClothGroup,
               springs: list[tuple[NDArray[np.int64], float]], extras: _Extras) -> None:
    """Add a sheet's nodes and one spring set per (pairs, stiffness) with stiffness > 0."""
    offset = particles.n
    particles.add(position, None, group.mass, color=np.array(group.color),
                  radius=group.radius, pinned=pinned)
    for pairs, stiffness in springs:
        if stiffness > 0 and len(pairs):
            extras.forces.append(DampedSprings.from_positions(
                pairs + offset, particles.position, stiffness=stiffness,
                damping=group.damping))


def _add_cloth(particles: Particles, group: ClothGroup, extras: _Extras) -> None:
    grid = cloth_grid((group.counts[0], group.counts[1]), group.spacing,
                      np.array(group.center), vertical=group.vertical)
    pinned = np.zeros(grid.position.shape[0])
    for i, j in group.pins:
        pinned[grid.index(i, j)] = 1.0
    _add_sheet(particles, grid.position, pinned, group,
               [(grid.structural, group.stiffness), (grid.shear, group.shear_stiffness),
                (grid.bend, group.bend_stiffness)], extras)


def _add_mesh_cloth(particles: Particles, group: MeshClothGroup, extras: _Extras) -> None:
    mesh = load_mesh(group.mesh)
    position = mesh.vertices * group.scale + np.array(group.offset)
    pinned = np.zeros(position.shape[0])
    pinned[group.pins] = 1.0
    edges, bends = mesh_springs(mesh.triangles)
    _add_sheet(particles, position, pinned, group,
               [(edges, group.stiffness), (bends, group.bend_stiffness)], extras)


def _add_chain(particles: Particles, group: ChainGroup, extras: _Extras) -> None:
    offset = particles.n
    direction = np.array(group.direction, dtype=np.float64)
    direction /= np.linalg.norm(direction)
    steps = np.arange(group.links + 1)[:, None] * group.length
    particles.add(np.array(group.start) + steps * direction, None, group.mass,
                  color=np.array(group.color), radius=group.radius)
    extras.constraints.append(Distance(pairs=chain_pairs(group.links + 1) + offset,
                                       lengths=group.length))
    if group.pin_first:
        extras.constraints.append(Pin(particle=offset, point=list(group.start)))


def _constraint(spec: CircleConstraintSpec | PinConstraintSpec | DistanceConstraintSpec,
                particles: Particles) -> Constraint:
    if isinstance(spec, CircleConstraintSpec):
        return CircleWire(particle=spec.particle, center=spec.center, radius=spec.radius,
                          normal=spec.normal)
    if isinstance(spec, PinConstraintSpec):
        point = spec.point if spec.point is not None else particles.position[spec.particle]
        return Pin(particle=spec.particle, point=list(point))
    pairs = np.array(spec.pairs, dtype=np.int64)
    lengths = spec.lengths if spec.lengths is not None else np.linalg.norm(
        particles.position[pairs[:, 0]] - particles.position[pairs[:, 1]], axis=1)
    return Distance(pairs=pairs, lengths=lengths)


def _add_group(particles: Particles,
               group: BoxGroup | LatticeGroup | PointsGroup | ClothGroup | ChainGroup
               | MeshClothGroup,
               rng: np.random.Generator, extras: _Extras) -> NDArray[np.int64] | None:
    """Add one group's particles; return the spring pairs (global indices) it brings."""
    dim = particles.dim
    offset = particles.n
    if isinstance(group, ClothGroup):
        _add_cloth(particles, group, extras)
        return None
    if isinstance(group, ChainGroup):
        _add_chain(particles, group, extras)
        return None
    if isinstance(group, MeshClothGroup):
        _add_mesh_cloth(particles, group, extras)
        return None
    if isinstance(group, BoxGroup):
        lower, upper = np.array(group.lower), np.array(group.upper)
        position = rng.uniform(lower, upper, (group.count, dim))
        velocity = np.broadcast_to(np.array(group.velocity or [0.0] * dim), (group.count, dim))
        velocity = velocity + rng.normal(0.0, group.speed_spread, (group.count, dim))
        color = np.clip(np.array(group.color) * (
            1.0 + group.color_spread * rng.uniform(-1.0, 1.0, (group.count, 1))), 0.0, 1.0)
        particles.add(position, velocity, group.mass, color=color, radius=group.radius)
        return None
    if isinstance(group, LatticeGroup):
        counts = tuple(group.counts)
        grid = np.stack(np.meshgrid(*[np.arange(n) for n in counts], indexing="ij"), axis=-1)
        local = (grid.reshape(-1, dim) - (np.array(counts) - 1) / 2.0) * group.spacing
        local = local @ _rotation_z(group.rotation, dim).T
        velocity = np.broadcast_to(np.array(group.velocity or [0.0] * dim), local.shape).copy()
        velocity[:, 0] -= group.spin * local[:, 1]
        velocity[:, 1] += group.spin * local[:, 0]
        particles.add(np.array(group.center) + local, velocity, group.mass,
                      color=np.array(group.color), radius=group.radius)
        return None if group.springs is None else lattice_pairs(counts) + offset
    position = np.array(group.position, dtype=np.float64)
    given = None if group.velocity is None else np.array(group.velocity, dtype=np.float64)
    particles.add(position, given, group.mass, color=np.array(group.color),
                  radius=group.radius)
    return None


def _collider(spec: PlaneSpec | SphereSpec | BoxSpec) -> Collider:
    if isinstance(spec, PlaneSpec):
        return Plane(point=spec.point, normal=spec.normal, restitution=spec.restitution,
                     friction=spec.friction)
    if isinstance(spec, SphereSpec):
        return Sphere(center=spec.center, radius=spec.radius, inside=spec.inside,
                      restitution=spec.restitution, friction=spec.friction)
    return Box(lower=spec.lower, upper=spec.upper, inside=spec.inside,
               restitution=spec.restitution, friction=spec.friction)


def _bounds(scene: ParticleScene, particles: Particles) -> NDArray[np.float64]:
    boxes = [c for c in scene.colliders if isinstance(c, BoxSpec) and c.inside]
    points = [particles.position]
    for group in scene.particles:
        if isinstance(group, ChainGroup):  # it can swing through a full circle
            reach = group.links * group.length
            points.append(np.array([np.array(group.start) - reach,
                                    np.array(group.start) + reach]))
    for wire in scene.constraints:
        if isinstance(wire, CircleConstraintSpec):
            center = np.array(wire.center)
            points.append(np.array([center - wire.radius, center + wire.radius]))
    for collider in scene.colliders:
        if isinstance(collider, SphereSpec) and not collider.inside:
            center = np.array(collider.center)
            points.append(np.array([center - collider.radius, center + collider.radius]))
    for rings in scene.rings:
        reach = rings.radius + rings.child.speed * rings.child.lifetime
        points.append(np.array([np.array(rings.center) - reach, np.array(rings.center) + reach]))
    for emitter in scene.emitters:
        # Where emitted particles can get to: their speed times their lifetime, roughly.
        reach = 0.5 * (emitter.speed + emitter.speed_variation) * (
            emitter.lifetime + emitter.lifetime_variation) + max(emitter.size)
        center = np.array(emitter.center)
        points.append(np.array([center - reach, center + reach]))
    if boxes:
        lower, upper = np.array(boxes[0].lower), np.array(boxes[0].upper)
    else:
        cloud = np.concatenate(points)
        lower, upper = cloud.min(axis=0), cloud.max(axis=0)
        pad = 0.1 * max(float(np.max(upper - lower)), 1e-3)
        lower, upper = lower - pad, upper + pad
    bounds = np.zeros((2, 3))
    bounds[0, : scene.dim], bounds[1, : scene.dim] = lower, upper
    return bounds


def _props(scene: ParticleScene) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Collider geometry to draw: solid spheres and the edges of boxes (3-D coordinates)."""
    spheres = [[*s.center, *([0.0] if scene.dim == 2 else []), s.radius]
               for s in scene.colliders if isinstance(s, SphereSpec) and not s.inside]
    segments = []
    for box in scene.colliders:
        if not isinstance(box, BoxSpec):
            continue
        lower = np.zeros(3)
        upper = np.zeros(3)
        lower[: scene.dim], upper[: scene.dim] = box.lower, box.upper
        corners = np.array(list(product(*zip(lower, upper, strict=True))))
        for a, b in product(range(len(corners)), repeat=2):
            if a < b and np.count_nonzero(corners[a] != corners[b]) == 1:
                segments.append([corners[a], corners[b]])
    return (np.array(spheres, dtype=np.float64).reshape(-1, 4),
            np.array(segments, dtype=np.float64).reshape(-1, 2, 3))


def _circle_segments(spec: CircleConstraintSpec, dim: int, count: int = 96
                     ) -> NDArray[np.float64]:
    """The wire of a bead-on-a-circle constraint as line segments (m, 2, 3) to draw."""
    center = np.zeros(3)
    center[:dim] = spec.center
    normal = np.array(spec.normal if spec.normal is not None and dim == 3 else (0.0, 0.0, 1.0))
    normal /= np.linalg.norm(normal)
    helper = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(normal, helper)
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    angle = np.linspace(0.0, 2.0 * np.pi, count + 1)
    points = center + spec.radius * (np.cos(angle)[:, None] * u + np.sin(angle)[:, None] * v)
    return np.stack([points[:-1], points[1:]], axis=1)


def ring_emitters(rings: RingsSpec) -> list[EmitterSpec]:
    """Expand a Genesis hierarchy into child emitters on rings around the impact point.

    Ring ``k`` (k = 1 … rings) lies at polar angle ``k·spacing`` from the pole; its children
    are spread evenly in azimuth, point along the outward normal, and run the child's
    ``start``–``stop`` interval counted from when the wave, moving at ``speed`` along the
    surface, reaches them.
    """
    center, pole = np.array(rings.center), np.array(rings.pole, dtype=np.float64)
    pole /= np.linalg.norm(pole)
    helper = np.array([1.0, 0.0, 0.0]) if abs(pole[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(pole, helper)
    u /= np.linalg.norm(u)
    v = np.cross(pole, u)
    children = []
    for k in range(1, rings.rings + 1):
        polar = np.radians(k * rings.spacing)
        arrival = rings.radius * polar / rings.speed
        for j in range(rings.per_ring):
            azimuth = 2.0 * np.pi * (j + 0.5 * (k % 2)) / rings.per_ring
            normal = np.cos(polar) * pole + np.sin(polar) * (
                np.cos(azimuth) * u + np.sin(azimuth) * v)
            children.append(rings.child.model_copy(update={
                "center": list(center + rings.radius * normal), "direction": list(normal),
                "normal": list(normal), "start": rings.child.start + arrival,
                "stop": rings.child.stop + arrival}))
    return children


def _emitters(scene: ParticleScene) -> list[Emitter]:
    """Emitters with seeds spawned from the scene seed (one independent stream each)."""
    specs = list(scene.emitters)
    for rings in scene.rings:
        specs.extend(ring_emitters(rings))
    seeds = np.random.SeedSequence(scene.seed).spawn(len(specs) + 1)[1:]
    emitters = []
    for spec, seed in zip(specs, seeds, strict=True):
        values = spec.model_dump()
        values["mesh"] = None if spec.mesh is None else load_mesh(spec.mesh)
        emitters.append(Emitter(**values, seed=int(seed.generate_state(1)[0])))
    return emitters


def _life(spec: LifeSpec | None, seed: int, colliders: list[Collider]) -> Life:
    if spec is None:
        return Life()
    burst = None
    if spec.burst is not None:
        # A stream of its own, apart from the emitters' (spawn key 0 of the scene seed).
        stream = int(np.random.SeedSequence(seed).spawn(1)[0].generate_state(1)[0])
        burst = Burst(**spec.burst.model_dump(), seed=stream)

    def curve(stops: list[list[Any]] | None) -> Curve | None:
        return None if stops is None else Curve(stops=[(float(a), v) for a, v in stops])

    return Life(color=curve(spec.color), size=curve(spec.size), alpha=curve(spec.alpha),
                min_intensity=spec.min_intensity, burst=burst,
                kill_on_contact=colliders if spec.die_on_contact else ())


def _particle_fields(scene: ParticleScene) -> dict[str, FieldSpec]:
    fields = {"color": FieldSpec(shape=(3,), default=0.9), "radius": FieldSpec(default=0.01)}
    if any(isinstance(g, ClothGroup | MeshClothGroup) for g in scene.particles):
        fields["pinned"] = FieldSpec(default=0.0)
    if scene.emitters or scene.rings:
        fields.update({
            "age": FieldSpec(), "lifetime": FieldSpec(default=np.inf),
            "tint": FieldSpec(shape=(3,), default=0.9), "alpha": FieldSpec(default=1.0),
            "alpha_birth": FieldSpec(default=1.0), "radius_birth": FieldSpec(default=0.01),
            "generation": FieldSpec(default=0.0),
        })
    return fields


def build_particle_scene(scene: SceneBase) -> BuiltScene:
    """Particles, emitters, forces and colliders of a ``model = "particles"`` scene."""
    assert isinstance(scene, ParticleScene)
    rng = np.random.default_rng(scene.seed)
    particles = Particles(scene.dim, capacity=max(scene.particle_count(), 16),
                          fields=_particle_fields(scene))
    spring_sets = []
    extras = _Extras()
    for group in scene.particles:
        start = particles.n
        spring_pairs = _add_group(particles, group, rng, extras)
        if scene.emitters or scene.rings:
            # Placed particles keep their colour and size under the life ramps.
            particles.field("tint")[start:] = particles.field("color")[start:]
            particles.field("radius_birth")[start:] = particles.field("radius")[start:]
        if spring_pairs is not None and isinstance(group, LatticeGroup) and group.springs:
            spring_sets.append(DampedSprings.from_positions(
                spring_pairs, particles.position, stiffness=group.springs.stiffness,
                damping=group.springs.damping))
    forces: list[Force] = []
    for spec in scene.forces:
        if isinstance(spec, GravitySpec):
            forces.append(Gravity(acceleration=spec.acceleration))
        elif isinstance(spec, DragSpec):
            forces.append(LinearDrag(coefficient=spec.coefficient))
        elif isinstance(spec, SpringsSpec):
            if spec.rest_length is None:
                forces.append(DampedSprings.from_positions(
                    spec.pairs, particles.position, stiffness=spec.stiffness,
                    damping=spec.damping))
            else:
                forces.append(DampedSprings(pairs=spec.pairs, rest_length=spec.rest_length,
                                            stiffness=spec.stiffness, damping=spec.damping))
        elif isinstance(spec, LennardJonesSpec):
            forces.append(LennardJones(epsilon=spec.epsilon, sigma=spec.sigma,
                                       cutoff=spec.cutoff, shift=spec.shift))
        elif isinstance(spec, SoftRepulsionSpec):
            forces.append(SoftRepulsion(stiffness=spec.stiffness, radius=spec.radius))
        elif isinstance(spec, BuoyancySpec):
            forces.append(Buoyancy(acceleration=spec.acceleration, cooling=spec.cooling))
        elif isinstance(spec, VortexSpec):
            forces.append(Vortex(center=spec.center, axis=spec.axis,
                                 angular_speed=spec.angular_speed, radius=spec.radius,
                                 coefficient=spec.coefficient))
        elif isinstance(spec, AttractorSpec):
            forces.append(Attractor(center=spec.center, strength=spec.strength,
                                    softening=spec.softening))
        elif isinstance(spec, WindSpec):
            forces.append(Wind(direction=spec.direction, speed=spec.speed, gust=spec.gust,
                               gust_period=spec.gust_period, coefficient=spec.coefficient,
                               seed=scene.seed))
        elif isinstance(spec, CurlNoiseSpec):
            forces.append(CurlNoise(amplitude=spec.amplitude, wavelength=spec.wavelength,
                                    coefficient=spec.coefficient, modes=spec.modes,
                                    frequency=spec.frequency, dim=scene.dim,
                                    seed=scene.seed))
    forces.extend(spring_sets)
    forces.extend(extras.forces)
    extras.constraints.extend(_constraint(c, particles) for c in scene.constraints)
    solver = None
    if extras.constraints:
        solver = ConstraintSolver(constraints=extras.constraints,
                                  stiffness=scene.constraint_feedback.stiffness,
                                  damping=scene.constraint_feedback.damping)
    spatial = any(isinstance(f, LennardJonesSpec | SoftRepulsionSpec) for f in scene.forces)
    colliders = [_collider(c) for c in scene.colliders]
    system = ParticleSystem(
        particles=particles, forces=forces, colliders=colliders,
        neighbors=NeighborSearch(skin=scene.neighbor_skin) if spatial else None,
        emitters=_emitters(scene),
        life=_life(scene.life, scene.seed, colliders) if scene.emitters or scene.rings else None,
        constraints=solver)
    settings = scene.simulation
    simulation = Simulation(system=system, method=settings.method, dt=settings.dt,
                            rtol=settings.rtol, atol=settings.atol, fps=settings.fps)
    spheres, segments = _props(scene)
    wires = [_circle_segments(c, scene.dim) for c in scene.constraints
             if isinstance(c, CircleConstraintSpec)]
    segments = np.concatenate([segments, *wires]) if wires else segments
    return BuiltScene(world=simulation, bounds=_bounds(scene, particles), spheres=spheres,
                      segments=segments, frames=settings.frames,
                      checkpoint_every=settings.checkpoint_every)


SCENE_BUILDERS: dict[str, Callable[[SceneBase], BuiltScene]] = {
    "particles": build_particle_scene,
    "md": build_md_scene,
    "vicsek": build_vicsek_scene,
    "flock": build_flock_scene,
    "fluid": build_fluid_scene,
}
"""Builders by scene model name, beside :data:`motes.scene.schema.SCENE_MODELS`."""


def build_scene(scene: SceneBase) -> BuiltScene:
    """Build any registered scene model."""
    return SCENE_BUILDERS[scene.model](scene)
