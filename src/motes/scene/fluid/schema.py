"""``model = "fluid"``: an SPH fluid (WCSPH or DFSPH) in a tank, around obstacles."""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING, Annotated, ClassVar, Literal

from pydantic import Field, model_validator

from motes.scene.common import (
    Color,
    NonNegative,
    Positive,
    SceneBase,
    Strict,
    Unit,
    Vector,
)
from motes.scene.fluid.body_spec import BodySpec
from motes.scene.fluid.cloth_spec import ClothSpec
from motes.scene.fluid.limits import box_count, check_cost, check_overlaps
from motes.scene.fluid.porous_spec import PorousSpec, check_porous, porous_name
from motes.scene.fluid.shape_spec import BoxOrMesh
from motes.scene.fluid.surface_spec import SurfaceSpec

if TYPE_CHECKING:
    from motes.scene.built import BuiltScene

__all__ = ["ContainerSpec", "FluidBlockSpec", "FluidScene", "FluidSettings", "FluidStepping",
           "MeshBoundarySpec", "SphereBoundarySpec"]


class FluidSettings(Strict):
    """``[fluid]``: the SPH model (see :class:`motes.sph.SPHFluid`)."""

    solver: Literal["wcsph", "dfsph"] = "dfsph"
    """Pressure solver: weakly compressible (Tait) or divergence-free SPH."""
    spacing: Positive
    """Particle spacing, m (kernel support 2 × spacing)."""
    rest_density: Positive = 1000.0
    """ρ0, kg/m³ (kg/m² in 2-D)."""
    viscosity: NonNegative = 1e-3
    """Kinematic viscosity ν among fluid particles, m²/s (also WCSPH's stabiliser)."""
    boundary_viscosity: NonNegative = 0.0
    """ν against walls and obstacles, m²/s (0: free slip)."""
    xsph: Unit = 0.0
    """XSPH velocity smoothing ε."""
    surface_tension: NonNegative = 0.0
    """Akinci et al. 2013's surface tension coefficient γ (cohesion + curvature; 0: none)."""
    sound_speed: Positive | None = None
    """WCSPH's c_s, m/s; default 10 √(2 g H) for the tallest fluid block."""
    acoustic_courant: Annotated[float, Field(gt=0.0, le=1.0)] = 0.4
    """WCSPH: λ of the acoustic step limit Δt ≤ λ · spacing / c_s (SPlisHSPlasH has none)."""
    density_tolerance: Positive = 1e-4
    """DFSPH: mean density error ending the constant-density solve."""
    divergence_tolerance: Positive = 1e-3
    """DFSPH: mean Δt·Dρ/Dt/ρ0 ending the divergence solve."""
    max_iterations: Annotated[int, Field(ge=1, le=10_000)] = 100
    """DFSPH: most iterations per solve."""
    body_coupling: Literal["strong", "weak"] = "strong"
    """DFSPH: free rigid bodies move with the pressure inside its solves (strong; Gissler et
    al. 2019) or feel it after the step (weak; Akinci et al. 2012, unstable for a heavy body
    settling on the floor or a light one in a narrow gap)."""


class FluidStepping(Strict):
    """``[simulation]``: the CFL-adaptive step and the frame schedule."""

    courant: Annotated[float, Field(gt=0.0, le=1.0)] = 0.4
    """λ of the CFL rule Δt = λ · spacing / v_max."""
    min_step: Positive = 1e-6
    """Smallest step, s."""
    max_step: Positive = 5e-3
    """Largest step, s."""
    first_step: Positive | None = None
    """The first step, s (default: a tenth of the largest, grown by at most 1.25× a step —
    a tall column needs steps in which to build its pressure)."""
    fps: Annotated[float, Field(gt=0.0, le=1000.0)] = 30.0
    """Frames per second."""
    frames: Annotated[int, Field(ge=1, le=1_000_000)] = 60
    """Frames to run."""
    checkpoint_every: Annotated[int, Field(ge=1)] = 30
    """Write checkpoint.h5 every this many frames (and at the end)."""


class FluidBlockSpec(BoxOrMesh):
    """``[[blocks]]``: fluid on the lattice filling a box (particles half a spacing in) or
    a closed triangle mesh (3-D: the lattice cells whose centres lie inside it)."""

    velocity: Vector | None = None
    """Initial velocity, m/s (rest when omitted)."""


