"""``motes blend``: a Blender scene of a finished run, and a Cycles render of it.

Needs the ``bpy`` wheel (Blender as a Python module; 5.0.x is the last one for Python
3.11). It pins ``numpy<2`` while motes needs NumPy 2, so it is installed beside motes
without its pins (``pip install --no-deps bpy==5.0.1 zstandard``): Blender itself runs,
only its NumPy buffer helpers fail to load (a message on import, which is hidden here).

The .blend has the run's frame rate and frame range, the scene's camera, a sun from the
renderer's light direction and a sky, and, per frame, one object per surface of
:func:`motes.scene.scenery.run_scenery` (the water with a glass-like water material,
cloth, bodies, porous meshes, each visible only at its own frame: a mesh sequence that
survives a changing vertex count) and one object of instanced spheres for the particles
still drawn as spheres, coloured by their ``color`` attribute through a material on the
object, so changing counts never break it. The tank's floor and far walls are static.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.io.runfile import FrameData, read_frame, run_info
from motes.render.camera import Camera
from motes.render.frames import LIGHT
from motes.render.meshes import MeshLayer
from motes.render.movie import MovieSettings, make_camera
from motes.scene.scenery import Scenery, run_scenery

__all__ = ["COLOR_ATTRIBUTE", "BlendSummary", "blender_available", "render_blend",
           "write_blend"]

COLOR_ATTRIBUTE = "motes_color"
"""The per-vertex (and per-point) colour attribute: Cycles' Attribute node finds no
attribute named ``color`` (everything renders black), so it has a name of its own."""


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Hide what Blender prints on stdout and stderr (its NumPy notice, render logs)."""
    saved = [os.dup(1), os.dup(2)]
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        os.dup2(null.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)


def _bpy() -> Any:
    with _quiet():
        import bpy
    return bpy


def blender_available() -> bool:
    """Whether ``bpy`` imports."""
    try:
        _bpy()
    except ImportError:
        return False
    return True


@dataclass(frozen=True)
class BlendSummary:
    """What a written .blend holds: frame range, rate, and per-frame objects per name."""

    path: Path
    frames: range
    fps: float
    sequences: dict[str, int]


def _material(bpy: Any, name: str, build: Callable[[Any, Any], Any]) -> Any:
    material = bpy.data.materials.new(name)  # with a Principled BSDF node (Blender 5)
    nodes = material.node_tree.nodes
    build(nodes.get("Principled BSDF"), nodes)
    return material


def _materials(bpy: Any) -> dict[str, Any]:
    """Water (clear, ior 1.33, smooth), and a colour-attribute material for everything else."""

    def water(bsdf: Any, nodes: Any) -> None:
        bsdf.inputs["Base Color"].default_value = (0.8, 0.93, 1.0, 1.0)
        bsdf.inputs["Roughness"].default_value = 0.02
        bsdf.inputs["IOR"].default_value = 1.33
        bsdf.inputs["Transmission Weight"].default_value = 1.0

    def painted(source: str) -> Callable[[Any, Any], None]:
        def build(bsdf: Any, nodes: Any) -> None:
            attribute = nodes.new("ShaderNodeAttribute")
            attribute.attribute_name = COLOR_ATTRIBUTE
            attribute.attribute_type = source
            material_tree = bsdf.id_data
            material_tree.links.new(attribute.outputs["Color"], bsdf.inputs["Base Color"])
            bsdf.inputs["Roughness"].default_value = 0.45
        return build

    return {"water": _material(bpy, "motes_water", water),
            "surface": _material(bpy, "motes_painted", painted("GEOMETRY")),
            "particles": _material(bpy, "motes_particles", painted("INSTANCER"))}


def _mesh_object(bpy: Any, name: str, layer: MeshLayer, material: Any, collection: Any) -> Any:
    mesh = bpy.data.meshes.new(name)
    vertices = np.asarray(layer.vertices, dtype=np.float64)
    triangles = np.asarray(layer.triangles, dtype=np.int64)
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", vertices.astype(np.float32).ravel())
    mesh.loops.add(3 * len(triangles))
    mesh.loops.foreach_set("vertex_index", triangles.astype(np.int32).ravel())
    mesh.polygons.add(len(triangles))
    mesh.polygons.foreach_set("loop_start", np.arange(0, 3 * len(triangles), 3, dtype=np.int32))
    mesh.polygons.foreach_set("use_smooth", np.ones(len(triangles), dtype=bool))
    mesh.update(calc_edges=True)
    mesh.validate()
    if layer.colors is not None and len(vertices):
        colors = np.ones((len(vertices), 4), dtype=np.float32)
        colors[:, :3] = layer.colors
        attribute = mesh.color_attributes.new(COLOR_ATTRIBUTE, "FLOAT_COLOR", "POINT")
        attribute.data.foreach_set("color", colors.ravel())
    mesh.materials.append(material)
    obj = bpy.data.objects.new(name, mesh)
    collection.objects.link(obj)
    return obj


