"""Render a finished (or partial) run from ``run.h5`` into a movie, without simulating."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from motes.io.runfile import FrameData, read_frame, run_info
from motes.render.camera import Camera, frame_bounds
from motes.render.frames import SPECULAR, FrameStyle, Props, colors_from_field, render_frame
from motes.render.meshes import MeshLayer, WaterLook
from motes.render.video import open_sink

__all__ = ["MODES", "MovieSettings", "Scenery", "SceneryFactory", "frame_colors", "render_run",
           "render_still"]

MODES = ("shaded", "spheres", "additive", "alpha")
"""``shaded`` draws surfaces where a run has them (water, cloth, bodies, the tank) and
spheres for the rest; ``spheres`` draws every particle as a lit sphere."""


class Scenery(Protocol):
    """What of a run is drawn as surfaces (:func:`motes.scene.scenery.run_scenery`)."""

    @property
    def hidden(self) -> frozenset[str]:
        """Models drawn only as surfaces, not as spheres."""

    def spheres(self, frame: FrameData) -> NDArray[np.bool_]:
        """Which of the frame's particles are still drawn as spheres, (n,)."""

    def layers(self, frame: FrameData) -> Sequence[MeshLayer]:
        """The frame's meshes."""


SHEET_INSET = 0.01
"""How much smaller collider spheres are drawn among surfaces (:meth:`Props.inset`): a
cloth node 5 cm from the next resting on a 0.5 m sphere sags 0.1 % between them."""

SceneryFactory = Callable[[Camera], "Scenery | None"]
"""Builds a run's scenery for a camera (the tank's walls depend on where the eye is)."""


@dataclass(frozen=True, kw_only=True)
class MovieSettings:
    """Everything ``motes render`` can set; None keeps the scene's ``[render]`` value."""

    mode: str = "shaded"
    width: int = 960
    height: int = 540
    background: tuple[float, float, float] = (0.05, 0.06, 0.08)
    color_by: str = "color"
    colormap: str = "viridis"
    radius_scale: float = 1.0
    exposure: float = 1.0
    tonemap: str = "clip"
    projection: str | None = None
    position: tuple[float, float, float] | None = None
    target: tuple[float, float, float] | None = None
    up: tuple[float, float, float] | None = None
    fov: float = 40.0
    supersample: int = 1
    """Draw at this many times the size and average down (antialiased triangle edges)."""

    @classmethod
    def from_scene(cls, render: dict[str, Any], **overrides: Any) -> MovieSettings:
        """From a scene's ``[render]`` table (as a dict), with non-None overrides applied."""
        camera = render.get("camera", {})
        values: dict[str, Any] = {
            "mode": render.get("mode", "shaded"), "width": render.get("width", 960),
            "height": render.get("height", 540),
            "background": tuple(render.get("background", (0.05, 0.06, 0.08))),
            "color_by": render.get("color_by", "color"),
            "colormap": render.get("colormap", "viridis"),
            "radius_scale": render.get("radius_scale", 1.0),
            "exposure": render.get("exposure", 1.0),
            "tonemap": render.get("tonemap", "clip"),
            "projection": camera.get("projection"), "fov": camera.get("fov", 40.0),
            "position": _tuple(camera.get("position")), "target": _tuple(camera.get("target")),
            "up": _tuple(camera.get("up")),
        }
        values.update({k: v for k, v in overrides.items() if v is not None})
        return cls(**values)


def _tuple(value: Any) -> tuple[float, float, float] | None:
    return None if value is None else (float(value[0]), float(value[1]), float(value[2]))


DERIVED_FIELDS = ("speed", "heading")
"""Scalars computed from the velocity: its length, and its angle in the x–y plane (rad)."""


