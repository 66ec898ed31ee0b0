"""``[[forces]]`` of a particle scene: each spec checks itself and builds its force.

How to add a force to scenes
----------------------------
Subclass :class:`ForceSpecBase` with a ``type: Literal["…"]`` tag and the force's keys,
implement :meth:`ForceSpecBase.build` (the :mod:`motes.forces` object it stands for), set
``spatial = True`` if it needs the neighbour search, and add the class to :data:`FORCES`:
the ``type`` union is derived from it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, ClassVar, Literal, Union

from pydantic import Field, model_validator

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
from motes.scene.common import NonNegative, Positive, Strict, Vector
from motes.state import Particles

__all__ = ["FORCES", "ForceBuild", "ForceSpec", "ForceSpecBase"]


@dataclass(frozen=True)
class ForceBuild:
    """What a force spec may need to build its force: the placed particles (springs take
    rest lengths from them) and the scene seed (gusts, noise)."""

    particles: Particles
    seed: int


class ForceSpecBase(Strict):
    """Base of every ``[[forces]]`` entry."""

    vector_fields: ClassVar[tuple[str, ...]] = ()
    """Keys holding one value per axis."""
    spatial: ClassVar[bool] = False
    """Whether the force needs the neighbour search (pair forces)."""


    def check(self, count: int) -> str | None:
        """What is wrong with the force in a scene of ``count`` particles, or None."""
        return None

    def build(self, build: ForceBuild) -> Force:
        """The force this entry stands for."""
        raise NotImplementedError


class GravitySpec(ForceSpecBase):
    vector_fields: ClassVar[tuple[str, ...]] = ("acceleration",)

    type: Literal["gravity"]
    acceleration: Vector
    """g, m/s² (one component per axis)."""

    def build(self, build: ForceBuild) -> Force:
        return Gravity(acceleration=self.acceleration)


class DragSpec(ForceSpecBase):
    vector_fields: ClassVar[tuple[str, ...]] = ()

    type: Literal["drag"]
    coefficient: NonNegative
    """k_d in f = -k_d v, kg/s."""

    def build(self, build: ForceBuild) -> Force:
        return LinearDrag(coefficient=self.coefficient)


class SpringsSpec(ForceSpecBase):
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

    @model_validator(mode="after")
    def _pairs(self) -> SpringsSpec:
        for index, (a, b) in enumerate(self.pairs):
            if a == b:
                raise ValueError(f"pairs[{index}] joins a particle to itself")
        return self

    def check(self, count: int) -> str | None:
        for index, (a, b) in enumerate(self.pairs):
            if a >= count or b >= count:
                return (f"pairs[{index}] = [{a}, {b}]: index out of range for {count} "
                        "particles")
        return None

    def build(self, build: ForceBuild) -> Force:
        if self.rest_length is None:
            return DampedSprings.from_positions(self.pairs, build.particles.position,
                                                stiffness=self.stiffness, damping=self.damping)
        return DampedSprings(pairs=self.pairs, rest_length=self.rest_length,
                             stiffness=self.stiffness, damping=self.damping)


class LennardJonesSpec(ForceSpecBase):
    """Lennard-Jones pair force between every two particles closer than ``cutoff``."""

    type: Literal["lennard_jones"]
    spatial: ClassVar[bool] = True
    vector_fields: ClassVar[tuple[str, ...]] = ()
    epsilon: Positive = 1.0
    """Well depth ε, J."""
    sigma: Positive = 1.0
    """Zero crossing σ, m (minimum at 2^(1/6) σ)."""
    cutoff: Positive = 2.5
    """Pairs farther apart than this do not interact, m."""
    shift: bool = False
    """Shift the energy to zero at the cutoff."""

    def build(self, build: ForceBuild) -> Force:
        return LennardJones(epsilon=self.epsilon, sigma=self.sigma, cutoff=self.cutoff,
                            shift=self.shift)


class SoftRepulsionSpec(ForceSpecBase):
    """A soft linear repulsion f = k (1 − r/R) between particles closer than ``radius``."""

    type: Literal["soft_repulsion"]
    spatial: ClassVar[bool] = True
    vector_fields: ClassVar[tuple[str, ...]] = ()
    stiffness: Positive
    """k, N: the force at full overlap."""
    radius: Positive
    """Interaction range R, m."""

    def build(self, build: ForceBuild) -> Force:
        return SoftRepulsion(stiffness=self.stiffness, radius=self.radius)


class BuoyancySpec(ForceSpecBase):
    """Lift that fades with normalised age (hot gas rising), for emitted particles."""

    type: Literal["buoyancy"]
    vector_fields: ClassVar[tuple[str, ...]] = ("acceleration",)
    acceleration: Vector
    """Lift at birth, m/s²."""
    cooling: NonNegative = 1.0
    """Exponent of the fade with normalised age."""

    def build(self, build: ForceBuild) -> Force:
        return Buoyancy(acceleration=self.acceleration, cooling=self.cooling)


class CurlNoiseSpec(ForceSpecBase):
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

    def build(self, build: ForceBuild) -> Force:
        return CurlNoise(amplitude=self.amplitude, wavelength=self.wavelength,
                         coefficient=self.coefficient, modes=self.modes,
                         frequency=self.frequency, dim=build.particles.dim, seed=build.seed)


class VortexSpec(ForceSpecBase):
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

    def build(self, build: ForceBuild) -> Force:
        return Vortex(center=self.center, axis=self.axis, angular_speed=self.angular_speed,
                      radius=self.radius, coefficient=self.coefficient)


class AttractorSpec(ForceSpecBase):
    """A softened point attractor (negative strength repels)."""

    type: Literal["attractor"]
    vector_fields: ClassVar[tuple[str, ...]] = ("center",)
    center: Vector
    """The attracting point, m."""
    strength: float
    """s in a = s (c − x)/(|c − x|² + ε²)^{3/2}, m³/s²."""
    softening: Positive = 0.05
    """ε, m."""

    def build(self, build: ForceBuild) -> Force:
        return Attractor(center=self.center, strength=self.strength, softening=self.softening)


class WindSpec(ForceSpecBase):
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

    @model_validator(mode="after")
    def _direction(self) -> WindSpec:
        if not any(self.direction):
            raise ValueError("direction must not be zero")
        return self

    def build(self, build: ForceBuild) -> Force:
        return Wind(direction=self.direction, speed=self.speed, gust=self.gust,
                    gust_period=self.gust_period, coefficient=self.coefficient,
                    seed=build.seed)


FORCES = (GravitySpec, DragSpec, SpringsSpec, LennardJonesSpec, SoftRepulsionSpec,
          BuoyancySpec, CurlNoiseSpec, VortexSpec, AttractorSpec, WindSpec)
"""Every force type; the ``type`` union below is derived from it."""

if TYPE_CHECKING:
    ForceSpec = ForceSpecBase
else:
    ForceSpec = Annotated[Union[FORCES], Field(discriminator="type")]  # noqa: UP007
