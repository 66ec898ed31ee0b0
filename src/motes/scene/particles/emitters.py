"""``[[emitters]]``, ``[[rings]]`` and ``[life]`` of a particle scene: Reeves' sources,
the Genesis hierarchy, and the ramps and deaths of emitted particles."""

from __future__ import annotations

import math
from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from motes.contact.colliders import Collider
from motes.geometry.mesh import load_mesh
from motes.particles.emit import Emitter
from motes.particles.life import Burst, Curve, Life
from motes.scene.common import NonNegative, Positive, Strict, Unit, Vector

__all__ = ["BurstSpec", "EmitterSpec", "LifeSpec", "RingsSpec", "build_emitters",
           "build_life", "ring_emitters"]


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
    palette: list[Annotated[list[NonNegative], Field(min_length=3, max_length=3)]] = Field(
        default_factory=list)
    """Colours to choose from: each particle takes one of them at random instead of
    ``color`` (then ``color_variation`` about it) — a firework's shells in a few saturated
    colours, where a per-channel variation would mix greys."""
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

    def peak_rate(self, duration: float) -> float:
        """Its highest emission rate over ``duration`` seconds (variation and growth
        included), particles/s — also the highest rate at which its particles can die."""
        growth = max(0.0, self.rate_change) * min(duration, self.stop - self.start)
        return self.rate + self.rate_variation + growth

    def peak_particles(self, duration: float, dt: float) -> float:
        """Most particles this emitter has alive at once over ``duration`` seconds of steps
        ``dt``, s: its highest rate times the longest lifetime, and one step's batch."""
        return self.peak_rate(duration) * (min(self.lifetime + self.lifetime_variation,
                                               duration) + dt)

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

    def peak_sparks(self, deaths: float, duration: float, dt: float) -> float:
        """Most sparks alive at once when parents die at up to ``deaths`` per second over
        ``duration`` seconds of steps ``dt``: that rate times ``count`` times the longest
        spark lifetime, and one step's bursts."""
        return deaths * self.count * (min(self.lifetime + self.lifetime_variation, duration)
                                      + dt)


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

    @field_validator("color", "size", "alpha")
    @classmethod
    def _finite_stops(cls, stops: list[Stop] | None, info: ValidationInfo) -> list[Stop] | None:
        width = 3 if info.field_name == "color" else 1
        for k, (age, value) in enumerate(stops or []):
            values = value if isinstance(value, list) else [value]
            numbers = [age, *values]
            if not all(isinstance(v, int | float) and not isinstance(v, bool)
                       for v in numbers) or len(values) != width:
                kind = "an RGB triple" if width == 3 else "a number"
                raise ValueError(f"stop {k} must be [age, {kind}], got {[age, value]}")
            if not all(math.isfinite(v) for v in numbers):
                raise ValueError(f"stop {k} must be finite, got {[age, value]}")
            if not 0.0 <= age <= 1.0 or min(values) < 0:
                raise ValueError(f"stop {k}: the age must lie in [0, 1] and the value be "
                                 f"≥ 0, got {[age, value]}")
        return stops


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


def build_emitters(emitters: list[EmitterSpec], rings: list[RingsSpec], seed: int
                   ) -> list[Emitter]:
    """Emitters with seeds spawned from the scene seed (one independent stream each)."""
    specs = list(emitters)
    for hierarchy in rings:
        specs.extend(ring_emitters(hierarchy))
    streams = np.random.SeedSequence(seed).spawn(len(specs) + 1)[1:]
    built = []
    for spec, stream in zip(specs, streams, strict=True):
        values = spec.model_dump()
        values["mesh"] = None if spec.mesh is None else load_mesh(spec.mesh)
        built.append(Emitter(**values, seed=int(stream.generate_state(1)[0])))
    return built


def build_life(spec: LifeSpec | None, seed: int, colliders: list[Collider]) -> Life:
    """The life operator of emitted particles (ramps, death, bursts)."""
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