def field_values(frame: FrameData, name: str) -> NDArray[np.float64]:
    """A scalar per particle: a stored 1-D field or one of :data:`DERIVED_FIELDS`."""
    arrays = frame.arrays
    if name == "speed":
        return np.asarray(np.linalg.norm(arrays["velocity"], axis=1))
    if name == "heading":
        return np.arctan2(arrays["velocity"][:, 1], arrays["velocity"][:, 0])
    if name in arrays and arrays[name].ndim == 1:
        return np.asarray(arrays[name], dtype=np.float64)
    check_color_by(name, arrays)
    raise AssertionError("unreachable")


def check_color_by(name: str, arrays: dict[str, NDArray[Any]]) -> None:
    """Refuse a ``color_by`` that names nothing in a frame's ``arrays`` (checked when a run
    is built, before it simulates)."""
    if name == "color" or name in DERIVED_FIELDS or (
            name in arrays and arrays[name].ndim == 1 and name != "id"):
        return
    scalar = sorted(k for k, v in arrays.items() if v.ndim == 1 and k != "id")
    raise ValueError(f"render.color_by: cannot colour by {name!r}; choose color, "
                     f"{', '.join(DERIVED_FIELDS)} or one of {', '.join(scalar)}")


def field_limits(frame: FrameData, name: str) -> tuple[float, float]:
    """Colour range of a field: its extent in ``frame``, or (−π, π) for the heading angle."""
    if name == "heading":
        return (-float(np.pi), float(np.pi))
    values = field_values(frame, name)
    if values.size == 0:
        return (0.0, 1.0)
    return (float(np.min(values)), float(np.max(values)))


def frame_colors(frame: FrameData, color_by: str, colormap: str,
                 limits: tuple[float, float] | None = None) -> NDArray[np.float64]:
    """Per-particle RGB: the ``color`` field, or any scalar field through a colormap."""
    arrays = frame.arrays
    if color_by == "color":
        if "color" in arrays:
            return np.asarray(arrays["color"], dtype=np.float64)
        return np.full((arrays["position"].shape[0], 3), 0.85)
    return colors_from_field(field_values(frame, color_by), colormap, limits)


def make_camera(settings: MovieSettings, bounds: NDArray[np.float64], dim: int) -> Camera:
    """The camera of the settings, framed from ``bounds`` where not given."""
    k = settings.supersample
    return frame_bounds(
        bounds, dim, k * settings.width, k * settings.height, fov=settings.fov,
        projection=settings.projection,
        position=None if settings.position is None else np.array(settings.position),
        target=None if settings.target is None else np.array(settings.target),
        up=None if settings.up is None else np.array(settings.up),
    )


