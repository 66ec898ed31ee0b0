"""Stills for docs/images: frames of a finished run side by side, rendered as a movie is.

Usage::

    python tools/stills.py RUN OUT.png --frames 0 6 12 24 --width 480 [--mode shaded]
        [--color-by color] [--supersample 2] [--height H] [--position X Y Z]
        [--target X Y Z]

Each frame is drawn at ``width`` × ``height`` (the run's aspect by default) with the run's
``[render]`` settings (camera included) and placed left to right.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import imageio.v3 as iio
import numpy as np

from motes.io.runfile import run_info
from motes.render.movie import MovieSettings, render_still
from motes.scene.load import parse_scene
from motes.scene.scenery import scenery_factory


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("output", type=Path)
    parser.add_argument("--frames", type=int, nargs="+", default=[-1])
    parser.add_argument("--width", type=int, default=480)
    parser.add_argument("--height", type=int)
    parser.add_argument("--mode")
    parser.add_argument("--color-by")
    parser.add_argument("--supersample", type=int, default=2)
    parser.add_argument("--position", type=float, nargs=3, help="camera eye, m")
    parser.add_argument("--target", type=float, nargs=3, help="camera target, m")
    args = parser.parse_args()
    scene = parse_scene(str(run_info(args.run)["scene"]), "run.h5").scene
    render = scene.render.model_dump(mode="json")
    height = args.height or 2 * round(args.width * render["height"] / render["width"] / 2)
    settings = MovieSettings.from_scene(render, width=args.width, height=height,
                                        mode=args.mode, color_by=args.color_by,
                                        supersample=args.supersample,
                                        position=args.position and tuple(args.position),
                                        target=args.target and tuple(args.target))
    tiles = [render_still(args.run, settings, index,
                          scenery=scenery_factory(args.run, settings.color_by))
             for index in args.frames]
    iio.imwrite(args.output, np.concatenate(tiles, axis=1))
    print(f"wrote {args.output} ({len(tiles)} frames)")


if __name__ == "__main__":
    main()
