"""A run's scenery: the surfaces the renderer draws in place of spheres.

From the scene a run stored, :func:`run_scenery` finds what has a surface — the tank (a
tiled floor and the walls behind), the fluid (its reconstructed surface, drawn as water),
cloth (its grid's or mesh's triangles over the nodes), rigid bodies (their shapes'
meshes at each frame's pose), porous bodies and solid meshes (their triangle meshes,
coloured by the nearest sample, so soaked parts look dark and glossy) — and
:meth:`Scenery.layers` turns a frame into :class:`~motes.render.meshes.MeshLayer` s.
:meth:`Scenery.spheres` says which particles and models are still drawn as spheres
(everything without a surface: sparks, boids, loose particles).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from motes.geometry.keyframes import Keyframes
from motes.geometry.mesh import TriangleMesh, load_mesh
from motes.geometry.primitives import sphere_mesh
from motes.io.runfile import FrameData, read_frame, run_info
from motes.render.camera import Camera
from motes.render.meshes import MeshLayer
from motes.render.tank import tank_layer
from motes.rigid.rotation import quaternion_matrix
from motes.surface import SurfaceSettings, reconstruct

__all__ = ["FluidSurface", "Scenery", "Solid", "fluid_surface", "paint", "run_scenery",
           "scenery_factory"]

SHEET_GLOSS = 0.12
"""Highlight strength of dry cloth; a wet one adds up to :data:`WET_GLOSS` with its
saturation."""
WET_GLOSS = 0.5


@dataclass(frozen=True)
class Sheet:
    """Cloth: triangles over nodes that are rows ``first + k`` of a model, or (``model`` =
    None) particles with ids ``first + k``; ``water`` names the model holding their
    saturation, if porous."""

    model: str | None
    first: int
    triangles: NDArray[np.int64]
    water: str | None = None
    water_first: int = 0
    name: str = "cloth"


@dataclass(frozen=True)
class Solid:
    """A rigid or porous body, or a solid mesh: ``mesh`` in its own frame, placed by the
    ``pose`` of model ``posed`` (rigid bodies) or by ``motion`` (a keyframed offset), and
    coloured by the nearest sample of model ``painted`` (its own, or the porous samples)."""

    mesh: TriangleMesh
    posed: str | None = None
    motion: Keyframes | None = None
    painted: str | None = None
    color: tuple[float, float, float] = (0.55, 0.55, 0.55)
    name: str = "solid"


@dataclass(frozen=True)
class FluidSurface:
    """How a frame's fluid becomes a mesh: read from ``OUT/surface/NNNNNN.ply`` (written by
    ``motes mesh`` or a scene's ``[surface]``) where it exists, reconstructed otherwise."""

    out: Path
    spacing: float
    rest_density: float
    settings: SurfaceSettings

    def mesh(self, frame: FrameData) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        path = self.out / "surface" / f"{frame.index:06d}.ply"
        if path.exists():
            stored = load_mesh(path)
            return stored.vertices, stored.triangles
        position = frame.arrays["position"]
        if len(position) == 0:
            return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
        mesh = reconstruct(position, self.spacing, self.settings,
                           rest_density=self.rest_density)
        return mesh.vertices, mesh.triangles


@dataclass(frozen=True)
class Scenery:
    """Everything of a run that is drawn as a surface (see the module docstring)."""

    tank: MeshLayer | None = None
    container: TriangleMesh | None = None
    fluid: FluidSurface | None = None
    sheets: tuple[Sheet, ...] = ()
    solids: tuple[Solid, ...] = ()
    hidden: frozenset[str] = field(default_factory=frozenset)

    def spheres(self, frame: FrameData) -> NDArray[np.bool_]:
        """Which of the frame's particles are still drawn as spheres, (n,)."""
        n = frame.arrays["position"].shape[0]
        if self.fluid is not None:
            return np.zeros(n, dtype=bool)
        keep = np.ones(n, dtype=bool)
        ids = frame.arrays.get("id")
        for sheet in self.sheets:
            if sheet.model is None and ids is not None:
                count = int(sheet.triangles.max()) + 1
                keep &= ~((ids >= sheet.first) & (ids < sheet.first + count))
        return keep

    def layers(self, frame: FrameData) -> list[MeshLayer]:
        """The frame's meshes: tank, solids, sheets, then the water."""
        layers = [] if self.tank is None else [self.tank]
        layers += [layer for solid in self.solids
                   if (layer := _solid_layer(solid, frame)) is not None]
        layers += [layer for sheet in self.sheets
                   if (layer := _sheet_layer(sheet, frame)) is not None]
        if self.fluid is not None:
            vertices, triangles = self.fluid.mesh(frame)
            layers.append(MeshLayer(vertices, triangles, material="water", name="water"))
        return layers