@dataclass(frozen=True)
class _RunView:
    """What drawing any frame of one run needs: its frame count, camera, style and props."""

    count: int
    fps: float
    camera: Camera
    style: FrameStyle
    props: Props

    scenery: Scenery | None = None
    water: WaterLook | None = None
    supersample: int = 1

    @classmethod
    def of(cls, out: Path, settings: MovieSettings,
           scenery: SceneryFactory | None = None) -> _RunView:
        info = run_info(out)
        count = int(info["frame_count"])
        if count == 0:
            raise ValueError(f"{out}/run.h5 has no frames to render")
        bounds = np.asarray(info["bounds"], dtype=np.float64)
        props = Props(
            spheres=np.asarray(info.get("spheres", np.zeros((0, 4)))).reshape(-1, 4),
            segments=np.asarray(info.get("segments", np.zeros((0, 2, 3)))).reshape(-1, 2, 3))
        camera = make_camera(settings, bounds, int(info["dim"]))
        drawn = (scenery(camera) if scenery is not None and settings.mode == "shaded"
                 else None)
        return cls(count=count, fps=float(info["fps"]), camera=camera,
                   style=FrameStyle(mode="shaded" if settings.mode == "spheres"
                                    else settings.mode, background=settings.background,
                                    radius_scale=settings.radius_scale,
                                    exposure=settings.exposure, tonemap=settings.tonemap),
                   props=props if drawn is None else props.inset(SHEET_INSET),
                   scenery=drawn,
                   water=WaterLook.for_size(float(np.ptp(bounds, axis=0).max()),
                                            pixels=settings.supersample),
                   supersample=settings.supersample)

    def draw(self, frame: FrameData, settings: MovieSettings,
             limits: tuple[float, float] | None) -> NDArray[np.uint8]:
        colors = frame_colors(frame, settings.color_by, settings.colormap, limits)
        radius = frame.arrays.get("radius", np.full(colors.shape[0], 0.01))
        position, alpha = frame.arrays["position"], frame.arrays.get("alpha")
        gloss = np.full(position.shape[0], SPECULAR)
        hidden: frozenset[str] = frozenset()
        layers: Sequence[MeshLayer] = ()
        if self.scenery is not None:
            keep = self.scenery.spheres(frame)
            position, colors, radius = position[keep], colors[keep], radius[keep]
            gloss = gloss[keep]
            alpha = None if alpha is None else alpha[keep]
            hidden, layers = self.scenery.hidden, self.scenery.layers(frame)
        for name, model in frame.models.items():
            # Further models (porous bodies) draw in their own colours (darkened by
            # saturation), in the same depth buffer.
            if "position" not in model or "color" not in model or name in hidden:
                continue
            count = model["position"].shape[0]
            position = np.concatenate([position, model["position"]])
            colors = np.concatenate([colors, model["color"]])
            radius = np.concatenate([radius, model.get("radius", np.full(count, 0.01))])
            gloss = np.concatenate([gloss, model.get("gloss", np.full(count, SPECULAR))])
            if alpha is not None:
                alpha = np.concatenate([alpha, np.ones(count)])
        image = render_frame(position, colors, radius, self.camera, self.style,
                             alpha=alpha, props=self.props, specular=gloss, meshes=layers,
                             water=self.water)
        k = self.supersample
        if k == 1:
            return image
        h, w = image.shape[0] // k, image.shape[1] // k
        mean = image.reshape(h, k, w, k, 3).mean(axis=(1, 3))
        return np.asarray(np.round(mean), dtype=np.uint8)


def render_still(out: Path, settings: MovieSettings, index: int = -1,
                 scenery: SceneryFactory | None = None) -> NDArray[np.uint8]:
    """One frame of ``OUT/run.h5`` (the last by default) as an RGB image (h, w, 3);
    ``scenery`` draws surfaces (shaded mode)."""
    view = _RunView.of(out, settings, scenery)
    frame = read_frame(out, index % view.count)
    limits = (field_limits(frame, settings.color_by) if settings.color_by != "color"
              else None)
    return view.draw(frame, settings, limits)


def movie_rate(fps: float) -> float:
    """Frames per second to play a run at: its own rate, within [10, 60].

    Runs that store a frame every many steps (molecular dynamics, the Vicsek model) have
    rates far below what a movie can show; they play as a time-lapse at 10 frames/s.
    """
    return min(60.0, max(10.0, float(fps)))


def render_run(out: Path, settings: MovieSettings, kind: str, *, path: Path | None = None,
               progress: Callable[[int, int], None] | None = None,
               scenery: SceneryFactory | None = None) -> Path:
    """Render every frame in ``OUT/run.h5`` to ``OUT/movie.<kind>`` (or ``path``);
    ``scenery`` draws surfaces (shaded mode)."""
    view = _RunView.of(out, settings, scenery)
    rate = movie_rate(view.fps)
    sink = open_sink(out, kind, rate)
    if path is not None:
        sink = type(sink)(path, kind, rate)
    limits = None
    try:
        for index in range(view.count):
            frame = read_frame(out, index)
            if (limits is None and settings.color_by != "color"
                    and frame.arrays["position"].shape[0]):
                # From the first frame with particles (an inflow starts empty).
                limits = field_limits(frame, settings.color_by)
            sink.add(view.draw(frame, settings, limits))
            if progress is not None:
                progress(index + 1, view.count)
        return sink.close()
    except BaseException:
        sink.abort()
        raise
