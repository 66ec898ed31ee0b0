"""Build ``model = "fluid"`` scenes: a world of an SPH fluid in a tank, and the solids it
meets — static meshes (boundary samples), rigid bodies (spheres and moving meshes among
them, as bodies that are not dynamic), porous bodies and cloth (models of their own,
joined to the fluid by couplings)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from motes.contact.colliders import Box
from motes.coupling import (
    ClothFluid,
    ClothWetting,
    RigidFluid,
    Soaking,
    SolidBoundary,
    Squeezing,
    WetCloth,
    Wetting,
)
from motes.forces import Gravity
from motes.geometry.mesh import lattice_inside, load_mesh
from motes.geometry.surface import mesh_samples
from motes.particles.system import ParticleSystem
from motes.porous import PorousBody
from motes.porous.model import PorousModel
from motes.scene.built import BuiltScene, box_edges
from motes.scene.fluid.bodies import SceneBodies, scene_bodies
from motes.scene.fluid.cloth import SceneCloth, cloth_columns, cloth_volumes, scene_cloth
from motes.scene.fluid.porous import porous_bodies, porous_columns
from motes.scene.fluid.schema import FluidBlockSpec, FluidScene
from motes.scene.fluid.soft import soft_models
from motes.sph import (
    DFSPH,
    WCSPH,
    FluidModel,
    PressureSolver,
    SPHFluid,
    SPHStepper,
    container_samples,
    fluid_block,
)
from motes.sph.boundary import boundary_volumes
from motes.sph.inflow import Inflow
from motes.sph.outflow import Outflow
from motes.state import FieldSpec, Particles
from motes.world import Coupling, Model, World

__all__ = ["build_fluid_scene"]


def _gravity(scene: FluidScene) -> NDArray[np.float64]:
    if scene.gravity is not None:
        return np.asarray(scene.gravity, dtype=np.float64)
    gravity = np.zeros(scene.dim)
    gravity[-1] = -9.81
    return gravity


def _solver(scene: FluidScene, gravity: NDArray[np.float64],
            blocks: list[NDArray[np.float64]]) -> PressureSolver:
    settings = scene.fluid
    if settings.solver == "dfsph":
        return DFSPH(density_tolerance=settings.density_tolerance,
                     divergence_tolerance=settings.divergence_tolerance,
                     max_iterations=settings.max_iterations,
                     strong_coupling=settings.body_coupling == "strong")
    sound_speed = settings.sound_speed
    if sound_speed is None:
        # Becker & Teschner 2007: c_s ≈ 10 v_max keeps density errors near 1 %; a column
        # of height H falls at up to √(2 g H).
        height = max([spec.upper[-1] - spec.lower[-1]
                      if spec.lower is not None and spec.upper is not None
                      else float(np.ptp(block[:, -1])) + scene.fluid.spacing
                      for spec, block in zip(scene.blocks, blocks, strict=True)], default=0.0)
        fall = math.sqrt(2.0 * max(float(np.linalg.norm(gravity)), 1e-9) * height)
        sound_speed = 10.0 * max([fall, *(inflow.speed for inflow in scene.inflows)])
    return WCSPH(sound_speed=sound_speed, courant=settings.acoustic_courant)


def _boundary(scene: FluidScene, lattice_volume: float, bodies: list[PorousBody],
              rigid: SceneBodies | None, cloth: SceneCloth | None
              ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """Samples and volumes: the tank's lattice walls, porous bodies and rigid bodies are
    frozen fluid (of their own lattice), static meshes and cloth Akinci's (rigid bodies',
    then the cloth's, last); and which samples take the hydrostatic pressure (the tank's,
    the static meshes' and the rigid bodies'; not the porous bodies' or the cloth's)."""
    spacing, dim = scene.fluid.spacing, scene.dim
    samples, volumes = [np.zeros((0, dim))], [np.zeros(0)]
    if scene.container is not None:
        walls = container_samples(scene.container.lower, scene.container.upper, spacing,
                                  open_top=scene.container.open_top)
        samples.append(walls)
        volumes.append(np.full(len(walls), lattice_volume))
    for spec in scene.meshes:
        if spec.motion is None:  # a moving mesh is a body
            surface = mesh_samples(load_mesh(spec.path).placed(spec.scale, spec.offset),
                                   spacing)
            samples.append(surface)
            volumes.append(boundary_volumes(surface, 2.0 * spacing, dim))
    fixed = sum(len(part) for part in samples)
    for body in bodies:
        samples.append(body.position)
        volumes.append(np.full(body.n, body.volume))
    porous = sum(len(part) for part in samples)
    if rigid is not None:
        samples += rigid.placed()
        volumes += rigid.volumes
    solid = sum(len(part) for part in samples)
    if cloth is not None:
        samples += [placed[:, :dim] for placed in cloth.placed()]
        volumes += cloth_volumes(cloth, 2.0 * spacing)
    index = np.arange(sum(len(part) for part in samples))
    hydrostatic = (index < fixed) | ((index >= porous) & (index < solid))
    return np.concatenate(samples), np.concatenate(volumes), hydrostatic


def _block_lattice(scene: FluidScene, spec: FluidBlockSpec) -> NDArray[np.float64]:
    """A block's particle centres: its box's lattice, or the lattice cells inside its mesh
    (those outside the tank dropped)."""
    spacing = scene.fluid.spacing
    if spec.mesh is None:
        assert spec.lower is not None and spec.upper is not None
        return fluid_block(spec.lower, spec.upper, spacing)
    points = lattice_inside(load_mesh(spec.mesh).placed(spec.scale, spec.offset), spacing)
    if scene.container is not None:
        lower, upper = np.asarray(scene.container.lower), np.asarray(scene.container.upper)
        points = points[np.all((points >= lower) & (points <= upper), axis=1)]
    if len(points) == 0:
        raise ValueError(f"block mesh {spec.mesh} holds no lattice cell of spacing {spacing}")
    return np.asarray(points)


def _front_row(fluid: FluidModel, axis: int | None, wetting: Wetting | None = None,
               scene: FluidScene | None = None, inflows: list[Inflow] | None = None,
               outflows: list[Outflow] | None = None, rigid: Model | None = None,
               cloth: SceneCloth | None = None, soft: list[Squeezing] | None = None
               ) -> Callable[[World], dict[str, float | int]]:
    def row(world: World) -> dict[str, float | int]:
        values: dict[str, float | int] = {
            "frame": world.frame, "time": world.t, "step": fluid.steps,
            "particles": fluid.count(), "kinetic": fluid.kinetic_energy(),
            "potential": fluid.potential_energy(world.t), **fluid.diagnostics(world.t)}
        if axis is not None:
            position = fluid.particles.position
            values["front"] = float(position[:, axis].max()) if len(position) else 0.0
        if wetting is not None and scene is not None:
            values.update(wetting.water())
            values.update(porous_columns(list(wetting.bodies), scene.porous))
            # Water fed in so far: total_water − fed_water is the water at the start.
            values["fed_water"] = sum(i.emitted for i in inflows or []) * fluid.fluid.particle_mass
            values["absorbed_particles"] = wetting.absorbed
            values["dripped_particles"] = wetting.dripped
        if rigid is not None:
            values.update(rigid.diagnostics(world.t))
        for squeezing in soft or []:
            values.update(squeezing.columns())
        if cloth is not None:
            columns = cloth_columns(cloth)
            values.update(columns)
            if "cloth_water" in columns:  # the cloth's water joins the books
                free = float(fluid.particles.mass.sum())
                values["free_water"] = free
                values["absorbed_water"] = (float(values.get("absorbed_water", 0.0))
                                            + columns["cloth_water"])
                values["total_water"] = (free + float(values["absorbed_water"])
                                         + float(values.get("buffered_water", 0.0)))
        if outflows:
            # Water drained so far: total + drained − fed is the water at the start.
            values["drained_water"] = sum(o.drained_mass for o in outflows)
        return values
    return row


def _cloth_couplings(water: FluidModel, cloth: SceneCloth, first: int,
                     models: list[Model]) -> list[Coupling]:
    """The cloth's models added to ``models``, and its couplings: the fluid's forces on
    its samples (which start at ``first`` among the fluid's), and for porous cloth the
    water soaking in and dripping out, and its weight on the nodes."""
    models.append(cloth.model)
    starts = list(first + np.cumsum([0, *[len(s) for s in cloth.samples[:-1]]]))
    sheets = list(zip(cloth.samples, starts, cloth.widths, strict=True))
    couplings: list[Coupling] = [ClothFluid(water, cloth.model, cloth.loads, sheets)]
    if cloth.water is not None:
        models.append(cloth.water)
        porous = [(cloth.samples[k], cloth.firsts[k]) for k in cloth.porous]
        couplings.append(ClothWetting(fluid=water, cloth=cloth.model, water=cloth.water,
                                      sheets=porous))
        couplings.append(WetCloth(cloth=cloth.model, water=cloth.water, sheets=cloth.wet))
    return couplings


def _outside(points: NDArray[np.float64], bodies: list[PorousBody], scene: FluidScene,
             rigid: SceneBodies | None) -> NDArray[np.float64]:
    """The fluid particles of a block farther than one sample spacing from every porous
    body, as the tank's walls are, and half a spacing outside every rigid body, obstacles
    among them (whose samples lie half a spacing inside it): fluid overlapping a solid would
    blow up at the first step (at half a spacing off the samples it starts 46 %
    compressed)."""
    keep = np.ones(len(points), dtype=bool) if rigid is None else rigid.keep(
        points, scene.fluid.spacing)
    for body in bodies:
        distance, _ = cKDTree(body.position).query(points, distance_upper_bound=body.spacing)
        keep &= ~np.isfinite(distance)
    return np.asarray(points[keep])


def _tank_edges(scene: FluidScene) -> NDArray[np.float64]:
    """The container's edges for the renderer, less the rim's when its top is open."""
    if scene.container is None:
        return np.zeros((0, 2, 3))
    box = np.zeros((2, 3))
    box[0, :scene.dim], box[1, :scene.dim] = scene.container.lower, scene.container.upper
    edges = box_edges(box)
    if scene.container.open_top:
        top = box[1, scene.dim - 1]
        edges = edges[~np.all(np.isclose(edges[:, :, scene.dim - 1], top), axis=1)]
    return edges


def build_fluid_scene(scene: FluidScene) -> BuiltScene:
    """Fluid blocks at rest (or moving) in the tank; gravity; the chosen pressure solver."""
    dim, settings = scene.dim, scene.fluid
    gravity = _gravity(scene)
    lattice = SPHFluid(spacing=settings.spacing, dim=dim).lattice_volume
    bodies = porous_bodies(scene, gravity)
    rigid = scene_bodies(scene, gravity, bodies)
    cloth = scene_cloth(scene, gravity)
    lattices = [_block_lattice(scene, spec) for spec in scene.blocks]
    samples, volumes, hydrostatic = _boundary(scene, lattice, bodies, rigid, cloth)
    pressure = _solver(scene, gravity, lattices)
    fluid = SPHFluid(spacing=settings.spacing, dim=dim, rest_density=settings.rest_density,
                     viscosity=settings.viscosity,
                     boundary_viscosity=settings.boundary_viscosity, xsph=settings.xsph,
                     surface_tension=settings.surface_tension,
                     boundary=samples, boundary_volume=volumes, gravity=gravity,
                     hydrostatic_samples=hydrostatic)
    blocks = [_outside(lattice, bodies, scene, rigid) for lattice in lattices]
    if cloth is not None:
        blocks = [block[cloth.keep(block, settings.spacing)] for block in blocks]
    count = sum(len(b) for b in blocks)
    particles = Particles(dim, capacity=max(count, 1), fields={
        "color": FieldSpec(shape=(3,), default=0.8),
        "radius": FieldSpec(default=0.5 * settings.spacing)})
    for spec, block in zip(scene.blocks, blocks, strict=True):
        velocity = None if spec.velocity is None else np.tile(spec.velocity, (len(block), 1))
        particles.add(block, velocity, fluid.particle_mass, color=np.array(scene.color))
    colliders = []
    if scene.container is not None and scene.container.safety_net:
        # A safety net behind the boundary samples: a lone fast particle has too few
        # neighbours for pressure (WCSPH clamps its density to ρ0) and could otherwise
        # cross a wall; this stops its centre at the tank's inner face.
        upper = list(scene.container.upper)
        if scene.container.open_top:
            upper[-1] = 1e30
        colliders.append(Box(lower=scene.container.lower, upper=upper, restitution=0.0))
    inflows = [Inflow(fluid=fluid, center=np.asarray(spec.center),
                      direction=np.asarray(spec.direction), width=spec.width,
                      speed=spec.speed, start=spec.start, stop=spec.stop,
                      color=tuple(scene.color))  # type: ignore[arg-type]
               for spec in scene.inflows]
    outflows = [Outflow(fluid=fluid, lower=np.asarray(spec.lower), upper=np.asarray(spec.upper))
                for spec in scene.outflows]
    system = ParticleSystem(particles=particles, forces=[Gravity(acceleration=tuple(gravity))],
                            colliders=colliders, projections=[*inflows, *outflows])
    run = scene.simulation
    stepper = SPHStepper(fluid, pressure, courant=run.courant, min_step=run.min_step,
                         max_step=run.max_step)
    # Start a tenth of the largest step (unless told) and let the stepper's growth limit
    # ramp it up.
    largest = min(run.max_step, pressure.max_step(settings.spacing))
    first = (min(run.first_step, largest) if run.first_step is not None
             else max(run.min_step, 0.1 * largest))
    water = FluidModel(system, stepper, first, fps=run.fps)
    models: list[Model] = [water]
    couplings: list[Coupling] = []
    solids = []
    porous = PorousModel(bodies) if bodies else None
    cloth_samples = 0 if cloth is None else sum(len(c) for c in cloth.samples)
    first_cloth = len(samples) - cloth_samples
    first_rigid = first_cloth - (0 if rigid is None else sum(len(r) for r in rigid.samples))
    first_body = first_rigid - sum(body.n for body in bodies)
    porous_starts = list(first_body + np.cumsum([0, *[b.n for b in bodies[:-1]]]))
    soft: list[Squeezing] = []
    if porous is not None:
        models.append(porous)
        solids.append((porous.boundary_samples, porous_starts))
        for nodes, squeezing in soft_models(scene, porous, gravity):
            models.append(nodes)
            couplings.append(squeezing)  # before the fluid reads where the pores are
            soft.append(squeezing)
    if rigid is not None:
        models.append(rigid.model)
        starts = list(first_rigid + np.cumsum([0, *[len(r) for r in rigid.samples[:-1]]]))
        sizes = [len(r) for r in rigid.samples]
        for j, k in rigid.carried:  # seen by the fluid through the porous body's samples
            starts[k], sizes[k] = porous_starts[j], bodies[j].n
        solids.append((rigid.model.boundary_samples, starts))
        couplings.append(RigidFluid(water, rigid.model, starts, sizes))
        if rigid.carried:
            assert porous is not None
            soaking = Soaking(porous, rigid.model, rigid.carried)
            soaking.publish(0.0)  # the bodies' wet mass before anything reads it
            couplings.append(soaking)
    if solids:
        boundary = SolidBoundary(fluid, solids)
        boundary.publish(0.0)  # solids where they are at t = 0 before anything reads them
        couplings.append(boundary)
    wetting = None
    if porous is not None:
        wetting = Wetting(fluid=fluid, particles=particles, porous=porous, seed=scene.seed,
                          first=first_body)
        couplings.append(wetting)
    if cloth is not None:
        couplings += _cloth_couplings(water, cloth, first_cloth, models)
    world = World(models, couplings, fps=run.fps)
    if scene.container is not None:
        bounds = np.zeros((2, 3))
        bounds[0, :dim], bounds[1, :dim] = scene.container.lower, scene.container.upper
        for inflow in scene.inflows:  # a tap above an open glass is in the picture too
            bounds[0, :dim] = np.minimum(bounds[0, :dim], np.subtract(inflow.center, inflow.width))
            bounds[1, :dim] = np.maximum(bounds[1, :dim], np.add(inflow.center, inflow.width))
    else:
        half = 0.5 * settings.spacing
        boxes = [(list(b.min(axis=0) - half), list(b.max(axis=0) + half)) for b in lattices] + [
            (p.lower, p.upper) for p in scene.porous
            if p.lower is not None and p.upper is not None] + [
            (list(np.subtract(i.center, i.width)), list(np.add(i.center, i.width)))
            for i in scene.inflows]
        lower = np.min([box[0] for box in boxes], axis=0)
        upper = np.max([box[1] for box in boxes], axis=0)
        bounds = np.zeros((2, 3))
        bounds[0, :dim], bounds[1, :dim] = lower, upper
    spheres = np.array([[*s.center, *([0.0] * (3 - dim)), s.radius] for s in scene.spheres
                        if s.motion is None],  # moving ones are drawn from their samples
                       dtype=np.float64).reshape(-1, 4)
    axis = None if scene.front_axis is None else "xyz".index(scene.front_axis)
    return BuiltScene(world=world, bounds=bounds, spheres=spheres,
                      segments=_tank_edges(scene),
                      frames=run.frames, checkpoint_every=run.checkpoint_every,
                      observables=_front_row(water, axis, wetting, scene, inflows, outflows,
                                             rigid.model if rigid is not None else None, cloth,
                                             soft))