def _sheet_layer(sheet: Sheet, frame: FrameData) -> MeshLayer | None:
    count = int(sheet.triangles.max()) + 1
    if sheet.model is None:
        arrays = frame.arrays
        rows = np.full(count, -1, dtype=np.int64)
        local = arrays["id"] - sheet.first
        inside = (local >= 0) & (local < count)
        rows[local[inside]] = np.flatnonzero(inside)
        triangles = sheet.triangles[(rows[sheet.triangles] >= 0).all(axis=1)]
        rows = np.maximum(rows, 0)
    else:
        arrays = frame.models.get(sheet.model, {})
        if "position" not in arrays:
            return None
        rows = sheet.first + np.arange(count)
        triangles = sheet.triangles
    colors = arrays.get("color", np.full((len(arrays["position"]), 3), 0.8))[rows]
    gloss = np.full(count, SHEET_GLOSS)
    water = frame.models.get(sheet.water or "", {})
    if "saturation" in water:
        wet = water["saturation"][sheet.water_first: sheet.water_first + count]
        gloss = gloss + (WET_GLOSS - SHEET_GLOSS) * np.clip(wet, 0.0, 1.0)
    return MeshLayer(arrays["position"][rows], triangles, colors=colors, gloss=gloss,
                     name=sheet.name)


def _solid_layer(solid: Solid, frame: FrameData) -> MeshLayer | None:
    vertices = solid.mesh.vertices
    pose = frame.models.get(solid.posed or "", {}).get("pose")
    if pose is not None and len(pose) == 7:
        vertices = pose[:3] + vertices @ quaternion_matrix(pose[3:]).T
    elif solid.motion is not None:
        vertices = vertices + solid.motion.at(frame.time)
    colors, gloss = paint(solid, frame, vertices)
    return MeshLayer(vertices, solid.mesh.triangles, colors=colors, gloss=gloss,
                     name=solid.name)


