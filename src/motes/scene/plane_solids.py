"""The solids of a 2-D fluid run as flat meshes in its plane, for its USD stage.

A 2-D movie draws bodies, sponges and moving obstacles by their samples, as particles; a
digital-content tool wants shapes. Each rigid body (box or disc), rigid porous box and
moving disc becomes a convex polygon in the plane z = 0, triangulated as a fan about its
centre, and placed at each frame by its pose (x, y, θ) or its keyframes — the 2-D
counterpart of :mod:`motes.scene.scenery`'s solids. Soft sponges (which deform) and the
static tank stay as their samples and edge curves.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.geometry.keyframes import Keyframes
from motes.geometry.mesh import TriangleMesh
from motes.io.runfile import FrameData, read_frame, run_info
from motes.render.meshes import MeshLayer
from motes.scene.scenery import Solid, paint

__all__ = ["plane_solids"]

DISC_SIDES = 48
"""Sides of the polygon drawn for a disc (its area is 0.3 % short of π r²)."""


def _fan(outline: NDArray[np.float64]) -> TriangleMesh:
    """A convex polygon (k, 2), counter-clockwise, as k triangles about its centroid, in
    the plane z = 0."""
    k = len(outline)
    vertices = np.zeros((k + 1, 3))
    vertices[0, :2] = outline.mean(axis=0)
    vertices[1:, :2] = outline
    ring = np.arange(k)
    triangles = np.column_stack([np.zeros(k, dtype=np.int64), 1 + ring, 1 + (ring + 1) % k])
    return TriangleMesh(vertices=vertices, triangles=triangles)


def _rectangle(lower: Any, upper: Any) -> NDArray[np.float64]:
    (x0, y0), (x1, y1) = lower, upper
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=np.float64)


def _disc(center: Any, radius: float) -> NDArray[np.float64]:
    angle = 2.0 * np.pi * np.arange(DISC_SIDES) / DISC_SIDES
    return np.asarray(center, dtype=np.float64)[:2] + radius * np.column_stack(
        [np.cos(angle), np.sin(angle)])


def _turn(angle: float) -> NDArray[np.float64]:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class _Carried:
    """A rigid porous body's samples at frame 0 (k, 2), m, and its index in the ``porous``
    model's ``body`` column: its outline goes where they go. Its pose will not do: the
    pose is the centre of mass, which moves through the body as water soaks in."""

    body: int
    rest: NDArray[np.float64]


def _rigid_motion(rest: NDArray[np.float64], now: NDArray[np.float64]
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The rotation (2, 2) and translation (2,) taking ``rest`` onto ``now`` (both (k, 2),
    the same points moved rigidly): the least-squares fit of Kabsch (1976), exact here."""
    a, b = rest - rest.mean(axis=0), now - now.mean(axis=0)
    angle = np.arctan2(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]), np.sum(a * b))
    turn = _turn(float(angle))
    return turn, now.mean(axis=0) - rest.mean(axis=0) @ turn.T


def _solids(scene: Any, start: dict[str, Any]) -> list[tuple[Solid, _Carried | None]]:
    from motes.scene.fluid.schema import obstacle_name

    solids: list[tuple[Solid, _Carried | None]] = []
    for spec in scene.bodies:
        outline = (_rectangle(np.multiply(spec.size, -0.5), np.multiply(spec.size, 0.5))
                   if spec.shape == "box" else _disc([0.0, 0.0], spec.radius))
        solids.append((Solid(_fan(outline), posed=spec.name, painted=spec.name,
                             color=tuple(spec.color), name=spec.name), None))
    porous = start.get("porous", {})
    for index, spec in enumerate(scene.porous):
        if spec.mesh is not None or spec.soft is not None:
            continue
        motion = None if spec.motion is None else Keyframes(spec.motion)
        solid = Solid(_fan(_rectangle(spec.lower, spec.upper)), motion=motion,
                      painted="porous", name=f"porous_{index}")
        carried = None
        if spec.dynamic and "body" in porous:
            carried = _Carried(index, porous["position"][porous["body"] == index])
        solids.append((solid, carried))
    for index, spec in enumerate(scene.spheres):
        if spec.motion is not None:  # a static disc is one of the stage's spheres
            solids.append((Solid(_fan(_disc(spec.center, spec.radius)),
                                 motion=Keyframes(spec.motion),
                                 name=obstacle_name("sphere", index)), None))
    return solids


def _layer(solid: Solid, carried: _Carried | None, frame: FrameData) -> MeshLayer:
    xy = solid.mesh.vertices[:, :2]
    pose = frame.models.get(solid.posed or "", {}).get("pose")
    porous = frame.models.get("porous", {})
    if carried is not None and "body" in porous:
        turn, shift = _rigid_motion(carried.rest,
                                    porous["position"][porous["body"] == carried.body])
        xy = xy @ turn.T + shift
    elif pose is not None and len(pose) == 3:
        xy = pose[:2] + xy @ _turn(float(pose[2])).T
    elif solid.motion is not None:
        xy = xy + solid.motion.at(frame.time)[:2]
    colors, gloss = paint(solid, frame, xy)
    vertices = np.column_stack([xy, np.zeros(len(xy))])
    return MeshLayer(vertices, solid.mesh.triangles, colors=colors, gloss=gloss,
                     name=solid.name)


def plane_solids(out: Path) -> Callable[[FrameData], list[MeshLayer]] | None:
    """A 2-D fluid run's solids at a frame, as flat meshes (z = 0) coloured by their nearest
    sample; None for a 3-D run, a run of another kind, or one without such solids."""
    from motes.scene.fluid.schema import FluidScene
    from motes.scene.load import parse_scene

    out = Path(out)
    info = run_info(out)
    if int(info["dim"]) != 2:
        return None
    scene = parse_scene(str(info["scene"]), f"{out}/run.h5").scene
    if not isinstance(scene, FluidScene):
        return None
    solids = _solids(scene, read_frame(out, 0).models)
    if not solids:
        return None
    return lambda frame: [_layer(solid, carried, frame) for solid, carried in solids]
