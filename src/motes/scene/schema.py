"""Scene files: pydantic models of everything a TOML scene may say.

Every table forbids unknown keys, numbers must be finite, and ranges are checked here,
so a scene that validates can be built. Each kind of model has its own scene class,
listed in :data:`motes.scene.models.SCENE_MODELS` under the top-level ``model`` key.
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from motes.ode.registry import METHODS

__all__ = [
    "CameraSettings",
    "ColliderSpec",
    "ForceSpec",
    "GroupSpec",
    "ParticleScene",
    "RenderSettings",
    "SceneBase",
    "SimulationSettings",
]

PARTICLE_BUDGET_BYTES = 8 * 2**30
"""Largest state a scene may ask for (8 GiB): a count above this is refused up front."""

BYTES_PER_PARTICLE = 8 * (2 * 3 + 1 + 3 + 1) + 8
"""Position, velocity, mass, colour, size (float64) and id (int64)."""


class Strict(BaseModel):
    """Base of every scene table: unknown keys and non-finite numbers are errors."""

    model_config = ConfigDict(
        extra="forbid", allow_inf_nan=False, frozen=True, use_attribute_docstrings=True
    )


Vector = Annotated[list[float], Field(min_length=2, max_length=3)]
"""A point or direction with one entry per axis (the scene's ``dim``)."""
Color = Annotated[list[Annotated[float, Field(ge=0.0, le=1.0)]], Field(min_length=3, max_length=3)]
"""Linear RGB in [0, 1]."""
Positive = Annotated[float, Field(gt=0.0)]
NonNegative = Annotated[float, Field(ge=0.0)]
Unit = Annotated[float, Field(ge=0.0, le=1.0)]


class SimulationSettings(Strict):
    """``[simulation]``: the integrator and the frame schedule."""

    method: str = Field("rk4", description="Integrator name: " + ", ".join(METHODS))
    dt: Positive | None = Field(None, description="Step size, s (first step for rk45/bs23).")
    rtol: Positive = Field(1e-6, description="Relative tolerance of adaptive methods.")
    atol: Positive = Field(1e-9, description="Absolute tolerance of adaptive methods.")
    fps: Annotated[float, Field(gt=0.0, le=1000.0)] = Field(30.0, description="Frames per second.")
    frames: Annotated[int, Field(ge=1, le=1_000_000)] = Field(90, description="Frames to run.")
    checkpoint_every: Annotated[int, Field(ge=1)] = Field(
        30, description="Write checkpoint.h5 every this many frames (and at the end)."
    )

    @model_validator(mode="after")
    def _method_and_step(self) -> SimulationSettings:
        if self.method not in METHODS:
            raise ValueError(f"unknown method {self.method!r}; allowed: {', '.join(METHODS)}")
        if self.dt is None and not METHODS[self.method].adaptive:
            raise ValueError(f"method {self.method!r} is fixed-step and needs dt")
        return self


class CameraSettings(Strict):
    """``[render.camera]``: omitted values are framed from the scene's bounds."""

    projection: Literal["perspective", "orthographic"] | None = Field(
        None, description="Default: orthographic for 2-D scenes, perspective for 3-D."
    )
    position: Vector | None = None
    target: Vector | None = None
    up: Vector | None = None
    fov: Annotated[float, Field(gt=1.0, lt=179.0)] = Field(40.0, description="Vertical, degrees.")


class RenderSettings(Strict):
    """``[render]``: how frames look."""

    mode: Literal["shaded", "additive", "alpha"] = "shaded"
    """shaded: lit spheres; additive: Reeves' point lights; alpha: smoke."""
    width: Annotated[int, Field(ge=16, le=8192, multiple_of=2)] = 960
    """Image width, pixels (even, for H.264)."""
    height: Annotated[int, Field(ge=16, le=8192, multiple_of=2)] = 540
    """Image height, pixels (even)."""
    background: Color = Field(default_factory=lambda: [0.05, 0.06, 0.08])
    """Linear RGB in [0, 1]."""
    color_by: str = Field("color", description="'color' or the name of a per-particle field.")
    colormap: str = "viridis"
    """Matplotlib colormap for color_by fields."""
    radius_scale: Positive = 1.0
    """Multiplies every particle's radius."""
    exposure: Positive = 1.0
    """Brightness factor before clamping."""
    camera: CameraSettings = CameraSettings()


class SpringSettings(Strict):
    """Springs joining a lattice group's neighbours (structural and shear)."""

    stiffness: Positive
    """k_s, N/m."""
    damping: NonNegative = 0.0
    """k_d, kg/s."""


class BoxGroup(Strict):
    """``[[particles]] kind = "box"``: particles uniformly at random in a box."""

    vector_fields: ClassVar[tuple[str, ...]] = ("lower", "upper", "velocity")

    kind: Literal["box"]
    count: Annotated[int, Field(ge=1)]
    """Number of particles."""
    lower: Vector
    """Lower corner of the box they start in, m."""
    upper: Vector
    """Upper corner, m."""
    mass: Positive = 1.0
    """Mass of each particle, kg."""
    velocity: Vector | None = None
    """Mean initial velocity, m/s (zero when omitted)."""
    speed_spread: NonNegative = 0.0
    """Standard deviation of each velocity component, m/s."""
    color: Color = Field(default_factory=lambda: [0.9, 0.9, 0.9])
    """Linear RGB in [0, 1]."""
    color_spread: Unit = 0.0
    """Random brightness variation, fraction."""
    radius: Positive = 0.01
    """Drawn radius, m."""

    def particle_count(self) -> int:
        return self.count


class LatticeGroup(Strict):
    """``[[particles]] kind = "lattice"``: a regular block, optionally a spring body."""

    vector_fields: ClassVar[tuple[str, ...]] = ("center", "velocity")

    kind: Literal["lattice"]
    counts: Annotated[list[Annotated[int, Field(ge=1, le=100_000)]], Field(min_length=2,
                                                                          max_length=3)]
    spacing: Positive
    """Distance between neighbours, m."""
    center: Vector
    """Centre of the block, m."""
    rotation: float = Field(0.0, description="Rotation about the z axis, degrees.")
    mass: Positive = 1.0
    """Mass of each particle, kg."""
    velocity: Vector | None = None
    """Initial velocity of the block, m/s."""
    spin: float = Field(0.0, description="Angular velocity about the z axis, rad/s.")
    color: Color = Field(default_factory=lambda: [0.9, 0.9, 0.9])
    """Linear RGB in [0, 1]."""
    radius: Positive = 0.01
    """Drawn radius, m."""
    springs: SpringSettings | None = None
    """Join neighbours (axis and face diagonals) by damped springs."""

    def particle_count(self) -> int:
        total = 1
        for count in self.counts:
            total *= count
        return total


class PointsGroup(Strict):
    """``[[particles]] kind = "points"``: explicit positions (and velocities)."""

    vector_fields: ClassVar[tuple[str, ...]] = ()

    kind: Literal["points"]
    position: Annotated[list[Vector], Field(min_length=1)]
    """One position per particle, m."""
    velocity: list[Vector] | None = None
    """One velocity per particle, m/s."""
    mass: Positive = 1.0
    color: Color = Field(default_factory=lambda: [0.9, 0.9, 0.9])
    radius: Positive = 0.01

    def particle_count(self) -> int:
        return len(self.position)


class ClothGroup(Strict):
    """``[[particles]] kind = "cloth"``: a sheet with structural, shear and bend springs."""

    vector_fields: ClassVar[tuple[str, ...]] = ("center",)

    kind: Literal["cloth"]
    counts: Annotated[list[Annotated[int, Field(ge=2, le=2000)]], Field(min_length=2,
                                                                         max_length=2)]
    """Nodes along the sheet's two sides."""
    spacing: Positive
    """Rest distance between neighbouring nodes, m."""
    center: Vector
    """Centre of the sheet (3-D)."""
    vertical: bool = False
    """Hang in the x–z plane (last row on top) instead of lying in the x–y plane."""
    mass: Positive = 0.001
    """Mass of each node, kg."""
    stiffness: Positive = 1e4
    """Structural springs, N/m."""
    shear_stiffness: NonNegative = 1e3
    """Diagonal springs, N/m (0: none)."""
    bend_stiffness: NonNegative = 10.0
    """Springs across two nodes, N/m (0: none)."""
    damping: NonNegative = 0.01
    """Damping of every spring, kg/s."""
    pins: list[Annotated[list[int], Field(min_length=2, max_length=2)]] = Field(
        default_factory=list)
    """Nodes ``[i, j]`` held in place (negative counts from the far edge)."""
    color: Color = Field(default_factory=lambda: [0.8, 0.3, 0.25])
    radius: Positive = 0.01
    """Drawn radius, m."""

    def particle_count(self) -> int:
        return self.counts[0] * self.counts[1]


class ChainGroup(Strict):
    """``[[particles]] kind = "chain"``: particles in a line, joined by rods (hard constraints)."""

    vector_fields: ClassVar[tuple[str, ...]] = ("start", "direction")

    kind: Literal["chain"]
    start: Vector
    """First particle, m."""
    direction: Vector
    """Direction of the chain."""
    links: Annotated[int, Field(ge=1, le=100_000)]
    """Rods (particles = links + 1)."""
    length: Positive
    """Length of each rod, m."""
    mass: Positive = 0.05
    """Mass of each particle, kg."""
    pin_first: bool = True
    """Hold the first particle where it starts."""
    color: Color = Field(default_factory=lambda: [0.9, 0.75, 0.4])
    radius: Positive = 0.02
    """Drawn radius, m."""

    def particle_count(self) -> int:
        return self.links + 1


class MeshClothGroup(Strict):
    """``[[particles]] kind = "mesh_cloth"``: a triangle mesh's vertices joined by its edges.

    Edges become structural springs and each interior edge a bend spring between the two
    opposite vertices (:func:`motes.cloth.mesh_springs`).
    """

    vector_fields: ClassVar[tuple[str, ...]] = ("offset",)

    kind: Literal["mesh_cloth"]
    mesh: str
    """OBJ or PLY file."""
    scale: Positive = 1.0
    """Vertices are scaled by this, then shifted by ``offset``."""
    offset: Vector = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    mass: Positive = 0.001
    """Mass of each vertex, kg."""
    stiffness: Positive = 1e4
    """Edge springs, N/m."""
    bend_stiffness: NonNegative = 10.0
    """Bend springs, N/m (0: none)."""
    damping: NonNegative = 0.01
    """Damping of every spring, kg/s."""
    pins: list[Annotated[int, Field(ge=0)]] = Field(default_factory=list)
    """Vertex indices held in place."""
    color: Color = Field(default_factory=lambda: [0.3, 0.5, 0.8])
    radius: Positive = 0.01
    """Drawn radius, m."""

    def particle_count(self) -> int:
        from motes.geometry.mesh import load_mesh

        return int(load_mesh(self.mesh).vertices.shape[0])


GroupSpec = Annotated[BoxGroup | LatticeGroup | PointsGroup | ClothGroup | ChainGroup
                      | MeshClothGroup, Field(discriminator="kind")]


class CircleConstraintSpec(Strict):
    """``[[constraints]] type = "circle"``: a bead on a circular wire."""

    vector_fields: ClassVar[tuple[str, ...]] = ("center",)
    type: Literal["circle"]
    particle: Annotated[int, Field(ge=0)]
    center: Vector
    radius: Positive
    normal: list[float] | None = Field(None, min_length=3, max_length=3)
    """Axis of the circle (3-D scenes; default z)."""


class PinConstraintSpec(Strict):
    """``[[constraints]] type = "pin"``: a particle held at a point (default: where it starts)."""

    vector_fields: ClassVar[tuple[str, ...]] = ("point",)
    type: Literal["pin"]
    particle: Annotated[int, Field(ge=0)]
    point: Vector | None = None


class DistanceConstraintSpec(Strict):
    """``[[constraints]] type = "distance"``: rods between particle pairs."""

    vector_fields: ClassVar[tuple[str, ...]] = ()
    type: Literal["distance"]
    pairs: list[Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=2, max_length=2)]]
    lengths: list[Positive] | None = None
    """Default: the starting distances."""