def paint(solid: Solid, frame: FrameData, points: NDArray[np.float64]
          ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Colours (k, 3) and gloss (k,) of a solid's drawn points (k, d), each its nearest
    sample's of model ``solid.painted`` in ``frame`` (d its dimension), or the solid's own
    colour where that model has none."""
    colors = np.tile(solid.color, (len(points), 1))
    gloss = np.full(len(points), 0.3)
    samples = frame.models.get(solid.painted or "", {})
    if "position" in samples and "color" in samples and len(samples["position"]):
        _, nearest = cKDTree(samples["position"]).query(points)
        colors = samples["color"][nearest]
        if "gloss" in samples:
            gloss = samples["gloss"][nearest]
    return colors, gloss


def _container(bounds: NDArray[np.float64], open_top: bool) -> TriangleMesh:
    """The whole tank as a box mesh (its lid left out when it is open), for exports."""
    from motes.geometry.primitives import box_mesh

    lower, upper = np.asarray(bounds, dtype=np.float64)
    box = box_mesh(upper - lower)
    triangles = box.triangles
    if open_top:  # box_mesh's +z face is its sixth quad: triangles 5 and 11
        triangles = np.delete(triangles, [5, 11], axis=0)
    return TriangleMesh(vertices=box.vertices + 0.5 * (lower + upper), triangles=triangles)


def _grid_triangles(counts: tuple[int, int]) -> NDArray[np.int64]:
    """Two triangles per cell of a grid whose node (i, j) is row i·ny + j."""
    nx, ny = counts
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), indexing="ij")
    a = (i * ny + j).ravel()
    return np.concatenate([np.column_stack([a, a + ny, a + ny + 1]),
                           np.column_stack([a, a + ny + 1, a + 1])]).astype(np.int64)


def _particle_sheets(scene: Any) -> list[Sheet]:
    """Cloth groups of a particle scene, by the ids their nodes were given (in order)."""
    sheets: list[Sheet] = []
    first = 0
    for group in scene.particles:
        kind = getattr(group, "kind", None)
        if kind == "cloth":
            sheets.append(Sheet(None, first, _grid_triangles(tuple(group.counts)),
                                name=f"cloth_{len(sheets)}"))
        elif kind == "mesh_cloth":
            sheets.append(Sheet(None, first, load_mesh(group.mesh).triangles,
                                name=f"cloth_{len(sheets)}"))
        first += group.particle_count()
    return sheets


def _fluid_parts(scene: Any, out: Path
                 ) -> tuple[tuple[Sheet, ...], tuple[Solid, ...], frozenset[str]]:
    """A fluid scene's sheets, solids, and the models they replace as spheres."""
    from motes.scene.fluid.bodies import body_shape
    from motes.scene.fluid.schema import obstacle_name

    sheets: list[Sheet] = []
    first = 0
    for spec in scene.cloth:
        sheets.append(Sheet("cloth", first, _grid_triangles(tuple(spec.counts)),
                            water="cloth_water" if spec.porous is not None else None,
                            water_first=first, name=f"cloth_{len(sheets)}"))
        first += spec.node_count()
    solids = []
    for spec in scene.bodies:
        mesh = body_shape(spec, 3).surface()
        if mesh is not None:
            solids.append(Solid(mesh, posed=spec.name, painted=spec.name,
                                color=tuple(spec.color), name=spec.name))
    start = read_frame(out, 0).models if scene.porous else {}
    for index, spec in enumerate(scene.porous):
        if spec.mesh is None:
            continue
        mesh = load_mesh(spec.mesh).placed(spec.scale, spec.offset)
        pose = start.get(spec.name or f"sponge{index}", {}).get("pose")
        if spec.dynamic and pose is not None and len(pose) == 7:
            # Into the frame of the rigid body carrying it, as it was at frame 0.
            rest = (mesh.vertices - pose[:3]) @ quaternion_matrix(pose[3:])
            solids.append(Solid(TriangleMesh(vertices=rest, triangles=mesh.triangles),
                                posed=spec.name or f"sponge{index}", painted="porous",
                                name=f"porous_{index}"))
        else:
            motion = None if spec.motion is None else Keyframes(spec.motion)
            solids.append(Solid(mesh, motion=motion, painted="porous", name=f"porous_{index}"))
    for index, spec in enumerate(scene.meshes):
        solids.append(Solid(load_mesh(spec.path).placed(spec.scale, spec.offset),
                            motion=None if spec.motion is None else Keyframes(spec.motion),
                            name=obstacle_name("mesh", index)))
    for index, spec in enumerate(scene.spheres):
        # A static sphere is drawn (and exported) as a sphere of the tank's props; a moving
        # one is a mesh on its keyframes, as a moving mesh is.
        if spec.motion is not None:
            sphere = sphere_mesh(spec.radius)
            solids.append(Solid(TriangleMesh(vertices=sphere.vertices + spec.center,
                                             triangles=sphere.triangles),
                                motion=Keyframes(spec.motion),
                                name=obstacle_name("sphere", index)))
    hidden = {sheet.model for sheet in sheets if sheet.model} | {
        solid.painted for solid in solids if solid.painted}
    if any(spec.mesh is None for spec in scene.porous):
        hidden.discard("porous")  # a porous box has no mesh: its samples stay spheres
    # Spheres and moving meshes are bodies: a fixed sphere is drawn with the tank's props,
    # a moving one and a moving mesh as its mesh, none of them as its samples.
    hidden |= {obstacle_name("sphere", k) for k in range(len(scene.spheres))}
    hidden |= {obstacle_name("mesh", k) for k, spec in enumerate(scene.meshes)
               if spec.motion is not None}
    return tuple(sheets), tuple(solids), frozenset(hidden)


def _surface_of(scene: Any, out: Path, settings: SurfaceSettings) -> FluidSurface:
    return FluidSurface(Path(out), scene.fluid.spacing, scene.fluid.rest_density, settings)


def fluid_surface(out: Path) -> FluidSurface | None:
    """How the frames of the 3-D fluid run in ``out`` become surfaces (None for others)."""
    from motes.scene.fluid.schema import FluidScene
    from motes.scene.load import parse_scene

    info = run_info(Path(out))
    if int(info.get("dim", 3)) != 3 or "scene" not in info:  # written by hand, not a scene
        return None
    scene = parse_scene(str(info["scene"]), f"{out}/run.h5").scene
    if not isinstance(scene, FluidScene):
        return None
    return _surface_of(scene, out, SurfaceSettings())


def scenery_factory(out: Path, color_by: str = "color") -> Callable[[Camera], Scenery | None]:
    """What the renderer takes (:data:`motes.render.movie.SceneryFactory`): the run's
    scenery for a camera. A fluid coloured by a field (``color_by``) stays particles."""
    return lambda camera: run_scenery(out, camera.position, fluid=color_by == "color")


def run_scenery(out: Path, eye: NDArray[np.float64], settings: SurfaceSettings | None = None,
                *, fluid: bool = True) -> Scenery | None:
    """The scenery of the 3-D run in ``out`` seen from ``eye`` (None for 2-D runs and for
    runs with nothing drawn as a surface); ``fluid`` False leaves the fluid as particles."""
    from motes.scene.fluid.schema import FluidScene
    from motes.scene.load import parse_scene
    from motes.scene.particles.schema import ParticleScene

    out = Path(out)
    info = run_info(out)
    if int(info["dim"]) != 3:
        return None
    scene = parse_scene(str(info["scene"]), f"{out}/run.h5").scene
    if isinstance(scene, FluidScene):
        sheets, solids, hidden = _fluid_parts(scene, out)
        bounds = (np.array([scene.container.lower, scene.container.upper])
                  if scene.container is not None else np.asarray(info["bounds"]))
        container = (_container(bounds, scene.container.open_top)
                     if scene.container is not None else None)
        return Scenery(tank=tank_layer(bounds, eye), container=container,
                       fluid=_surface_of(scene, out, settings or SurfaceSettings())
                       if fluid else None,
                       sheets=sheets, solids=solids, hidden=hidden)
    if isinstance(scene, ParticleScene):
        found = _particle_sheets(scene)
        return Scenery(sheets=tuple(found)) if found else None
    return None