class ContainerSpec(Strict):
    """``[container]``: a box tank, walls sampled on the fluid lattice outside it."""

    vector_fields: ClassVar[tuple[str, ...]] = ("lower", "upper")
    lower: Vector
    """Inner lower corner, m."""
    upper: Vector
    """Inner upper corner, m (the top along the last axis)."""
    open_top: bool = False
    """Leave the top open (particles may then leave the tank)."""
    safety_net: bool = True
    """Also stop particle centres at the inner faces (a restitution-0 box behind the
    boundary samples), for a lone particle too fast for the pressure; the samples alone
    hold the water (docs/sph.md), so turn it off to see them do it."""


class SphereBoundarySpec(Strict):
    """``[[spheres]]``: a solid sphere (circle in 2-D) the fluid flows around."""

    vector_fields: ClassVar[tuple[str, ...]] = ("center",)
    center: Vector
    """Centre, m."""
    radius: Positive
    """Radius, m."""
    motion: list[tuple[float, list[float]]] | None = None
    """Keyframes ``[t, [dx, dy(, dz)]]`` (s, m) of its translation from where it is
    placed, linear between keys, held outside them (fixed when omitted). A sphere is a
    rigid body that is not dynamic, named ``sphere_<k>`` in ``run.h5`` (its ``pose``,
    ``velocity`` and samples) and ``diagnostics.csv``: it pushes and drags the fluid, and
    the bodies collide with it."""


def obstacle_name(kind: str, index: int) -> str:
    """The body name of ``[[spheres]]`` entry ``index`` (kind ``sphere``) or of a moving
    ``[[meshes]]`` entry (kind ``mesh``): ``sphere_0``, ``mesh_1``."""
    return f"{kind}_{index}"


class MeshBoundarySpec(Strict):
    """``[[meshes]]``: a triangle mesh (OBJ or PLY, 3-D) sampled as a boundary surface, or,
    with ``motion``, a closed one carried as a rigid body that is not dynamic."""

    vector_fields: ClassVar[tuple[str, ...]] = ("offset",)
    path: str
    """The mesh file (relative to the working folder)."""
    scale: Positive = 1.0
    """Multiplies the vertex coordinates."""
    offset: Vector = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    """Added after scaling, m."""
    motion: list[tuple[float, list[float]]] | None = None
    """Keyframes ``[t, [dx, dy(, dz)]]`` (s, m) of its translation from where it is
    placed, linear between keys, held outside them (a static surface when omitted). A
    moving mesh must be closed: it is a rigid body that is not dynamic, sampled as the
    lattice cells inside it and named ``mesh_<k>`` in ``run.h5`` and ``diagnostics.csv``."""


class InflowSpec(Strict):
    """``[[inflows]]``: a nozzle feeding fluid in (see :class:`motes.sph.inflow.Inflow`)."""

    vector_fields: ClassVar[tuple[str, ...]] = ("center", "direction")
    center: Vector
    """Centre of the nozzle's mouth, m."""
    direction: Vector
    """Flow direction."""
    width: Positive
    """Slot width (2-D) or disc diameter (3-D), m; at least one spacing."""
    speed: Positive
    """Inflow speed, m/s."""
    start: NonNegative = 0.0
    """When feeding starts, s."""
    stop: Positive = 1e30
    """When feeding stops, s."""


class OutflowSpec(Strict):
    """``[[outflows]]``: a drain — fluid particles whose centres enter the box leave the
    run (see :class:`motes.sph.outflow.Outflow`); ``drained_water`` in diagnostics.csv
    counts them."""

    vector_fields: ClassVar[tuple[str, ...]] = ("lower", "upper")
    lower: Vector
    """Lower corner, m."""
    upper: Vector
    """Upper corner, m."""


