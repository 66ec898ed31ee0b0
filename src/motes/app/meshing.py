"""``motes mesh``: a finished fluid run's frames to surface meshes in ``OUT/surface/``."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.io.runfile import read_arrays, run_info
from motes.surface import SurfaceSettings, reconstruct

__all__ = ["fluid_of_run", "mesh_run", "surface_path", "surface_writer", "write_surface"]


def surface_path(out: Path, index: int) -> Path:
    """``OUT/surface/NNNNNN.ply``."""
    return Path(out) / "surface" / f"{index:06d}.ply"


def fluid_of_run(out: Path) -> tuple[float, float]:
    """The run's fluid spacing (m) and rest density (kg/m³), from the scene it stored.

    Raises ValueError for a run that is not a 3-D fluid."""
    from motes.scene.fluid.schema import FluidScene
    from motes.scene.load import parse_scene

    info = run_info(out)
    scene = parse_scene(str(info["scene"]), f"{out}/run.h5").scene
    if not isinstance(scene, FluidScene):
        raise ValueError(f"{out}: a {info.get('model', '?')} run has no fluid to mesh")
    if scene.dim != 3:
        raise ValueError(f"{out}: surfaces are meshed for 3-D fluids; this run is 2-D")
    return scene.fluid.spacing, scene.fluid.rest_density


def write_surface(out: Path, index: int, position: NDArray[np.float64],
                  velocity: NDArray[np.float64] | None, spacing: float, rest_density: float,
                  settings: SurfaceSettings) -> Path:
    """Mesh one frame's fluid into ``OUT/surface/NNNNNN.ply`` (written beside its final
    name, then renamed into place)."""
    mesh = reconstruct(position, spacing, settings, velocity=velocity,
                       rest_density=rest_density)
    path = surface_path(out, index)
    path.parent.mkdir(exist_ok=True)
    partial = path.with_suffix(".ply.partial")
    mesh.write_ply(partial)
    os.replace(partial, path)
    return path


def surface_writer(scene: Any, out: Path) -> Callable[[int, dict[str, Any]], None] | None:
    """For a fluid scene with ``[surface]``: what meshes a frame's arrays as the run goes
    (None otherwise)."""
    spec = getattr(scene, "surface", None)
    if spec is None:
        return None
    settings = SurfaceSettings(kernel=spec.kernel, cube_size=spec.resolution)
    spacing, rest_density = scene.fluid.spacing, scene.fluid.rest_density

    def write(index: int, arrays: dict[str, Any]) -> None:
        write_surface(out, index, arrays["position"], arrays.get("velocity"), spacing,
                      rest_density, settings)

    return write


def mesh_run(out: Path, settings: SurfaceSettings, frames: range | None = None,
             progress: Callable[[int, int], None] | None = None) -> list[Path]:
    """Mesh ``frames`` (all by default) of the run in ``out``; return the files written.

    Each file is written beside its final name and renamed into place, so an interrupted
    mesh leaves whole files only.
    """
    spacing, rest_density = fluid_of_run(out)
    count = int(run_info(out)["frame_count"])
    chosen = range(count) if frames is None else frames
    if len(chosen) and not (0 <= chosen[0] < count and 0 <= chosen[-1] < count):
        raise ValueError(f"{out}: frames {chosen.start}:{chosen.stop} are outside the run's "
                         f"0:{count}")
    written = []
    for done, index in enumerate(chosen, start=1):
        _, arrays = read_arrays(out, index, ("position", "velocity"))
        written.append(write_surface(out, index, arrays["position"], arrays.get("velocity"),
                                     spacing, rest_density, settings))
        if progress is not None:
            progress(done, len(chosen))
    return written