def _spheres_object(bpy: Any, name: str, position: NDArray[np.float64],
                    colors: NDArray[np.float64], radius: NDArray[np.float64], material: Any,
                    collection: Any) -> Any:
    """Points instanced by a geometry-nodes ico-sphere scaled by their ``radius``."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(position))
    mesh.vertices.foreach_set("co", position.astype(np.float32).ravel())
    for key, values, kind in (("radius", radius, "FLOAT"),
                              (COLOR_ATTRIBUTE, colors, "FLOAT_COLOR")):
        attribute = mesh.attributes.new(key, kind, "POINT")
        if kind == "FLOAT":
            attribute.data.foreach_set("value", values.astype(np.float32))
        else:
            rgba = np.ones((len(values), 4), dtype=np.float32)
            rgba[:, :3] = values
            attribute.data.foreach_set("color", rgba.ravel())
    obj = bpy.data.objects.new(name, mesh)
    collection.objects.link(obj)
    modifier = obj.modifiers.new("spheres", "NODES")
    modifier.node_group = _instancer(bpy, material)
    return obj


def _instancer(bpy: Any, material: Any) -> Any:
    group = bpy.data.node_groups.get("motes_spheres")
    if group is not None:
        return group
    group = bpy.data.node_groups.new("motes_spheres", "GeometryNodeTree")
    group.interface.new_socket("Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
    group.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    nodes, links = group.nodes, group.links
    inputs, outputs = nodes.new("NodeGroupInput"), nodes.new("NodeGroupOutput")
    sphere = nodes.new("GeometryNodeMeshIcoSphere")
    sphere.inputs["Subdivisions"].default_value = 2
    radius = nodes.new("GeometryNodeInputNamedAttribute")
    radius.data_type = "FLOAT"
    radius.inputs["Name"].default_value = "radius"
    instance = nodes.new("GeometryNodeInstanceOnPoints")
    shade = nodes.new("GeometryNodeSetMaterial")
    shade.inputs["Material"].default_value = material
    links.new(inputs.outputs["Geometry"], instance.inputs["Points"])
    links.new(sphere.outputs["Mesh"], shade.inputs["Geometry"])
    links.new(shade.outputs["Geometry"], instance.inputs["Instance"])
    links.new(radius.outputs["Attribute"], instance.inputs["Scale"])
    links.new(instance.outputs["Instances"], outputs.inputs["Geometry"])
    return group


def _show_only_at(obj: Any, index: int, first: int, last: int) -> None:
    """Visible (viewport and render) at frame ``index`` only: constant keys either side."""
    for frame, hidden in ((first - 1, True), (index - 1, True), (index, False),
                          (index + 1, True)):
        if frame < first - 1 or (frame > last):
            continue
        obj.hide_render = obj.hide_viewport = hidden
        obj.keyframe_insert("hide_render", frame=frame)
        obj.keyframe_insert("hide_viewport", frame=frame)


def _camera(bpy: Any, scene: Any, camera: Camera) -> None:
    from mathutils import Matrix, Vector

    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"
    data.sensor_height = 24.0
    data.lens = 12.0 / float(np.tan(np.radians(camera.fov) / 2.0))
    obj = bpy.data.objects.new("camera", data)
    scene.collection.objects.link(obj)
    right, up, forward = camera.basis()
    # Blender's camera looks down its −z with y up: columns x = right, y = up, z = −forward.
    rotation = Matrix([[right[k], up[k], -forward[k]] for k in range(3)])
    obj.matrix_world = Matrix.Translation(Vector(camera.position)) @ rotation.to_4x4()
    scene.camera = obj
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.data.angle = np.radians(8.0)  # soft shadows
    towards = right * LIGHT[0] + up * LIGHT[1] - forward * LIGHT[2]  # to the light
    sun.rotation_euler = Vector(-towards).to_track_quat("-Z", "Y").to_euler()
    scene.collection.objects.link(sun)


def _world(bpy: Any, scene: Any) -> None:
    world = bpy.data.worlds.new("sky")  # with a Background node (Blender 5)
    background = world.node_tree.nodes.get("Background")
    background.inputs["Color"].default_value = (0.42, 0.52, 0.66, 1.0)
    background.inputs["Strength"].default_value = 0.8
    scene.world = world


def write_blend(out: Path, target: Path, settings: MovieSettings,
                progress: Callable[[int, int], None] | None = None,
                frames: range | None = None) -> BlendSummary:
    """Write the Blender scene of the run in ``out`` to ``target`` (whole, then renamed)."""
    bpy = _bpy()
    info = run_info(out)
    if int(info["dim"]) != 3:
        raise ValueError(f"{out}: a Blender scene is made of 3-D runs; this run is 2-D")
    count, fps = int(info["frame_count"]), float(info["fps"])
    chosen = frames if frames is not None else range(count)
    camera = make_camera(settings, np.asarray(info["bounds"], dtype=np.float64), 3)
    scenery = run_scenery(out, camera.position)
    with _quiet():
        bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = max(1, round(fps))
    scene.render.fps_base = scene.render.fps / fps
    scene.frame_start, scene.frame_end = chosen.start, chosen.stop - 1
    scene.render.resolution_x, scene.render.resolution_y = settings.width, settings.height
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 64
    bpy.context.preferences.edit.keyframe_new_interpolation_type = "CONSTANT"
    _camera(bpy, scene, camera)
    _world(bpy, scene)
    materials = _materials(bpy)
    sequences = _frames(bpy, scene, out, chosen, scenery, materials, progress)
    path = Path(target)
    partial = path.with_name(f".{path.name}.partial.blend")
    try:
        with _quiet():
            bpy.ops.wm.save_as_mainfile(filepath=str(partial), compress=True)
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)
    return BlendSummary(path=path, frames=chosen, fps=fps, sequences=sequences)


def _frames(bpy: Any, scene: Any, out: Path, chosen: range, scenery: Scenery | None,
            materials: dict[str, Any], progress: Callable[[int, int], None] | None
            ) -> dict[str, int]:
    """One object per surface per frame, and one of spheres, shown at their frame only."""
    collections: dict[str, Any] = {}
    sequences: dict[str, int] = {}

    def collection(name: str) -> Any:
        if name not in collections:
            collections[name] = bpy.data.collections.new(name)
            scene.collection.children.link(collections[name])
        return collections[name]

    first, last = chosen.start, chosen.stop - 1
    for done, index in enumerate(chosen, start=1):
        frame = read_frame(out, index)
        layers: Sequence[MeshLayer] = scenery.layers(frame) if scenery is not None else ()
        for layer in layers:
            if layer.name == "tank":
                if index == first:
                    _mesh_object(bpy, "tank", layer, materials["surface"], collection("tank"))
                continue
            material = materials["water" if layer.material == "water" else "surface"]
            obj = _mesh_object(bpy, f"{layer.name}_{index:06d}", layer, material,
                               collection(layer.name))
            _show_only_at(obj, index, first, last)
            sequences[layer.name] = sequences.get(layer.name, 0) + 1
        _particles(bpy, frame, scenery, materials, collection, first, last, sequences)
        if progress is not None:
            progress(done, len(chosen))
    return sequences


def _particles(bpy: Any, frame: FrameData, scenery: Scenery | None,
               materials: dict[str, Any], collection: Callable[[str], Any], first: int,
               last: int, sequences: dict[str, int]) -> None:
    arrays = frame.arrays
    keep = (scenery.spheres(frame) if scenery is not None
            else np.ones(len(arrays["position"]), dtype=bool))
    position = np.asarray(arrays["position"], dtype=np.float64)[keep]
    colors = np.asarray(arrays.get("color", np.full((len(keep), 3), 0.85)))[keep]
    radius = np.asarray(arrays.get("radius", np.full(len(keep), 0.01)))[keep]
    if not len(position):
        return
    obj = _spheres_object(bpy, f"particles_{frame.index:06d}", position, colors, radius,
                          materials["particles"], collection("particles"))
    _show_only_at(obj, frame.index, first, last)
    sequences["particles"] = sequences.get("particles", 0) + 1


def render_blend(path: Path, out: Path, fps: float, samples: int = 32,
                 progress: Callable[[int, int], None] | None = None) -> Path:
    """Render the .blend's frames with Cycles on the CPU into ``OUT/cycles.mp4``."""
    import imageio.v3 as iio

    from motes.render.movie import movie_rate
    from motes.render.video import open_sink

    bpy = _bpy()
    with _quiet():
        bpy.ops.wm.open_mainfile(filepath=str(path))
    scene = bpy.context.scene
    scene.cycles.samples = samples
    sink = open_sink(Path(out), "mp4", movie_rate(fps), name="cycles")
    still = Path(out) / ".cycles_frame.png"
    frames = range(scene.frame_start, scene.frame_end + 1)
    try:
        for done, index in enumerate(frames, start=1):
            scene.frame_set(index)
            scene.render.filepath = str(still)
            with _quiet():
                bpy.ops.render.render(write_still=True)
            sink.add(np.asarray(iio.imread(still))[..., :3])
            if progress is not None:
                progress(done, len(frames))
        return sink.close()
    except BaseException:
        sink.abort()
        raise
    finally:
        still.unlink(missing_ok=True)