ConstraintSpec = Annotated[CircleConstraintSpec | PinConstraintSpec | DistanceConstraintSpec,
                           Field(discriminator="type")]


class FeedbackSettings(Strict):
    """``[constraint_feedback]``: Witkin's drift feedback ``k_s C + k_d Ċ``."""

    stiffness: NonNegative = 1e4
    """k_s, 1/s²."""
    damping: NonNegative = 200.0
    """k_d, 1/s."""


class GravitySpec(Strict):
    vector_fields: ClassVar[tuple[str, ...]] = ("acceleration",)

    type: Literal["gravity"]
    acceleration: Vector
    """g, m/s² (one component per axis)."""


class DragSpec(Strict):
    vector_fields: ClassVar[tuple[str, ...]] = ()

    type: Literal["drag"]
    coefficient: NonNegative
    """k_d in f = -k_d v, kg/s."""


class SpringsSpec(Strict):
    """Explicit springs between particle indices (counted over all groups in order)."""

    vector_fields: ClassVar[tuple[str, ...]] = ()

    type: Literal["springs"]
    pairs: list[Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=2, max_length=2)]]
    """Particle index pairs."""
    rest_length: NonNegative | None = Field(None, description="Default: the initial length.")
    stiffness: Positive
    """k_s, N/m."""
    damping: NonNegative = 0.0
    """k_d, kg/s."""


