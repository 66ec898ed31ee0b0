"""A single frame of a run as a PNG still (``motes render --frame``)."""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio

from motes.io.atomic import atomic_path
from motes.io.runfile import run_info
from motes.render.movie import MovieSettings, render_still
from motes.scene.scenery import scenery_factory

__all__ = ["write_still"]


def write_still(output: Path, settings: MovieSettings, frame: int, path: Path | None) -> Path:
    """Frame ``frame`` of the run as a PNG (written whole, then renamed into place)."""
    count = int(run_info(output)["frame_count"])
    if not -count <= frame < count:
        raise ValueError(f"--frame {frame}: the run has frames 0 to {count - 1}")
    index = frame % count
    target = path if path is not None else output / f"still_{index:06d}.png"
    image = render_still(output, settings, index,
                         scenery=scenery_factory(output, settings.color_by))
    with atomic_path(target) as partial:
        iio.imwrite(partial, image, extension=".png")
    return target
