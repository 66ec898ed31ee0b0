"""Colliders: planes, spheres and axis-aligned boxes with restitution and Coulomb friction.

Collisions are discontinuous, so they run between ODE steps on the particles' stored
state, never inside a derivative evaluation (Witkin & Baraff, *Particle System
Dynamics*, "Collisions"). The shared response is documented in
:func:`motes.contact._kernels._respond`.

How to add a collider
---------------------
Write a keyword-only dataclass with ``restitution`` and ``friction`` and a method
``apply(position, velocity, gravity_step) -> int`` (``gravity_step`` is the speed gravity
adds in one step, m/s, which sets the resting-contact threshold) that resolves every penetrating
particle in place (a Numba kernel calling the shared response) and returns the number
of contacts, and ``distance(position) -> ndarray`` giving the signed distance (negative
inside the solid) for tests and diagnostics.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from motes.contact import _kernels as kernels

__all__ = ["Box", "Collider", "Plane", "Sphere"]


@runtime_checkable
class Collider(Protocol):
    """Resolves contacts of particles with a fixed shape."""

    @property
    def restitution(self) -> float:
        """Coefficient of restitution in [0, 1]."""

    @property
    def friction(self) -> float:
        """Coulomb friction coefficient ≥ 0."""

    def apply(
        self, position: NDArray[np.float64], velocity: NDArray[np.float64], gravity_step: float
    ) -> int:
        """Resolve contacts in place; return how many particles were in contact."""

    def distance(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """Signed distance to the allowed region's boundary, shape (n,); < 0 is inside."""


def _check_material(restitution: float, friction: float) -> None:
    if not 0.0 <= restitution <= 1.0:
        raise ValueError(f"restitution must be in [0, 1], got {restitution}")
    if not friction >= 0.0:
        raise ValueError(f"friction must be ≥ 0, got {friction}")


def _vector(values: Sequence[float], name: str) -> NDArray[np.float64]:
    array = np.asarray(values, dtype=np.float64)
    if array.ndim != 1 or array.shape[0] not in (2, 3) or not np.isfinite(array).all():
        raise ValueError(f"{name} must be 2 or 3 finite numbers, got {values}")
    return array


def _check_dim(vector: NDArray[np.float64], position: NDArray[np.float64]) -> None:
    if vector.shape[0] != position.shape[1]:
        raise ValueError(
            f"collider is {vector.shape[0]}-D but the particles are {position.shape[1]}-D"
        )


@dataclass(frozen=True, kw_only=True)
class Plane:
    """The half-space ``(x − point)·normal ≥ 0``; particles stay on the normal's side.

    Parameters
    ----------
    point : sequence of float
        A point on the plane, m.
    normal : sequence of float
        Direction into the allowed side; normalised here.
    restitution : float
        Coefficient of restitution ``e`` in [0, 1].
    friction : float
        Coulomb friction coefficient ``μ`` ≥ 0.
    """

    point: Sequence[float]
    normal: Sequence[float]
    restitution: float = 0.5
    friction: float = 0.0
    _point: NDArray[np.float64] = field(init=False, repr=False)
    _normal: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        _check_material(self.restitution, self.friction)
        point, normal = _vector(self.point, "plane point"), _vector(self.normal, "plane normal")
        length = float(np.linalg.norm(normal))
        if point.shape != normal.shape or length == 0.0:
            raise ValueError("plane point and normal must have one dimension and normal ≠ 0")
        object.__setattr__(self, "_point", point)
        object.__setattr__(self, "_normal", normal / length)

    def apply(
        self, position: NDArray[np.float64], velocity: NDArray[np.float64], gravity_step: float
    ) -> int:
        _check_dim(self._normal, position)
        return int(kernels.collide_plane(
            position, velocity, self._point, self._normal,
            float(self.restitution), float(self.friction), float(gravity_step),
        ))

    def distance(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.asarray((position - self._point) @ self._normal)


@dataclass(frozen=True, kw_only=True)
class Sphere:
    """A solid ball (particles stay outside) or, with ``inside=True``, a spherical container.

    Parameters
    ----------
    center : sequence of float
    radius : float
        > 0, m.
    inside : bool
        Keep particles inside instead of outside.
    restitution, friction : float
        As for :class:`Plane`.
    """

    center: Sequence[float]
    radius: float
    inside: bool = False
    restitution: float = 0.5
    friction: float = 0.0
    _center: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        _check_material(self.restitution, self.friction)
        if not self.radius > 0:
            raise ValueError(f"sphere radius must be > 0, got {self.radius}")
        object.__setattr__(self, "_center", _vector(self.center, "sphere center"))

    def apply(
        self, position: NDArray[np.float64], velocity: NDArray[np.float64], gravity_step: float
    ) -> int:
        _check_dim(self._center, position)
        return int(kernels.collide_sphere(
            position, velocity, self._center, float(self.radius), bool(self.inside),
            float(self.restitution), float(self.friction), float(gravity_step),
        ))

    def distance(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        r = np.linalg.norm(position - self._center, axis=1)
        return np.asarray(self.radius - r if self.inside else r - self.radius)


@dataclass(frozen=True, kw_only=True)
class Box:
    """An axis-aligned box: a container (``inside=True``, for fluids) or a solid obstacle.

    Parameters
    ----------
    lower, upper : sequence of float
        Opposite corners, ``lower < upper`` on every axis, m.
    inside : bool
        Keep particles inside the box (default) or outside it.
    restitution, friction : float
        As for :class:`Plane`.
    """

    lower: Sequence[float]
    upper: Sequence[float]
    inside: bool = True
    restitution: float = 0.5
    friction: float = 0.0
    _lower: NDArray[np.float64] = field(init=False, repr=False)
    _upper: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        _check_material(self.restitution, self.friction)
        lower, upper = _vector(self.lower, "box lower"), _vector(self.upper, "box upper")
        if lower.shape != upper.shape or np.any(lower >= upper):
            raise ValueError(f"box lower {self.lower} must be below upper {self.upper}")
        object.__setattr__(self, "_lower", lower)
        object.__setattr__(self, "_upper", upper)

    def apply(
        self, position: NDArray[np.float64], velocity: NDArray[np.float64], gravity_step: float
    ) -> int:
        _check_dim(self._lower, position)
        return int(kernels.collide_box(
            position, velocity, self._lower, self._upper, bool(self.inside),
            float(self.restitution), float(self.friction), float(gravity_step),
        ))

    def distance(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        to_walls = np.minimum(position - self._lower, self._upper - position)
        if self.inside:
            return np.asarray(to_walls.min(axis=1))
        outside = np.maximum(-to_walls, 0.0)
        exterior = np.linalg.norm(outside, axis=1)
        interior = -to_walls.min(axis=1)
        return np.asarray(np.where(np.any(to_walls <= 0, axis=1), exterior, interior))
