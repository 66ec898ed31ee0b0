"""``model = "vicsek"`` and ``model = "flock"``: the flocking scenes."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated, ClassVar, Literal, Union

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from motes.contact.colliders import Box, Plane, Sphere
from motes.scene.built import box_edges
from motes.scene.common import (
    Color,
    NonNegative,
    Positive,
    SceneBase,
    SimulationSettings,
    Strict,
    Unit,
    Vector,
)

if TYPE_CHECKING:
    from motes.scene.built import BuiltScene

__all__ = ["BoxObstacle", "FlockScene", "FlockSettings", "GoalSpec", "PlaneObstacle",
           "SphereObstacle", "VicsekScene", "WorldBox"]

Steps = Annotated[int, Field(ge=1, le=100_000_000)]


class VicsekScene(SceneBase):
    """Vicsek et al. 1995: N self-driven particles in a periodic L × L box (2-D)."""

    model: Literal["vicsek"] = "vicsek"
    count: Annotated[int, Field(ge=1, le=10_000_000)] = 300
    """Number of particles N."""
    box: Positive = 7.0
    """Side L of the periodic box (density ρ = N / L²)."""
    speed: Positive = 0.03
    """Constant speed v."""
    radius: Positive = 1.0
    """Interaction radius r."""
    noise: Annotated[float, Field(ge=0.0, le=4.0 * math.pi)] = 2.0
    """Noise amplitude η: headings are perturbed by U(−η/2, η/2) every step (η = 2π is
    complete disorder; up to 4π is accepted so that rounded values such as 6.2832 work)."""
    dt: Positive = 1.0
    """Time step Δt (1 in the paper)."""
    steps: Steps = 500
    """Steps to run."""
    output_every: Annotated[int, Field(ge=1)] = 5
    """Write a frame and a diagnostics row every this many steps."""
    checkpoint_every: Annotated[int, Field(ge=1)] = 20
    """Write checkpoint.h5 every this many frames (and at the end)."""
    particle_radius: Positive = 0.06
    """Drawn size of a particle."""

    @model_validator(mode="after")
    def _consistent(self) -> VicsekScene:
        if self.speed * self.dt >= 0.5 * self.box:
            raise ValueError(f"speed × dt = {self.speed * self.dt:.3g} moves a particle half "
                             f"the box ({self.box}) or more a step; lower speed or dt")
        if self.steps % self.output_every:
            raise ValueError(f"steps ({self.steps}) must be a multiple of output_every "
                             f"({self.output_every})")
        if self.box < 2.0 * self.radius:
            raise ValueError(f"box ({self.box}) must be at least twice the radius "
                             f"({self.radius})")
        return self

    def particle_count(self) -> int:
        """Particles N."""
        return self.count

    def build(self) -> BuiltScene:
        from motes.scene.flock.build import build_vicsek_scene

        return build_vicsek_scene(self)


class FlockSettings(Strict):
    """``[flock]``: Reynolds' steering (see :class:`motes.boids.Flock`)."""

    radius: Positive = 1.0
    """Perception radius, m."""
    field_of_view: Annotated[float, Field(gt=0.0, le=360.0)] = 270.0
    """Full angle of the perception cone, degrees."""
    separation_radius: Positive | None = None
    """Flockmates nearer than this push away, m (default radius / 2)."""
    min_speed: NonNegative = 0.5
    """Slowest flight, m/s."""
    max_speed: Positive = 2.0
    """Fastest flight, m/s."""
    max_accel: Positive = 4.0
    """Largest acceleration, m/s²."""
    avoidance: Unit = 1.0
    """Strength of obstacle avoidance (first priority)."""
    separation: Unit = 0.6
    """Strength of separation from flockmates."""
    alignment: Unit = 0.4
    """Strength of velocity matching."""
    cohesion: Unit = 0.3
    """Strength of flock centring."""
    goal: Unit = 0.0
    """Strength of the goals' pull."""
    migration: Unit = 0.0
    """Strength of the migratory urge."""
    wander: Unit = 0.0
    """Strength of random wandering."""
    arbitration: Literal["priority", "sum"] = "priority"
    """Prioritised acceleration allocation or a weighted sum."""
    lookahead: NonNegative = 1.0
    """Obstacles are seen up to lookahead × speed ahead, s."""
    margin: NonNegative = 0.1
    """Clearance kept from obstacles, m."""
    migrate: Vector | None = None
    """Direction of the migratory urge."""
    leader_weight: NonNegative = 1.0
    """How many flockmates a leader counts as."""
    wander_rate: Positive = 1.0
    """Wander direction changes per second."""