class LennardJonesSpec(Strict):
    """Lennard-Jones pair force between every two particles closer than ``cutoff``."""

    type: Literal["lennard_jones"]
    vector_fields: ClassVar[tuple[str, ...]] = ()
    epsilon: Positive = 1.0
    """Well depth ε, J."""
    sigma: Positive = 1.0
    """Zero crossing σ, m (minimum at 2^(1/6) σ)."""
    cutoff: Positive = 2.5
    """Pairs farther apart than this do not interact, m."""
    shift: bool = False
    """Shift the energy to zero at the cutoff."""


class SoftRepulsionSpec(Strict):
    """A soft linear repulsion f = k (1 − r/R) between particles closer than ``radius``."""

    type: Literal["soft_repulsion"]
    vector_fields: ClassVar[tuple[str, ...]] = ()
    stiffness: Positive
    """k, N: the force at full overlap."""
    radius: Positive
    """Interaction range R, m."""


class BuoyancySpec(Strict):
    """Lift that fades with normalised age (hot gas rising), for emitted particles."""

    type: Literal["buoyancy"]
    vector_fields: ClassVar[tuple[str, ...]] = ("acceleration",)
    acceleration: Vector
    """Lift at birth, m/s²."""
    cooling: NonNegative = 1.0
    """Exponent of the fade with normalised age."""


