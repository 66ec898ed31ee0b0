"""The rigid bodies of ``model = "fluid"`` scenes: built from ``[[bodies]]`` and the dynamic
``[[porous]]`` entries, walled in by the tank, sampled for the fluid."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from motes.geometry.keyframes import Keyframes
from motes.geometry.mesh import load_mesh
from motes.porous import PorousBody
from motes.rigid import Ball, Body, Box, Cylinder, MeshShape, RigidBodies, Shape, Wall
from motes.rigid.rotation import euler_quaternion
from motes.scene.fluid.body_spec import BodySpec
from motes.scene.fluid.schema import FluidScene, obstacle_name

__all__ = ["SceneBodies", "body_shape", "scene_bodies"]


def body_shape(spec: BodySpec, dim: int) -> Shape:
    """The shape of a ``[[bodies]]`` entry, about its centre of mass."""
    if spec.shape == "box":
        assert spec.size is not None
        return Box(tuple(spec.size))
    if spec.shape == "sphere":
        assert spec.radius is not None
        return Ball(spec.radius, dim=dim)
    if spec.shape == "cylinder":
        assert spec.radius is not None and spec.height is not None
        return Cylinder(spec.radius, spec.height)
    assert spec.mesh is not None
    mesh = load_mesh(Path(spec.mesh)).placed(spec.scale, [0.0, 0.0, 0.0])
    return MeshShape(mesh)


def _orientation(spec: BodySpec, dim: int) -> NDArray[np.float64]:
    turn = spec.orientation
    if dim == 2:
        return np.array([np.radians(float(turn or 0.0))])  # type: ignore[arg-type]
    if turn is None:
        return np.array([1.0, 0.0, 0.0, 0.0])
    values = np.asarray(turn, dtype=np.float64)
    return euler_quaternion(values) if len(values) == 3 else values / np.linalg.norm(values)


def tank_walls(scene: FluidScene) -> list[Wall]:
    """The container's faces as walls bodies stay inside (the top left out when open)."""
    if scene.container is None:
        return []
    walls = []
    for axis in range(scene.dim):
        normal = np.eye(scene.dim)[axis]
        walls.append(Wall.make(scene.container.lower, normal))
        if not (axis == scene.dim - 1 and scene.container.open_top):
            walls.append(Wall.make(scene.container.upper, -normal))
    return walls


@dataclass(frozen=True)
class SceneBodies:
    """The scene's bodies as one model, and their samples for the fluid's boundary.

    ``carried`` pairs each dynamic porous body (its index among the porous bodies) with
    its rigid body, which comes after the ``[[bodies]]`` and has no samples of its own:
    the fluid sees it through the porous body's.
    """

    model: RigidBodies
    samples: list[NDArray[np.float64]]
    volumes: list[NDArray[np.float64]]
    carried: list[tuple[int, int]]

    def placed(self) -> list[NDArray[np.float64]]:
        """Each body's samples where it starts, in the world, (m_k, d)."""
        return [np.asarray(self.model.position[k] + rest @ self.model.rotation(k).T)
                for k, rest in enumerate(self.samples)]

    def keep(self, points: NDArray[np.float64], spacing: float) -> NDArray[np.bool_]:
        """Which fluid points lie outside every body and a spacing or more from its
        samples, as fluid starts against the tank's walls: fluid overlapping a body at
        the start would be thrown out of it at the first step. (Where the fluid's lattice
        and a body's do not line up, that leaves a gap of under a spacing, which the
        fluid closes.)"""
        keep = np.ones(len(points), dtype=bool)
        bodies = self.model
        for k, (body, placed) in enumerate(zip(bodies.bodies, self.placed(), strict=True)):
            if not len(placed):
                continue  # a porous body's: the fluid keeps off its own samples
            assert body.shape is not None
            local = (points - bodies.position[k]) @ bodies.rotation(k)
            phi, _ = body.shape.distance(local)
            near, _ = cKDTree(placed).query(points, distance_upper_bound=spacing * (1 - 1e-9))
            keep &= (phi > 0) & ~np.isfinite(near)
        return keep


def _carried(scene: FluidScene, porous: list[PorousBody]
             ) -> list[tuple[int, str, PorousBody, Body]]:
    """Each dynamic porous body, its name and its rigid body: a box around its lattice
    at its dry density (whose mass properties the soaking coupling takes over)."""
    found = []
    for j, (spec, body) in enumerate(zip(scene.porous, porous, strict=True)):
        if not spec.dynamic:
            continue
        name = spec.name or f"sponge{j}"
        rest = body.rest_position
        size = tuple(float(v) for v in np.ptp(rest, axis=0) + body.spacing)
        rigid = Body.of(Box(size), density=body.material.solid_density, name=name,
                        friction=spec.friction, color=tuple(body.material.dry_color))
        found.append((j, name, body, rigid))
    return found