class GoalSpec(Strict):
    """``[[goals]]``: a point to seek, arrive at or flee, optionally circling."""

    center: Vector
    """Position or orbit centre, m."""
    kind: Literal["seek", "arrive", "flee"] = "seek"
    radius: Positive = 1.0
    """Slowing radius (arrive) or range (flee), m."""
    strength: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0
    """Fraction of the maximum speed asked for."""
    orbit_radius: NonNegative = 0.0
    """Radius of the goal's circle in the x–y plane, m."""
    orbit_period: Positive = 10.0
    """Time for one circle, s."""
    phase: float = 0.0
    """Starting angle on the circle, degrees."""


class ObstacleBase(Strict):
    """Base of every ``[[obstacles]]`` entry: it builds its shape and says what to draw."""

    vector_fields: ClassVar[tuple[str, ...]] = ()

    def build(self) -> Sphere | Plane | Box:
        """The shape the boids steer around."""
        raise NotImplementedError

    def spheres(self, dim: int) -> list[list[float]]:
        """Solid spheres to draw, rows (x, y, z, r)."""
        return []

    def segments(self, dim: int) -> NDArray[np.float64]:
        """Edges to draw, (m, 2, 3)."""
        return np.zeros((0, 2, 3))


class SphereObstacle(ObstacleBase):
    """A solid sphere the boids steer around."""

    vector_fields: ClassVar[tuple[str, ...]] = ("center",)
    type: Literal["sphere"]
    center: Vector
    radius: Positive

    def build(self) -> Sphere | Plane | Box:
        return Sphere(center=self.center, radius=self.radius, inside=False)

    def spheres(self, dim: int) -> list[list[float]]:
        return [[*self.center, *([0.0] * (3 - dim)), self.radius]]


class BoxObstacle(ObstacleBase):
    """A solid axis-aligned box the boids steer around."""

    vector_fields: ClassVar[tuple[str, ...]] = ("lower", "upper")
    type: Literal["box"]
    lower: Vector
    upper: Vector

    @model_validator(mode="after")
    def _box(self) -> BoxObstacle:
        if any(lo >= hi for lo, hi in zip(self.lower, self.upper, strict=False)):
            raise ValueError("lower must be below upper on every axis")
        return self

    def build(self) -> Sphere | Plane | Box:
        return Box(lower=self.lower, upper=self.upper, inside=False)

    def segments(self, dim: int) -> NDArray[np.float64]:
        corners = np.zeros((2, 3))
        corners[0, :dim], corners[1, :dim] = self.lower, self.upper
        return box_edges(corners)


class PlaneObstacle(ObstacleBase):
    """A plane, solid behind its normal."""

    vector_fields: ClassVar[tuple[str, ...]] = ("point", "normal")
    type: Literal["plane"]
    point: Vector
    normal: Vector
    """Towards the side the boids fly on."""

    @model_validator(mode="after")
    def _normal(self) -> PlaneObstacle:
        if not any(self.normal):
            raise ValueError("normal must not be zero")
        return self

    def build(self) -> Sphere | Plane | Box:
        return Plane(point=self.point, normal=self.normal)