class FluidScene(SceneBase):
    """SPH fluid blocks released in a tank under gravity, with optional obstacles."""

    model: Literal["fluid"] = "fluid"
    dim: Literal[2, 3] = 2
    """Spatial dimension; the last axis is up."""
    fluid: FluidSettings
    """The SPH model."""
    simulation: FluidStepping = FluidStepping()
    """Time stepping and frames."""
    gravity: Vector | None = None
    """Acceleration of gravity, m/s² (default 9.81 down the last axis)."""
    blocks: list[FluidBlockSpec] = Field(default_factory=list)
    """Fluid blocks."""
    container: ContainerSpec | None = None
    """The tank."""
    spheres: list[SphereBoundarySpec] = Field(default_factory=list)
    """Solid spheres."""
    meshes: list[MeshBoundarySpec] = Field(default_factory=list)
    """Solid triangle meshes (3-D)."""
    inflows: list[InflowSpec] = Field(default_factory=list)
    """Nozzles feeding fluid in."""
    outflows: list[OutflowSpec] = Field(default_factory=list)
    """Drains taking fluid out."""
    porous: list[PorousSpec] = Field(default_factory=list)
    """Porous solids wetted by the fluid."""
    bodies: list[BodySpec] = Field(default_factory=list)
    """Rigid bodies: they float, sink and collide, pushed by the water as they push it."""
    cloth: list[ClothSpec] = Field(default_factory=list)
    """Cloth the water pushes and that pushes it, optionally porous (3-D)."""
    surface: SurfaceSpec | None = None
    """Mesh the fluid's surface every frame while running (3-D)."""
    front_axis: Literal["x", "y", "z"] | None = None
    """Write the surge front (largest coordinate of any particle along this axis) as the
    ``front`` column of diagnostics.csv."""
    color: Color = Field(default_factory=lambda: [0.25, 0.55, 0.95])
    """Particle colour (when not coloured by a field)."""

    def build(self) -> BuiltScene:
        from motes.scene.fluid.build import build_fluid_scene

        return build_fluid_scene(self)

    def particle_count(self) -> int:
        """Fluid particles at the start (the blocks' lattices; inflows add more), before
        the cells within a spacing of a solid are cut away (so at most what a run starts
        with).

        Counts the lattice of :func:`motes.sph.fluid_block` without importing the SPH
        kernels (validating a scene stays light).
        """
        spacing = self.fluid.spacing
        count = box_count(self.blocks, spacing)
        meshes = [b for b in self.blocks if b.mesh is not None]
        if meshes:  # only then the mesh kernels
            from motes.geometry.mesh import lattice_inside, load_mesh

            for block in meshes:
                assert block.mesh is not None
                mesh = load_mesh(block.mesh).placed(block.scale, block.offset)
                count += len(lattice_inside(mesh, spacing))
        return count

    @model_validator(mode="after")
    def _consistent(self) -> FluidScene:
        vectors: list[tuple[str, list[float]]] = []
        if self.gravity is not None:
            vectors.append(("gravity", self.gravity))
        groups: list[tuple[str, list[Strict]]] = [
            ("blocks", list(self.blocks)), ("spheres", list(self.spheres)),
            ("meshes", list(self.meshes)), ("inflows", list(self.inflows)),
            ("outflows", list(self.outflows)),
            ("porous", list(self.porous)), ("bodies", list(self.bodies)),
            ("container", [self.container] if self.container is not None else [])]
        for key, items in groups:
            for index, item in enumerate(items):
                where = key if key == "container" else f"{key}[{index}]"
                vectors += [(f"{where}.{name}", getattr(item, name))
                            for name in type(item).vector_fields  # type: ignore[attr-defined]
                            if getattr(item, name) is not None]
        for path, vector in vectors:
            expected = 3 if path.startswith("meshes") else self.dim
            if len(vector) != expected:
                raise ValueError(f"{path} must have {expected} components (dim = {self.dim}), "
                                 f"got {len(vector)}")
        if not self.blocks and not self.inflows:
            raise ValueError("a fluid scene needs at least one of blocks or inflows")
        for k, inflow in enumerate(self.inflows):
            if inflow.width < self.fluid.spacing:
                raise ValueError(f"inflows[{k}].width must be at least the spacing "
                                 f"({self.fluid.spacing})")
            if inflow.stop <= inflow.start:
                raise ValueError(f"inflows[{k}].stop must come after its start")
            if not any(inflow.direction):
                raise ValueError(f"inflows[{k}].direction must not be zero")
        for k, drain in enumerate(self.outflows):
            if any(hi <= lo for lo, hi in zip(drain.lower, drain.upper, strict=True)):
                raise ValueError(f"outflows[{k}]: upper must exceed lower on every axis")
        if self.meshes and self.dim != 3:
            raise ValueError("meshes need dim = 3")
        if self.surface is not None and self.dim != 3:
            raise ValueError("surface: surfaces are meshed for 3-D fluids; this scene is 2-D")
        for k, sheet in enumerate(self.cloth):
            if self.dim != 3:
                raise ValueError(f"cloth[{k}]: cloth needs dim = 3")
            try:
                sheet.check(self.fluid.spacing)
            except ValueError as error:
                raise ValueError(f"cloth[{k}].{error}") from None
        names = [body.name for body in self.bodies]
        for k, body in enumerate(self.bodies):
            where = f"bodies[{k}]"
            try:
                body.check(self.dim)
            except ValueError as error:
                raise ValueError(f"{where}: {error}") from None
            if names.index(body.name) != k:
                raise ValueError(f"{where}: another body is named {body.name!r}")
            if body.name in ("porous", "bodies"):
                raise ValueError(f"{where}: the name {body.name!r} is taken by a model")
        spacing = self.fluid.spacing
        boxes: list[tuple[str, list[float], list[float]]] = []
        shaped: list[tuple[str, FluidBlockSpec | PorousSpec]] = [
            *((f"blocks[{k}]", b) for k, b in enumerate(self.blocks)),
            *((f"porous[{k}]", b) for k, b in enumerate(self.porous))]
        for where, item in shaped:  # a box or a mesh, each
            if (item.mesh is None) == (item.lower is None or item.upper is None):
                raise ValueError(f"{where}: give either lower and upper (a box) or mesh")
            if item.mesh is not None and self.dim != 3:
                raise ValueError(f"{where}: a mesh needs dim = 3")
            if item.mesh is not None and len(item.offset) != 3:
                raise ValueError(f"{where}.offset must have 3 components")
            if item.lower is not None and item.upper is not None:
                boxes.append((where, item.lower, item.upper))
        check_porous(self.porous, self.bodies, self.dim)
        taken = [*names, *(porous_name(spec, k) for k, spec in enumerate(self.porous)
                           if spec.dynamic or spec.soft is not None),
                 *(obstacle_name("sphere", k) for k in range(len(self.spheres))),
                 *(obstacle_name("mesh", k) for k, spec in enumerate(self.meshes)
                   if spec.motion is not None)]
        for name in taken:
            if taken.count(name) > 1:
                raise ValueError(f"two bodies are named {name!r} (spheres and moving meshes "
                                 "are bodies named sphere_<k>, mesh_<k>)")
            if name in ("porous", "bodies"):
                raise ValueError(f"the name {name!r} is taken by a model")
        moving: list[tuple[str, list[tuple[float, list[float]]] | None]] = [
            *((f"porous[{k}]", b.motion) for k, b in enumerate(self.porous)),
            *((f"spheres[{k}]", b.motion) for k, b in enumerate(self.spheres)),
            *((f"meshes[{k}]", b.motion) for k, b in enumerate(self.meshes))]
        for where, keys in moving:
            if keys is None:
                continue
            if not keys or any(len(offset) != self.dim for _, offset in keys):
                raise ValueError(f"{where}.motion needs keys [t, offset] with offsets of "
                                 f"{self.dim} components (dim = {self.dim})")
            if any(b[0] <= a[0] for a, b in itertools.pairwise(keys)):
                raise ValueError(f"{where}.motion times must increase strictly")
        if self.container is not None:
            boxes.append(("container", self.container.lower, self.container.upper))
        for path, lower, upper in boxes:
            if any(hi - lo < spacing for lo, hi in zip(lower, upper, strict=True)):
                raise ValueError(f"{path}: upper must exceed lower by at least one spacing "
                                 f"({spacing}) on every axis")
        check_overlaps(self.blocks, spacing)
        if self.container is not None:
            lo, hi = self.container.lower, self.container.upper
            for k, block in enumerate(self.blocks):
                if block.lower is None or block.upper is None:
                    continue  # a mesh block: its fluid is cut to the tank when built
                if any(b < c - 1e-12 for b, c in zip(block.lower, lo, strict=True)) or any(
                        b > c + 1e-12 for b, c in zip(block.upper, hi, strict=True)):
                    raise ValueError(f"blocks[{k}] reaches outside the container")
        check_cost(self)
        if self.simulation.min_step > self.simulation.max_step:
            raise ValueError("simulation.min_step exceeds simulation.max_step")
        first = self.simulation.first_step
        if first is not None and not (self.simulation.min_step <= first
                                      <= self.simulation.max_step):
            raise ValueError("simulation.first_step must lie in [min_step, max_step]")
        if self.front_axis is not None and "xyz".index(self.front_axis) >= self.dim:
            raise ValueError(f"front_axis {self.front_axis!r} does not exist in {self.dim}-D")
        return self
