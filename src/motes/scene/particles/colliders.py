"""``[[colliders]]`` of a particle scene: shapes that check and build themselves, and say
what to draw and frame."""

from __future__ import annotations

from itertools import product
from typing import TYPE_CHECKING, Annotated, ClassVar, Literal, Union

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from motes.contact.colliders import Box, Collider, Plane, Sphere
from motes.scene.common import NonNegative, Positive, Strict, Unit, Vector

__all__ = ["COLLIDERS", "ColliderSpec", "ColliderSpecBase"]


class ColliderSpecBase(Strict):
    """Base of every ``[[colliders]]`` entry."""

    vector_fields: ClassVar[tuple[str, ...]] = ()

    def container(self) -> tuple[list[float], list[float]] | None:
        """(lower, upper) of a box that holds the particles, or None."""
        return None

    def reach(self) -> NDArray[np.float64] | None:
        """Points (k, d) worth framing (a solid obstacle), or None."""
        return None

    def spheres(self, dim: int) -> list[list[float]]:
        """Solid spheres to draw, rows (x, y, z, r)."""
        return []

    def segments(self, dim: int) -> list[list[NDArray[np.float64]]]:
        """Edges to draw, pairs of 3-D points."""
        return []

    def build(self) -> Collider:
        """The collider."""
        raise NotImplementedError


class PlaneSpec(ColliderSpecBase):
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

    @model_validator(mode="after")
    def _normal(self) -> PlaneSpec:
        if not any(self.normal):
            raise ValueError("normal must not be zero")
        return self

    def build(self) -> Collider:
        return Plane(point=self.point, normal=self.normal, restitution=self.restitution,
                     friction=self.friction)


class SphereSpec(ColliderSpecBase):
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

    def reach(self) -> NDArray[np.float64] | None:
        if self.inside:
            return None
        center = np.array(self.center)
        return np.array([center - self.radius, center + self.radius])

    def spheres(self, dim: int) -> list[list[float]]:
        return [] if self.inside else [[*self.center, *([0.0] if dim == 2 else []),
                                        self.radius]]

    def build(self) -> Collider:
        return Sphere(center=self.center, radius=self.radius, inside=self.inside,
                      restitution=self.restitution, friction=self.friction)


class BoxSpec(ColliderSpecBase):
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

    @model_validator(mode="after")
    def _box(self) -> BoxSpec:
        if any(lo >= hi for lo, hi in zip(self.lower, self.upper, strict=False)):
            raise ValueError("lower must be below upper on every axis")
        return self

    def container(self) -> tuple[list[float], list[float]] | None:
        return (self.lower, self.upper) if self.inside else None

    def segments(self, dim: int) -> list[list[NDArray[np.float64]]]:
        lower, upper = np.zeros(3), np.zeros(3)
        lower[:dim], upper[:dim] = self.lower, self.upper
        corners = np.array(list(product(*zip(lower, upper, strict=True))))
        return [[corners[a], corners[b]] for a, b in product(range(len(corners)), repeat=2)
                if a < b and np.count_nonzero(corners[a] != corners[b]) == 1]

    def build(self) -> Collider:
        return Box(lower=self.lower, upper=self.upper, inside=self.inside,
                   restitution=self.restitution, friction=self.friction)


COLLIDERS = (PlaneSpec, SphereSpec, BoxSpec)
"""Every collider type; the ``type`` union below is derived from it."""

if TYPE_CHECKING:
    ColliderSpec = ColliderSpecBase
else:
    ColliderSpec = Annotated[Union[COLLIDERS], Field(discriminator="type")]  # noqa: UP007