_OBSTACLE_COLOR = (0.62, 0.64, 0.68)
"""The grey of obstacles' samples where they are drawn."""


def _obstacles(scene: FluidScene) -> list[tuple[Body, list[float]]]:
    """Every ``[[spheres]]`` entry and every ``[[meshes]]`` entry that moves, as a body that is
    not dynamic (fixed, or carried along its ``motion``), and where its centre starts.

    Nothing pushes such a body, so its mass is never used; it is given the water's density.
    A moving mesh must be closed (its samples are the lattice cells inside it)."""
    found = []
    density = scene.fluid.rest_density
    for k, sphere in enumerate(scene.spheres):
        path = Keyframes(sphere.motion) if sphere.motion is not None else None
        found.append((Body.of(Ball(sphere.radius, dim=scene.dim), density=density,
                              name=obstacle_name("sphere", k), dynamic=False, path=path,
                              color=_OBSTACLE_COLOR), list(sphere.center)))
    for k, spec in enumerate(scene.meshes):
        if spec.motion is None:
            continue  # a static mesh is a surface of boundary samples (it may be open)
        shape = MeshShape(load_mesh(spec.path).placed(spec.scale, spec.offset))
        found.append((Body.of(shape, density=density, name=obstacle_name("mesh", k),
                              dynamic=False, path=Keyframes(spec.motion),
                              color=_OBSTACLE_COLOR), [float(v) for v in shape.offset]))
    return found


def scene_bodies(scene: FluidScene, gravity: NDArray[np.float64],
                 porous: list[PorousBody] | None = None) -> SceneBodies | None:
    """The ``[[bodies]]`` of a scene, its obstacles (bodies that are not dynamic) and its
    dynamic porous bodies as one :class:`RigidBodies` (None when it has none of them)."""
    carried = _carried(scene, porous or [])
    obstacles = _obstacles(scene)
    if not scene.bodies and not obstacles and not carried:
        return None
    dim, spacing = scene.dim, scene.fluid.spacing
    bodies, samples, volumes = [], [], []
    for spec in scene.bodies:
        bodies.append(Body.of(body_shape(spec, dim), density=spec.density, mass=spec.mass,
                              name=spec.name, restitution=spec.restitution,
                              friction=spec.friction, dynamic=spec.dynamic,
                              release=spec.release,
                              path=Keyframes(spec.motion) if spec.motion is not None else None,
                              color=tuple(spec.color)))
    bodies += [body for body, _ in obstacles]
    for solid in bodies:
        assert solid.shape is not None
        rest, volume = solid.shape.samples(spacing)
        samples.append(rest)
        volumes.append(np.full(len(rest), volume))
    still = np.zeros(1 if dim == 2 else 3)
    spin = [np.atleast_1d(np.asarray(s.angular_velocity or 0.0, dtype=np.float64))
            for s in scene.bodies] + [still] * len(obstacles)
    positions = [list(s.position) for s in scene.bodies] + [at for _, at in obstacles]
    upright = np.zeros(1) if dim == 2 else np.array([1.0, 0.0, 0.0, 0.0])
    orientations = [_orientation(s, dim) for s in scene.bodies] + [upright] * len(obstacles)
    velocities = ([s.velocity or [0.0] * dim for s in scene.bodies]
                  + [[0.0] * dim] * len(obstacles))
    for j, _, sponge, rigid in carried:
        rest = sponge.rest_position
        bodies.append(rigid)
        positions.append(list(0.5 * (rest.min(axis=0) + rest.max(axis=0))))
        orientations.append(np.zeros(1) if dim == 2 else np.array([1.0, 0.0, 0.0, 0.0]))
        velocities.append(scene.porous[j].velocity or [0.0] * dim)
        spin.append(np.zeros(1))
        samples.append(np.zeros((0, dim)))
        volumes.append(np.zeros(0))
    model = RigidBodies(
        bodies, positions, orientation=np.array(orientations), velocity=velocities,
        angular_velocity=np.array([np.resize(w, 3 if dim == 3 else 1) for w in spin]),
        gravity=gravity, max_step=scene.simulation.max_step, samples=samples,
        sample_volume=volumes, sample_spacing=spacing, walls=tank_walls(scene), name="bodies")
    first = len(scene.bodies) + len(obstacles)
    return SceneBodies(model=model, samples=samples, volumes=volumes,
                       carried=[(j, first + i) for i, (j, *_) in enumerate(carried)])