class CurlNoiseSpec(Strict):
    """Turbulence: drag towards a divergence-free random flow."""

    type: Literal["curl_noise"]
    vector_fields: ClassVar[tuple[str, ...]] = ()
    amplitude: NonNegative
    """RMS flow speed, m/s."""
    wavelength: Positive
    """Size of the swirls, m."""
    coefficient: NonNegative
    """How strongly particles follow the flow, kg/s."""
    modes: Annotated[int, Field(ge=1, le=256)] = 12
    """Fourier modes of the flow."""
    frequency: NonNegative = 1.0
    """How fast the flow changes, rad/s."""


class VortexSpec(Strict):
    """A swirl about an axis that particles are dragged along."""

    type: Literal["vortex"]
    vector_fields: ClassVar[tuple[str, ...]] = ("center",)
    center: Vector
    """A point on the axis, m."""
    axis: list[float] = Field(default_factory=lambda: [0.0, 0.0, 1.0], min_length=3,
                              max_length=3)
    """Axis direction (3 components)."""
    angular_speed: float = 1.0
    """Ω at the axis, rad/s."""
    radius: Positive = 1.0
    """Reach of the swirl, m."""
    coefficient: NonNegative = 1.0
    """How strongly particles follow it, kg/s."""


class AttractorSpec(Strict):
    """A softened point attractor (negative strength repels)."""

    type: Literal["attractor"]
    vector_fields: ClassVar[tuple[str, ...]] = ("center",)
    center: Vector
    """The attracting point, m."""
    strength: float
    """s in a = s (c − x)/(|c − x|² + ε²)^{3/2}, m³/s²."""
    softening: Positive = 0.05
    """ε, m."""


