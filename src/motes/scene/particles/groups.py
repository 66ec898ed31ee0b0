"""``[[particles]]`` groups of a particle scene (the contract is
:mod:`motes.scene.particles.group_base`): random boxes, lattices, explicit points, chains,
and the cloth sheets of :mod:`motes.scene.particles.sheets`."""

from __future__ import annotations

from itertools import product
from typing import TYPE_CHECKING, Annotated, ClassVar, Literal, Union

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from motes.cloth import chain_pairs
from motes.forces import DampedSprings
from motes.forces.constraints import Distance, Pin
from motes.scene.common import Color, NonNegative, Positive, Strict, Unit, Vector
from motes.scene.particles.group_base import GroupBase, GroupBuild
from motes.scene.particles.sheets import ClothGroup, MeshClothGroup

__all__ = ["GROUPS", "GroupBase", "GroupBuild", "GroupSpec", "lattice_pairs"]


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


class SpringSettings(Strict):
    """Springs joining a lattice group's neighbours (structural and shear)."""

    stiffness: Positive
    """k_s, N/m."""
    damping: NonNegative = 0.0
    """k_d, kg/s."""


class BoxGroup(GroupBase):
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

    @model_validator(mode="after")
    def _box(self) -> BoxGroup:
        if any(lo >= hi for lo, hi in zip(self.lower, self.upper, strict=False)):
            raise ValueError("lower must be below upper on every axis")
        return self

    def particle_count(self) -> int:
        return self.count

    def add(self, build: GroupBuild) -> None:
        particles, rng = build.particles, build.rng
        dim = particles.dim
        lower, upper = np.array(self.lower), np.array(self.upper)
        position = rng.uniform(lower, upper, (self.count, dim))
        velocity = np.broadcast_to(np.array(self.velocity or [0.0] * dim), (self.count, dim))
        velocity = velocity + rng.normal(0.0, self.speed_spread, (self.count, dim))
        color = np.clip(np.array(self.color) * (
            1.0 + self.color_spread * rng.uniform(-1.0, 1.0, (self.count, 1))), 0.0, 1.0)
        particles.add(position, velocity, self.mass, color=color, radius=self.radius)


class LatticeGroup(GroupBase):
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

    def check(self, dim: int) -> str | None:
        return None if len(self.counts) == dim else f"counts must have {dim} entries"

    def add(self, build: GroupBuild) -> None:
        particles = build.particles
        dim, offset = particles.dim, particles.n
        counts = tuple(self.counts)
        grid = np.stack(np.meshgrid(*[np.arange(n) for n in counts], indexing="ij"), axis=-1)
        local = (grid.reshape(-1, dim) - (np.array(counts) - 1) / 2.0) * self.spacing
        local = local @ _rotation_z(self.rotation, dim).T
        velocity = np.broadcast_to(np.array(self.velocity or [0.0] * dim), local.shape).copy()
        velocity[:, 0] -= self.spin * local[:, 1]
        velocity[:, 1] += self.spin * local[:, 0]
        particles.add(np.array(self.center) + local, velocity, self.mass,
                      color=np.array(self.color), radius=self.radius)
        if self.springs is not None:
            build.lattice_springs.append(DampedSprings.from_positions(
                lattice_pairs(counts) + offset, particles.position,
                stiffness=self.springs.stiffness, damping=self.springs.damping))


class PointsGroup(GroupBase):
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

    @model_validator(mode="after")
    def _velocities(self) -> PointsGroup:
        if self.velocity is not None and len(self.velocity) != len(self.position):
            raise ValueError("velocity needs one entry per position")
        return self

    def particle_count(self) -> int:
        return len(self.position)

    def vectors(self) -> list[tuple[tuple[str | int, ...], list[float]]]:
        return [((key, row), vector) for key in ("position", "velocity")
                for row, vector in enumerate(getattr(self, key) or [])]

    def add(self, build: GroupBuild) -> None:
        position = np.array(self.position, dtype=np.float64)
        given = None if self.velocity is None else np.array(self.velocity, dtype=np.float64)
        build.particles.add(position, given, self.mass, color=np.array(self.color),
                            radius=self.radius)


class ChainGroup(GroupBase):
    """``[[particles]] kind = "chain"``: particles in a line, joined by rods (hard constraints)."""

    constrained: ClassVar[bool] = True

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

    @model_validator(mode="after")
    def _direction(self) -> ChainGroup:
        if not any(self.direction):
            raise ValueError("direction must not be zero")
        return self

    def particle_count(self) -> int:
        return self.links + 1

    def reach(self) -> NDArray[np.float64] | None:
        span = self.links * self.length  # it can swing through a full circle
        return np.array([np.array(self.start) - span, np.array(self.start) + span])

    def add(self, build: GroupBuild) -> None:
        particles = build.particles
        offset = particles.n
        direction = np.array(self.direction, dtype=np.float64)
        direction /= np.linalg.norm(direction)
        steps = np.arange(self.links + 1)[:, None] * self.length
        particles.add(np.array(self.start) + steps * direction, None, self.mass,
                      color=np.array(self.color), radius=self.radius)
        build.constraints.append(Distance(pairs=chain_pairs(self.links + 1) + offset,
                                          lengths=self.length))
        if self.pin_first:
            build.constraints.append(Pin(particle=offset, point=list(self.start)))


GROUPS = (BoxGroup, LatticeGroup, PointsGroup, ClothGroup, ChainGroup, MeshClothGroup)
"""Every group kind; the ``kind`` union below is derived from it."""

if TYPE_CHECKING:
    GroupSpec = GroupBase
else:
    GroupSpec = Annotated[Union[GROUPS], Field(discriminator="kind")]  # noqa: UP007
