"""``[[bodies]]`` of ``model = "fluid"`` scenes: rigid bodies that float, sink, tumble and
push the water (see :class:`motes.rigid.RigidBodies`)."""

from __future__ import annotations

import itertools
from typing import Annotated, ClassVar, Literal

from pydantic import Field, model_validator

from motes.scene.common import Color, NonNegative, Positive, Strict, Unit, Vector

__all__ = ["BodySpec"]

_KEYS = {"box": ("size",), "sphere": ("radius",), "cylinder": ("radius", "height"),
         "mesh": ("mesh",)}
"""The size keys each shape takes (and no other)."""


class BodySpec(Strict):
    """``[[bodies]]``: a rigid body of uniform density. It floats, sinks, tumbles, collides
    with the tank, the floor and the other bodies, and is pushed by the water as it
    pushes it (Akinci et al. 2012). Each body is its own group ``models/<name>/`` in
    ``run.h5`` (``pose``, ``velocity``, its samples) and has ``<name>_mass`` and
    ``<name>_height`` columns in ``diagnostics.csv``."""

    vector_fields: ClassVar[tuple[str, ...]] = ("position", "velocity")
    name: Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]{0,63}$")]
    """Its name in run.h5 and diagnostics.csv (letters, digits, underscores)."""
    shape: Literal["box", "sphere", "cylinder", "mesh"]
    """``box`` (``size``), ``sphere`` (``radius``; a disc in 2-D), ``cylinder`` (``radius``,
    ``height``, along its z axis; 3-D) or ``mesh`` (a closed OBJ or PLY file; 3-D)."""
    size: list[Positive] | None = None
    """A box's edge lengths, m (2 or 3, as ``dim``)."""
    radius: Positive | None = None
    """A sphere's or cylinder's radius, m."""
    height: Positive | None = None
    """A cylinder's height, m."""
    mesh: str | None = None
    """A closed, outward-oriented triangle mesh (relative paths: from the scene file); its
    mass properties come from the polyhedral integrals, its contacts from its convex hull."""
    scale: Positive = 1.0
    """Mesh scale factor."""
    density: Positive | None = None
    """kg/m³ (kg/m² in 2-D); give this or ``mass``."""
    mass: Positive | None = None
    """Total mass, kg (kg/m in 2-D); give this or ``density``."""
    position: Vector
    """Its centre of mass, m."""
    orientation: float | list[float] | None = None
    """2-D: an angle, degrees. 3-D: Euler angles ``[x, y, z]`` in degrees, applied about the
    fixed axes in that order (Blender's XYZ), or a unit quaternion ``[w, x, y, z]``."""
    velocity: Vector | None = None
    """Initial velocity, m/s."""
    angular_velocity: float | list[float] | None = None
    """Initial angular velocity, rad/s (2-D: a number; 3-D: a vector in the world frame)."""
    dynamic: bool = True
    """False: the body is not pushed — held where it is, or carried along ``motion``."""
    release: NonNegative = 0.0
    """A dynamic body is held where it is placed until this time, s, and then let go (an
    experiment's start: the water around it at rest first)."""
    motion: list[tuple[float, list[float]]] | None = None
    """For a body that is not dynamic: keyframes ``[t, [dx, dy(, dz)]]`` (s, m) of its
    offset from ``position``, linear between keys, held outside them."""
    restitution: Unit = 0.0
    """Coefficient of restitution in contacts (two bodies: the larger of theirs)."""
    friction: NonNegative = 0.5
    """Coulomb friction coefficient (two bodies: the geometric mean of theirs)."""
    color: Color = Field(default_factory=lambda: [0.6, 0.42, 0.25])
    """Colour of its samples when drawn."""

    @model_validator(mode="after")
    def _shape_keys(self) -> BodySpec:
        wanted = _KEYS[self.shape]
        for key in wanted:
            if getattr(self, key) is None:
                raise ValueError(f"a {self.shape} body needs {key}")
        for key in ("size", "radius", "height", "mesh"):
            if key not in wanted and getattr(self, key) is not None:
                raise ValueError(f"a {self.shape} body takes no {key} (it takes "
                                 f"{', '.join(wanted)})")
        if (self.density is None) == (self.mass is None):
            raise ValueError("give the body's density or its mass, one of them")
        if self.motion is not None and self.dynamic:
            raise ValueError("motion moves a body that is not dynamic: set dynamic = false")
        if self.release > 0 and not self.dynamic:
            raise ValueError("release lets a dynamic body go: a body that is not dynamic "
                             "is never let go")
        if self.motion is not None and any(b[0] <= a[0]
                                           for a, b in itertools.pairwise(self.motion)):
            raise ValueError("motion times must increase strictly")
        return self

    def check(self, dim: int) -> None:
        """What depends on the scene's dimension (raises ValueError)."""
        if self.shape in ("cylinder", "mesh") and dim != 3:
            raise ValueError(f"a {self.shape} body needs dim = 3")
        if self.size is not None and len(self.size) != dim:
            raise ValueError(f"size must have {dim} components (dim = {dim})")
        turn = self.orientation
        if turn is not None:
            count = 1 if isinstance(turn, float | int) else len(turn)
            if (dim == 2 and count != 1) or (dim == 3 and count not in (3, 4)):
                raise ValueError("orientation must be an angle in 2-D, and Euler angles "
                                 "[x, y, z] or a quaternion [w, x, y, z] in 3-D")
            if count == 4 and not any(turn):  # type: ignore[arg-type]
                raise ValueError("orientation: a quaternion must not be zero")
        spin = self.angular_velocity
        if spin is not None:
            count = 1 if isinstance(spin, float | int) else len(spin)
            if count != (1 if dim == 2 else 3):
                raise ValueError(f"angular_velocity must have {1 if dim == 2 else 3} "
                                 f"component(s) in {dim}-D")
        if self.motion is not None and any(len(offset) != dim for _, offset in self.motion):
            raise ValueError(f"motion offsets must have {dim} components (dim = {dim})")