class WindSpec(Strict):
    """``type = "wind"``: drag toward a wind whose gusts sweep downwind."""

    type: Literal["wind"]
    vector_fields: ClassVar[tuple[str, ...]] = ("direction",)
    direction: Vector
    """Where the wind blows to."""
    speed: NonNegative
    """Mean wind speed, m/s."""
    gust: NonNegative = 0.0
    """Gust amplitude, m/s."""
    gust_period: Positive = 3.0
    """Typical time between gusts, s."""
    coefficient: NonNegative = 1.0
    """How strongly particles follow the air, kg/s."""


ForceSpec = Annotated[
    GravitySpec | DragSpec | SpringsSpec | LennardJonesSpec | SoftRepulsionSpec | BuoyancySpec
    | CurlNoiseSpec | VortexSpec | AttractorSpec | WindSpec,
    Field(discriminator="type"),
]


class EmitterSpec(Strict):
    """``[[emitters]]``: a Reeves particle source (rates per second, means and variations)."""

    vector_fields: ClassVar[tuple[str, ...]] = ("center", "direction", "normal", "velocity")
    rate: NonNegative
    """Mean particles per second."""
    rate_variation: NonNegative = 0.0
    """Maximum variation of the rate, per second (uniform)."""
    rate_change: float = 0.0
    """Change of the mean rate per second."""
    distribution: Literal["uniform", "poisson"] = "uniform"
    """Counts per step: Reeves' mean ± uniform variation, or Poisson."""
    start: NonNegative = 0.0
    """First emission time, s."""
    stop: Positive = 1e30
    """Last emission time, s."""
    shape: Literal["point", "sphere", "ball", "disc", "box", "line", "mesh", "particles"] = "point"
    """Generation shape; "particles": at live first-generation particles (trails)."""
    mesh: str | None = None
    """OBJ or PLY file for shape = "mesh" (relative to the working folder)."""
    along_normal: bool = False
    """Eject along the mesh's face normals instead of ``direction``."""
    center: Vector
    """Centre of the generation shape, m."""
    size: list[NonNegative] = Field(default_factory=lambda: [0.0])
    """Radius (sphere, ball, disc) or half-extents (box, line), m."""
    normal: Vector | None = None
    """Disc normal (defaults to the direction)."""
    direction: Vector | None = None
    """Ejection axis (default: up)."""
    cone: Annotated[float, Field(ge=0.0, le=180.0)] = 0.0
    """Half-angle of the ejection cone, degrees."""
    speed: NonNegative = 1.0
    """Mean initial speed, m/s."""
    speed_variation: NonNegative = 0.0
    """Maximum variation of the speed, m/s."""
    lifetime: Positive = 1.0
    """Mean lifetime, s."""
    lifetime_variation: NonNegative = 0.0
    """Maximum variation of the lifetime, s."""
    radius: Positive = 0.01
    """Drawn size at birth, m."""
    radius_variation: NonNegative = 0.0
    """Maximum variation of the size, m."""
    color: list[NonNegative] = Field(default_factory=lambda: [1.0, 1.0, 1.0], min_length=3,
                                     max_length=3)
    """Mean colour at birth (values above 1 glow in additive mode)."""
    color_variation: list[NonNegative] = Field(default_factory=lambda: [0.0, 0.0, 0.0],
                                               min_length=3, max_length=3)
    """Maximum per-channel variation of the colour."""
    alpha: Unit = 1.0
    """Opacity (alpha mode) or intensity factor (additive mode)."""
    alpha_variation: Unit = 0.0
    """Maximum variation of alpha."""
    mass: Positive = 1.0
    """Mass of each particle, kg."""
    velocity: Vector | None = None
    """The emitter's own velocity, m/s."""
    inherit: Unit = 0.0
    """Fraction of the emitter's velocity particles inherit."""
    path: list[tuple[NonNegative, list[float]]] | None = None
    """Keyframes [time, position]: the emitter moves along them (its velocity is the slope)."""

    @model_validator(mode="after")
    def _lifetime(self) -> EmitterSpec:
        if self.lifetime_variation >= self.lifetime:
            raise ValueError("lifetime_variation must be below lifetime")
        if self.stop <= self.start:
            raise ValueError("stop must be after start")
        if (self.shape == "mesh") != (self.mesh is not None):
            raise ValueError("give mesh exactly when shape is 'mesh'")
        return self