class WorldBox(Strict):
    """``[world]``: the box the flock lives in."""

    lower: Vector
    upper: Vector

    @model_validator(mode="after")
    def _box(self) -> WorldBox:
        if any(lo >= hi for lo, hi in zip(self.lower, self.upper, strict=False)):
            raise ValueError("lower must be below upper on every axis")
        return self


OBSTACLES = (SphereObstacle, BoxObstacle, PlaneObstacle)
"""Every obstacle type; the ``type`` union below is derived from it."""

if TYPE_CHECKING:
    ObstacleSpec = ObstacleBase
else:
    ObstacleSpec = Annotated[Union[OBSTACLES], Field(discriminator="type")]  # noqa: UP007


class FlockScene(SceneBase):
    """``model = "flock"``: boids in a region, steering around obstacles toward goals."""

    model: Literal["flock"] = "flock"
    dim: Literal[2, 3] = 3
    """Spatial dimension."""
    count: Annotated[int, Field(ge=1, le=20_000_000)] = 1000
    """Number of boids."""
    leaders: Annotated[int, Field(ge=0)] = 0
    """The first this-many boids are leaders."""
    lower: Vector = Field(default_factory=lambda: [-5.0, -5.0, -5.0])
    """Lower corner of the box the boids start in, m."""
    upper: Vector = Field(default_factory=lambda: [5.0, 5.0, 5.0])
    """Upper corner of the start box, m."""
    speed: NonNegative = 1.0
    """Initial speed (random directions), m/s."""
    world: WorldBox | None = None
    """The box the flock lives in: soft walls, or periodic when ``periodic``."""
    periodic: bool = False
    """Wrap the world box along every axis instead of steering off its walls."""
    flock: FlockSettings = FlockSettings()
    obstacles: list[ObstacleSpec] = Field(default_factory=list)
    """Solid spheres, boxes and planes to steer around."""
    goals: list[GoalSpec] = Field(default_factory=list)
    """Points to seek, arrive at or flee."""
    simulation: SimulationSettings = SimulationSettings(method="symplectic_euler", dt=1 / 30)
    """Integrator and frame schedule."""
    neighbor_skin: NonNegative = 0.15
    """Verlet skin of the neighbour search, m."""
    boid_radius: Positive = 0.08
    """Drawn size of a boid, m."""
    color: Color = Field(default_factory=lambda: [0.85, 0.9, 1.0])
    """Colour of the followers."""
    leader_color: Color = Field(default_factory=lambda: [1.0, 0.45, 0.2])
    """Colour of the leaders."""

    @model_validator(mode="after")
    def _consistent(self) -> FlockScene:
        vectors = [("lower", self.lower), ("upper", self.upper)]
        if self.flock.migrate is not None:
            vectors.append(("flock.migrate", self.flock.migrate))
        vectors += [(f"goals[{k}].center", g.center) for k, g in enumerate(self.goals)]
        for index, shape in enumerate(self.obstacles):
            vectors += [(f"obstacles[{index}].{name}", getattr(shape, name))
                        for name in shape.vector_fields]
        if self.world is not None:
            vectors += [("world.lower", self.world.lower), ("world.upper", self.world.upper)]
        for path, vector in vectors:
            if len(vector) != self.dim:
                raise ValueError(f"{path} must have {self.dim} components (dim = {self.dim}), "
                                 f"got {len(vector)}")
        if any(lo >= hi for lo, hi in zip(self.lower, self.upper, strict=True)):
            raise ValueError("lower must be below upper on every axis")
        if self.leaders > self.count:
            raise ValueError(f"leaders ({self.leaders}) exceed count ({self.count})")
        if self.flock.min_speed > self.flock.max_speed:
            raise ValueError("flock.min_speed exceeds flock.max_speed")
        if self.periodic and self.world is None:
            raise ValueError("periodic needs a world box")
        return self

    def particle_count(self) -> int:
        """Boids in the scene."""
        return self.count

    def build(self) -> BuiltScene:
        from motes.scene.flock.build import build_flock_scene

        return build_flock_scene(self)
