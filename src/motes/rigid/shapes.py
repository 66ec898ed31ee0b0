"""The shapes of rigid bodies: mass properties, the samples a fluid sees, and what contacts
need (hull points and a signed distance), all in the body's own frame about its centre of
mass.

How to add a shape
------------------
Write a frozen dataclass with ``dim`` and the six methods of :class:`Shape`, and add it to
:data:`SHAPES`. Contacts use the hull points (with the ``margin`` around each: a sphere is
its centre with a margin of its radius) against walls and other bodies' signed distance;
:meth:`Shape.distance` may be the distance to the convex hull (meshes), so concave
pockets do not catch other bodies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

from motes.geometry.mesh import TriangleMesh, inside
from motes.geometry.primitives import box_mesh, cylinder_mesh, sphere_mesh
from motes.geometry.shell import lattice_shell
from motes.rigid import mass
from motes.rigid.mass import MassProperties

__all__ = ["LAYERS", "ROUNDING", "SHAPES", "Ball", "Box", "Cylinder", "MeshShape", "Shape",
           "Shifted"]

LAYERS = 2
"""Cells deep a body's boundary samples are: the kernel's reach (two spacings), so fluid
against a face reads its rest density as against more fluid."""

ROUNDING = 0.01
"""Radius of the rounding of a box's edges and a cylinder's rims, as a fraction of the
shortest edge: a tenth of a millimetre on a 1 cm box, out of sight, and what keeps stacks
of flush boxes standing (see :meth:`Box.hull`)."""


class Shape(Protocol):
    """What a rigid body's shape provides (body frame, centred on the centre of mass)."""

    @property
    def dim(self) -> int:
        """Spatial dimension, 2 or 3."""

    def properties(self, density: float) -> MassProperties:
        """Mass, inertia and volume at uniform ``density`` (kg/m^d)."""

    def samples(self, spacing: float) -> tuple[NDArray[np.float64], float]:
        """Boundary samples: the outer :data:`LAYERS` layers of the lattice cells of about
        ``spacing`` filling the shape (:func:`motes.geometry.shell.lattice_shell`), (m, d),
        and each one's volume, m^d."""

    def hull(self) -> tuple[NDArray[np.float64], float]:
        """Contact points (h, d) and the margin around each, m."""

    def distance(self, points: NDArray[np.float64], toward: NDArray[np.float64] | None = None
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Signed distance (n,) of body-frame points (n, d), m (< 0 inside), and the unit
        outward normal (n, d) there; where two faces are equally near (a point on an edge)
        the face facing ``toward`` (d,), the other body's centre, is taken."""

    def reach(self) -> float:
        """Radius of a ball about the centre of mass holding the whole shape, m."""

    def surface(self) -> TriangleMesh | None:
        """Its closed outward triangle mesh for drawing and export (3-D; None in 2-D)."""


@dataclass(frozen=True)
class Box:
    """A box of edge lengths ``size`` (2 or 3 of them), m."""

    size: tuple[float, ...]
    dim: int = field(init=False)

    def __post_init__(self) -> None:
        if len(self.size) not in (2, 3) or min(self.size) <= 0:
            raise ValueError(f"a box needs 2 or 3 positive edge lengths, got {list(self.size)}")
        object.__setattr__(self, "dim", len(self.size))

    def properties(self, density: float) -> MassProperties:
        return mass.box(self.size, density)

    def samples(self, spacing: float) -> tuple[NDArray[np.float64], float]:
        half = 0.5 * np.asarray(self.size)
        return lattice_shell(lambda p: np.ones(len(p), dtype=bool), -half, half, spacing,
                             LAYERS)

    def hull(self) -> tuple[NDArray[np.float64], float]:
        # The corners of a box with edges rounded by ROUNDING of the shortest: each corner
        # point moved in along every axis, with that margin. Corner on another box's
        # coincident edge (boxes stacked flush) then lies strictly on one of its faces.
        margin = ROUNDING * min(self.size)
        half = 0.5 * np.asarray(self.size) - margin
        signs = np.array(np.meshgrid(*[[-1.0, 1.0]] * self.dim, indexing="ij"))
        return signs.reshape(self.dim, -1).T * half, margin

    def distance(self, points: NDArray[np.float64], toward: NDArray[np.float64] | None = None
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        half = 0.5 * np.asarray(self.size)
        q = np.abs(points) - half
        outside = np.maximum(q, 0.0)
        length = np.linalg.norm(outside, axis=1)
        inside = np.minimum(q.max(axis=1), 0.0)
        phi = length + inside
        # Outside: along the nearest point's offset; inside: the nearest face's normal,
        # ties (a corner of another box on this one's edge) broken towards ``toward``.
        tied = q >= q.max(axis=1, keepdims=True) - 1e-9 * float(half.max())
        lean = np.abs(toward) if toward is not None else np.zeros(self.dim)
        face = np.where(tied, lean + 1.0, 0.0).argmax(axis=1)
        normal = np.where((length > 0)[:, None], outside / np.maximum(length, 1e-300)[:, None],
                          np.eye(self.dim)[face])
        return phi, normal * np.where(points < 0, -1.0, 1.0)

    def reach(self) -> float:
        return 0.5 * float(np.linalg.norm(self.size))

    def surface(self) -> TriangleMesh | None:
        return box_mesh(self.size) if self.dim == 3 else None


@dataclass(frozen=True)
class Ball:
    """A ball (3-D) or disc (2-D) of ``radius``, m."""

    radius: float
    dim: int = 3

    def __post_init__(self) -> None:
        if not self.radius > 0 or self.dim not in (2, 3):
            raise ValueError(f"a ball needs a radius > 0 and dim 2 or 3, got {self.radius}")

    def properties(self, density: float) -> MassProperties:
        return mass.sphere(self.radius, density, dim=self.dim)

    def samples(self, spacing: float) -> tuple[NDArray[np.float64], float]:
        reach = np.full(self.dim, self.radius)
        return lattice_shell(lambda p: np.linalg.norm(p, axis=1) < self.radius, -reach, reach,
                             spacing, LAYERS)

    def hull(self) -> tuple[NDArray[np.float64], float]:
        return np.zeros((1, self.dim)), self.radius

    def distance(self, points: NDArray[np.float64], toward: NDArray[np.float64] | None = None
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        length = np.linalg.norm(points, axis=1)
        normal = np.where((length > 0)[:, None], points / np.maximum(length, 1e-300)[:, None],
                          np.eye(self.dim)[-1])
        return length - self.radius, normal

    def reach(self) -> float:
        return self.radius

    def surface(self) -> TriangleMesh | None:
        return sphere_mesh(self.radius) if self.dim == 3 else None


@dataclass(frozen=True)
class Cylinder:
    """A solid cylinder along the body's z axis, of ``radius`` and ``height``, m (3-D)."""

    radius: float
    height: float
    dim: int = field(default=3, init=False)
    rim_points: int = 16

    def __post_init__(self) -> None:
        if not (self.radius > 0 and self.height > 0):
            raise ValueError("a cylinder needs radius and height > 0")

    def properties(self, density: float) -> MassProperties:
        return mass.cylinder(self.radius, self.height, density)

    def samples(self, spacing: float) -> tuple[NDArray[np.float64], float]:
        reach = np.array([self.radius, self.radius, 0.5 * self.height])
        return lattice_shell(lambda p: np.linalg.norm(p[:, :2], axis=1) < self.radius,
                             -reach, reach, spacing, LAYERS)

    def hull(self) -> tuple[NDArray[np.float64], float]:
        margin = ROUNDING * min(self.radius, self.height)  # rounded rims, as a box's edges
        angle = 2 * math.pi * np.arange(self.rim_points) / self.rim_points
        ring = (self.radius - margin) * np.column_stack([np.cos(angle), np.sin(angle)])
        rims = [np.column_stack([ring, np.full(len(ring), z)])
                for z in (margin - 0.5 * self.height, 0.5 * self.height - margin)]
        return np.concatenate(rims), margin

    def distance(self, points: NDArray[np.float64], toward: NDArray[np.float64] | None = None
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        rho = np.linalg.norm(points[:, :2], axis=1)
        radial = np.where((rho > 0)[:, None], points[:, :2] / np.maximum(rho, 1e-300)[:, None],
                          np.array([1.0, 0.0]))
        d = np.column_stack([rho - self.radius, np.abs(points[:, 2]) - 0.5 * self.height])
        outside = np.maximum(d, 0.0)
        length = np.linalg.norm(outside, axis=1)
        phi = length + np.minimum(d.max(axis=1), 0.0)
        side = np.column_stack([radial, np.zeros(len(points))])
        cap = np.zeros_like(points)
        cap[:, 2] = np.where(points[:, 2] < 0, -1.0, 1.0)
        mixed = (outside[:, :1] * side + outside[:, 1:] * cap) / np.maximum(length, 1e-300)[:, None]
        nearest = np.where((d[:, 0] > d[:, 1])[:, None], side, cap)
        return phi, np.where((length > 0)[:, None], mixed, nearest)

    def reach(self) -> float:
        return math.hypot(self.radius, 0.5 * self.height)

    def surface(self) -> TriangleMesh | None:
        return cylinder_mesh(self.radius, self.height)


@dataclass(frozen=True)
class MeshShape:
    """A closed, outward-oriented triangle mesh (3-D), moved so its centre of mass (at
    uniform density) is the origin. Contacts use its convex hull."""

    mesh: TriangleMesh
    dim: int = field(default=3, init=False)
    offset: NDArray[np.float64] = field(init=False, repr=False)
    planes: NDArray[np.float64] = field(init=False, repr=False)
    corners: NDArray[np.float64] = field(init=False, repr=False)
    """The hull's vertices (k, 3), m: the contact points, found once (Qhull took 8 ms of
    every step of a three-body dam break when asked each time)."""

    def __post_init__(self) -> None:
        center = mass.mesh(self.mesh, 1.0).center
        centred = TriangleMesh(vertices=self.mesh.vertices - center,
                               triangles=self.mesh.triangles)
        object.__setattr__(self, "mesh", centred)
        object.__setattr__(self, "offset", center)
        hull = ConvexHull(centred.vertices)
        object.__setattr__(self, "planes", hull.equations)  # n·x + c ≤ 0 inside
        object.__setattr__(self, "corners", np.asarray(centred.vertices[hull.vertices]))

    def properties(self, density: float) -> MassProperties:
        return mass.mesh(self.mesh, density)

    def samples(self, spacing: float) -> tuple[NDArray[np.float64], float]:
        vertices = self.mesh.vertices
        return lattice_shell(lambda p: inside(self.mesh, p), vertices.min(axis=0),
                             vertices.max(axis=0), spacing, LAYERS)

    def hull(self) -> tuple[NDArray[np.float64], float]:
        return self.corners, 0.0

    def distance(self, points: NDArray[np.float64], toward: NDArray[np.float64] | None = None
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        # The largest plane distance: exact inside the hull and on its faces' sides, an
        # underestimate near its edges outside (enough to find contacts).
        heights = points @ self.planes[:, :3].T + self.planes[:, 3]
        nearest = heights.argmax(axis=1)
        return heights[np.arange(len(points)), nearest], self.planes[nearest, :3]

    def reach(self) -> float:
        return float(np.linalg.norm(self.mesh.vertices, axis=1).max())

    def surface(self) -> TriangleMesh | None:
        return self.mesh


@dataclass(frozen=True)
class Shifted:
    """A shape whose own centre sits at ``offset`` (d,) from the body's centre of mass, m:
    a body of uneven density (a sponge wet on one side). Its mass properties are the
    body's business (uniform ``density`` gives the base shape's, about its own centre)."""

    base: Shape
    offset: tuple[float, ...]

    @property
    def dim(self) -> int:
        return self.base.dim

    def properties(self, density: float) -> MassProperties:
        return self.base.properties(density)

    def samples(self, spacing: float) -> tuple[NDArray[np.float64], float]:
        points, volume = self.base.samples(spacing)
        return points + np.asarray(self.offset), volume

    def hull(self) -> tuple[NDArray[np.float64], float]:
        points, margin = self.base.hull()
        return points + np.asarray(self.offset), margin

    def distance(self, points: NDArray[np.float64], toward: NDArray[np.float64] | None = None
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        offset = np.asarray(self.offset)
        return self.base.distance(points - offset, None if toward is None else toward - offset)

    def reach(self) -> float:
        return self.base.reach() + float(np.linalg.norm(self.offset))

    def surface(self) -> TriangleMesh | None:
        base = self.base.surface()
        if base is None:
            return None
        return TriangleMesh(vertices=base.vertices + np.asarray(self.offset),
                            triangles=base.triangles)


SHAPES: dict[str, type] = {"box": Box, "sphere": Ball, "cylinder": Cylinder, "mesh": MeshShape}
"""Shape kinds by their scene name."""