class RingsSpec(Strict):
    """``[[rings]]``: Reeves' Genesis hierarchy — rings of child emitters on a sphere.

    A parent system at the impact point spawns child systems on rings of increasing polar
    angle around it; each ring starts later in proportion to its distance along the surface,
    so a wall of fire spreads over the planet. Every child is a copy of ``child`` placed on
    the sphere with its ejection axis along the outward normal.
    """

    vector_fields: ClassVar[tuple[str, ...]] = ("center", "pole")
    center: Vector
    """Centre of the planet, m."""
    radius: Positive
    """Planet radius, m."""
    pole: Vector
    """Direction from the centre to the impact point."""
    rings: Annotated[int, Field(ge=1, le=200)]
    """Number of rings."""
    per_ring: Annotated[int, Field(ge=1, le=1000)]
    """Child systems on each ring."""
    spacing: Annotated[float, Field(gt=0.0, lt=180.0)]
    """Polar angle between rings, degrees."""
    speed: Positive
    """Speed of the wave along the surface, m/s: ring k starts at (arc length) / speed."""
    child: EmitterSpec
    """The child system: ``center`` and ``direction`` are replaced per child, and its
    ``start``/``stop`` count from the wave's arrival."""


Stop = Annotated[list[Any], Field(min_length=2, max_length=2)]
"""``[normalised age, value]``; the value is a number or an RGB triple."""


class BurstSpec(Strict):
    """``[life.burst]``: dying emitted particles burst into sparks (fireworks)."""

    count: Annotated[int, Field(ge=1, le=100_000)]
    """Sparks per burst."""
    speed: NonNegative
    """Spark speed relative to the parent, m/s."""
    speed_variation: NonNegative = 0.0
    """Maximum variation of the spark speed, m/s."""
    lifetime: Positive = 1.0
    """Spark lifetime, s."""
    lifetime_variation: NonNegative = 0.0
    """Maximum variation of the spark lifetime, s."""
    radius: Positive = 0.01
    """Spark size, m."""
    inherit: Unit = 1.0
    """Fraction of the parent's velocity sparks keep."""
    brightness: NonNegative = 1.0
    """Spark colour = parent colour × brightness."""


class LifeSpec(Strict):
    """``[life]``: ramps over normalised age and extra causes of death."""

    color: list[Stop] | None = None
    """Colour multiplier stops, e.g. [[0, [1, 1, 1]], [1, [0.2, 0, 0]]]."""
    size: list[Stop] | None = None
    """Radius multiplier stops."""
    alpha: list[Stop] | None = None
    """Alpha multiplier stops."""
    min_intensity: NonNegative = 0.0
    """Particles dimmer than this (alpha × brightest channel) die."""
    burst: BurstSpec | None = None
    """Sparks spawned where emitted particles die."""
    die_on_contact: bool = False
    """Particles that touch any collider die (after the bounce is resolved)."""


