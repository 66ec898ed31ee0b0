"""``[[constraints]]`` of a particle scene: hard constraints that check and build
themselves (Witkin 1997's Lagrange multipliers, :mod:`motes.forces.constraints`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, ClassVar, Literal, Union

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from motes.forces.constraints import CircleWire, Constraint, Distance, Pin
from motes.scene.common import NonNegative, Positive, Strict, Vector
from motes.state import Particles

__all__ = ["CONSTRAINTS", "ConstraintSpec", "ConstraintSpecBase", "FeedbackSettings"]


class ConstraintSpecBase(Strict):
    """Base of every ``[[constraints]]`` entry."""

    vector_fields: ClassVar[tuple[str, ...]] = ()


    def particles_used(self) -> list[int]:
        """Indices of the particles the constraint holds."""
        raise NotImplementedError

    def reach(self) -> NDArray[np.float64] | None:
        """Points (k, d) worth framing, or None."""
        return None

    def segments(self, dim: int) -> NDArray[np.float64]:
        """What to draw of the constraint, segments (m, 2, 3) (none by default)."""
        return np.zeros((0, 2, 3))

    def build(self, particles: Particles) -> Constraint:
        """The constraint, for particles placed as they start."""
        raise NotImplementedError


class CircleConstraintSpec(ConstraintSpecBase):
    """``[[constraints]] type = "circle"``: a bead on a circular wire."""

    vector_fields: ClassVar[tuple[str, ...]] = ("center",)
    type: Literal["circle"]
    particle: Annotated[int, Field(ge=0)]
    center: Vector
    radius: Positive
    normal: list[float] | None = Field(None, min_length=3, max_length=3)
    """Axis of the circle (3-D scenes; default z)."""

    def particles_used(self) -> list[int]:
        return [self.particle]

    def reach(self) -> NDArray[np.float64] | None:
        center = np.array(self.center)
        return np.array([center - self.radius, center + self.radius])

    def segments(self, dim: int, count: int = 96) -> NDArray[np.float64]:
        """The wire as line segments (m, 2, 3) to draw."""
        center = np.zeros(3)
        center[:dim] = self.center
        normal = np.array(self.normal if self.normal is not None and dim == 3
                          else (0.0, 0.0, 1.0))
        normal /= np.linalg.norm(normal)
        helper = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        u = np.cross(normal, helper)
        u /= np.linalg.norm(u)
        v = np.cross(normal, u)
        angle = np.linspace(0.0, 2.0 * np.pi, count + 1)
        points = center + self.radius * (np.cos(angle)[:, None] * u + np.sin(angle)[:, None] * v)
        return np.stack([points[:-1], points[1:]], axis=1)

    def build(self, particles: Particles) -> Constraint:
        return CircleWire(particle=self.particle, center=self.center, radius=self.radius,
                          normal=self.normal)


class PinConstraintSpec(ConstraintSpecBase):
    """``[[constraints]] type = "pin"``: a particle held at a point (default: where it starts)."""

    vector_fields: ClassVar[tuple[str, ...]] = ("point",)
    type: Literal["pin"]
    particle: Annotated[int, Field(ge=0)]
    point: Vector | None = None

    def particles_used(self) -> list[int]:
        return [self.particle]

    def build(self, particles: Particles) -> Constraint:
        point = self.point if self.point is not None else particles.position[self.particle]
        return Pin(particle=self.particle, point=list(point))


class DistanceConstraintSpec(ConstraintSpecBase):
    """``[[constraints]] type = "distance"``: rods between particle pairs."""

    vector_fields: ClassVar[tuple[str, ...]] = ()
    type: Literal["distance"]
    pairs: list[Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=2, max_length=2)]]
    lengths: list[Positive] | None = None
    """Default: the starting distances."""

    @model_validator(mode="after")
    def _lengths(self) -> DistanceConstraintSpec:
        if self.lengths is not None and len(self.lengths) != len(self.pairs):
            raise ValueError("lengths needs one entry per pair")
        return self

    def particles_used(self) -> list[int]:
        return [i for pair in self.pairs for i in pair]

    def build(self, particles: Particles) -> Constraint:
        pairs = np.array(self.pairs, dtype=np.int64)
        lengths = self.lengths if self.lengths is not None else np.linalg.norm(
            particles.position[pairs[:, 0]] - particles.position[pairs[:, 1]], axis=1)
        return Distance(pairs=pairs, lengths=lengths)


CONSTRAINTS = (CircleConstraintSpec, PinConstraintSpec, DistanceConstraintSpec)
"""Every constraint type; the ``type`` union below is derived from it."""

if TYPE_CHECKING:
    ConstraintSpec = ConstraintSpecBase
else:
    ConstraintSpec = Annotated[Union[CONSTRAINTS], Field(discriminator="type")]  # noqa: UP007


class FeedbackSettings(Strict):
    """``[constraint_feedback]``: Witkin's drift feedback ``k_s C + k_d Ċ``."""

    stiffness: NonNegative = 1e4
    """k_s, 1/s²."""
    damping: NonNegative = 200.0
    """k_d, 1/s."""
