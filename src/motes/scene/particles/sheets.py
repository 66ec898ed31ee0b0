"""Cloth groups: sheets of nodes joined by structural, shear and bend springs (Provot
1995), from a grid or from a triangle mesh."""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from motes.cloth import cloth_grid, mesh_springs
from motes.forces import DampedSprings
from motes.geometry.mesh import load_mesh
from motes.scene.common import Color, NonNegative, Positive, Vector
from motes.scene.particles.group_base import GroupBase, GroupBuild

__all__ = ["ClothGroup", "MeshClothGroup"]


def _add_sheet(build: GroupBuild, position: NDArray[np.float64], pinned: NDArray[np.float64],
               group: ClothGroup | MeshClothGroup,
               springs: list[tuple[NDArray[np.int64], float]]) -> None:
    """Add a sheet's nodes and one spring set per (pairs, stiffness) with stiffness > 0."""
    particles = build.particles
    offset = particles.n
    particles.add(position, None, group.mass, color=np.array(group.color),
                  radius=group.radius, pinned=pinned)
    for pairs, stiffness in springs:
        if stiffness > 0 and len(pairs):
            build.sheet_springs.append(DampedSprings.from_positions(
                pairs + offset, particles.position, stiffness=stiffness,
                damping=group.damping))


class ClothGroup(GroupBase):
    """``[[particles]] kind = "cloth"``: a sheet with structural, shear and bend springs."""

    fields: ClassVar[tuple[str, ...]] = ("pinned",)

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

    def check(self, dim: int) -> str | None:
        return None if dim == 3 else "cloth needs dim = 3"

    def add(self, build: GroupBuild) -> None:
        grid = cloth_grid((self.counts[0], self.counts[1]), self.spacing,
                          np.array(self.center), vertical=self.vertical)
        pinned = np.zeros(grid.position.shape[0])
        for i, j in self.pins:
            pinned[grid.index(i, j)] = 1.0
        _add_sheet(build, grid.position, pinned, self,
                   [(grid.structural, self.stiffness), (grid.shear, self.shear_stiffness),
                    (grid.bend, self.bend_stiffness)])


class MeshClothGroup(GroupBase):
    """``[[particles]] kind = "mesh_cloth"``: a triangle mesh's vertices joined by its edges.

    Edges become structural springs and each interior edge a bend spring between the two
    opposite vertices (:func:`motes.cloth.mesh_springs`).
    """

    fields: ClassVar[tuple[str, ...]] = ("pinned",)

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

    @model_validator(mode="after")
    def _pins(self) -> MeshClothGroup:
        if any(p >= self.particle_count() for p in self.pins):
            raise ValueError("pins: vertex index out of range")
        return self

    def particle_count(self) -> int:
        return int(load_mesh(self.mesh).vertices.shape[0])

    def check(self, dim: int) -> str | None:
        return None if dim == 3 else "cloth needs dim = 3"

    def add(self, build: GroupBuild) -> None:
        mesh = load_mesh(self.mesh)
        position = mesh.vertices * self.scale + np.array(self.offset)
        pinned = np.zeros(position.shape[0])
        pinned[self.pins] = 1.0
        edges, bends = mesh_springs(mesh.triangles)
        _add_sheet(build, position, pinned, self,
                   [(edges, self.stiffness), (bends, self.bend_stiffness)])