class PlaneSpec(Strict):
    vector_fields: ClassVar[tuple[str, ...]] = ("point", "normal")

    type: Literal["plane"]
    point: Vector
    """A point on the plane, m."""
    normal: Vector
    """Towards the side particles stay on."""
    restitution: Unit = 0.5
    """Coefficient of restitution in [0, 1]."""
    friction: NonNegative = 0.0
    """Coulomb friction coefficient."""


class SphereSpec(Strict):
    vector_fields: ClassVar[tuple[str, ...]] = ("center",)

    type: Literal["sphere"]
    center: Vector
    radius: Positive
    inside: bool = False
    """Keep particles inside (a container) instead of outside."""
    restitution: Unit = 0.5
    """Coefficient of restitution in [0, 1]."""
    friction: NonNegative = 0.0
    """Coulomb friction coefficient."""


class BoxSpec(Strict):
    vector_fields: ClassVar[tuple[str, ...]] = ("lower", "upper")

    type: Literal["box"]
    lower: Vector
    upper: Vector
    inside: bool = True
    """Keep particles inside (a container) instead of outside (an obstacle)."""
    restitution: Unit = 0.5
    """Coefficient of restitution in [0, 1]."""
    friction: NonNegative = 0.0
    """Coulomb friction coefficient."""


ColliderSpec = Annotated[PlaneSpec | SphereSpec | BoxSpec, Field(discriminator="type")]


class SceneBase(Strict):
    """Keys every scene has."""

    model: str = "particles"
    """Which kind of scene this is."""
    name: str = Field("scene", min_length=1, max_length=80, pattern=r"^[A-Za-z0-9_.-]+$")
    """Used for the default output folder motes-out/<name>."""
    description: str = ""
    """One line, shown by motes scenes."""
    seed: Annotated[int, Field(ge=0, lt=2**63)] = 0
    """Seed of the random generator used when particles are created."""
    render: RenderSettings = RenderSettings()


class ParticleScene(SceneBase):
    """``model = "particles"``: particle groups, forces and colliders (the foundation)."""

    model: Literal["particles"] = "particles"
    simulation: SimulationSettings = SimulationSettings(dt=0.01)
    """Integrator and frame schedule."""
    dim: Literal[2, 3] = 3
    """Spatial dimension, 2 or 3."""
    particles: list[GroupSpec] = Field(default_factory=list)
    """Particle groups, added in order (indices count across groups)."""
    emitters: list[EmitterSpec] = Field(default_factory=list)
    """Particle sources (Reeves); each gets its own generator from the scene seed."""
    rings: list[RingsSpec] = Field(default_factory=list)
    """Hierarchies of emitters spreading over a sphere (the Genesis effect)."""
    life: LifeSpec | None = None
    """Ramps and death rules for emitted particles."""
    forces: list[ForceSpec] = Field(default_factory=list)
    """Forces acting on every particle."""
    colliders: list[ColliderSpec] = Field(default_factory=list)
    """Shapes particles bounce off."""
    neighbor_skin: NonNegative = 0.3
    """Verlet skin of the neighbour search used by pair forces, m."""
    constraints: list[ConstraintSpec] = Field(default_factory=list)
    """Hard constraints (Lagrange multipliers; chain groups add their rods)."""
    constraint_feedback: FeedbackSettings = FeedbackSettings()
    """Feedback against constraint drift."""

    def _vectors(self) -> list[tuple[str, list[float]]]:
        """Every per-axis vector of the scene with its key path."""
        found: list[tuple[str, list[float]]] = []
        for table, items in (("particles", self.particles), ("forces", self.forces),
                             ("colliders", self.colliders), ("emitters", self.emitters),
                             ("rings", self.rings), ("constraints", self.constraints)):
            for index, item in enumerate(items):
                for name in item.vector_fields:
                    value = getattr(item, name)
                    if value is not None:
                        found.append((f"{table}[{index}].{name}", value))
                if isinstance(item, PointsGroup):
                    for key in ("position", "velocity"):
                        for row, vector in enumerate(getattr(item, key) or []):
                            found.append((f"{table}[{index}].{key}[{row}]", vector))
        return found

    def particle_count(self) -> int:
        """Particles over all groups."""
        return sum(group.particle_count() for group in self.particles)

    @model_validator(mode="after")
    def _consistent(self) -> ParticleScene:
        if not self.particles and not self.emitters and not self.rings:
            raise ValueError("a scene needs [[particles]], [[emitters]] or [[rings]]")
        for path, vector in self._vectors():
            if len(vector) != self.dim:
                raise ValueError(f"{path} must have {self.dim} components (dim = {self.dim}), "
                                 f"got {len(vector)}")
        for name in ("position", "target", "up"):
            vector = getattr(self.render.camera, name)
            if vector is not None and len(vector) != 3:
                raise ValueError(f"render.camera.{name} must have 3 components")
        for index, group in enumerate(self.particles):
            if isinstance(group, LatticeGroup) and len(group.counts) != self.dim:
                raise ValueError(f"particles[{index}].counts must have {self.dim} entries")
            if isinstance(group, BoxGroup) and any(
                lo >= hi for lo, hi in zip(group.lower, group.upper, strict=True)
            ):
                raise ValueError(f"particles[{index}]: lower must be below upper on every axis")
            if isinstance(group, PointsGroup) and group.velocity is not None \
                    and len(group.velocity) != len(group.position):
                raise ValueError(f"particles[{index}].velocity needs one entry per position")
        count = self.particle_count()
        if count * BYTES_PER_PARTICLE > PARTICLE_BUDGET_BYTES:
            raise ValueError(
                f"{count} particles need {count * BYTES_PER_PARTICLE / 2**30:.1f} GiB, over the "
                f"{PARTICLE_BUDGET_BYTES / 2**30:.0f} GiB budget"
            )
        for index, force in enumerate(self.forces):
            if isinstance(force, SpringsSpec):
                for pair_index, (a, b) in enumerate(force.pairs):
                    if a >= count or b >= count:
                        raise ValueError(
                            f"forces[{index}].pairs[{pair_index}] = [{a}, {b}]: index out of "
                            f"range for {count} particles"
                        )
                    if a == b:
                        raise ValueError(f"forces[{index}].pairs[{pair_index}] joins a particle "
                                         "to itself")
        for index, group in enumerate(self.particles):
            if isinstance(group, ClothGroup | MeshClothGroup) and self.dim != 3:
                raise ValueError(f"particles[{index}]: cloth needs dim = 3")
            if isinstance(group, MeshClothGroup) and any(
                    p >= group.particle_count() for p in group.pins):
                raise ValueError(f"particles[{index}].pins: vertex index out of range")
            if isinstance(group, ChainGroup) and not any(group.direction):
                raise ValueError(f"particles[{index}].direction must not be zero")
        for index, constraint in enumerate(self.constraints):
            used = ([constraint.particle] if not isinstance(constraint, DistanceConstraintSpec)
                    else [i for pair in constraint.pairs for i in pair])
            if any(i >= count for i in used):
                raise ValueError(f"constraints[{index}]: particle index out of range for "
                                 f"{count} particles")
            if isinstance(constraint, DistanceConstraintSpec) and constraint.lengths is not None \
                    and len(constraint.lengths) != len(constraint.pairs):
                raise ValueError(f"constraints[{index}].lengths needs one entry per pair")
        if (self.constraints or any(isinstance(g, ChainGroup) for g in self.particles)) \
                and self.simulation.method == "backward_euler":
            raise ValueError("hard constraints need an explicit method (simulation.method); "
                             "backward_euler takes cloth pins, not constraints")
        for index, collider in enumerate(self.colliders):
            if isinstance(collider, BoxSpec) and any(
                lo >= hi for lo, hi in zip(collider.lower, collider.upper, strict=True)
            ):
                raise ValueError(f"colliders[{index}]: lower must be below upper on every axis")
            if isinstance(collider, PlaneSpec) and not any(collider.normal):
                raise ValueError(f"colliders[{index}].normal must not be zero")
        return self

