"""``motes blend``: a Blender scene of a finished 3-D run, optionally rendered with Cycles."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from motes.app.cli.app import app
from motes.app.cli.common import fail, user_errors
from motes.app.cli.surface import frames_option, progress_bar

BPY_HINT = "pip install --no-deps bpy==5.0.1 zstandard"
"""How to install Blender's module beside motes (its wheel pins numpy<2, motes needs 2)."""


@app.command("blend")
def blend_command(
    output: Annotated[Path, typer.Argument(help="Run folder of a 3-D run.")],
    blend: Annotated[Path | None, typer.Option(
        "-o", "--blend", help="The .blend to write (OUTPUT/shot.blend by default).")] = None,
    frames: Annotated[str | None, typer.Option(
        help="START:STOP (STOP excluded) or one frame; every frame by default.")] = None,
    render: Annotated[bool, typer.Option(
        "--render", help="Also render it with Cycles on the CPU into OUTPUT/cycles.mp4.")
    ] = False,
    samples: Annotated[int, typer.Option(help="Cycles samples per pixel (--render).")] = 32,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")] = False,
) -> None:
    """Write a Blender scene of a run: camera, light, tank, the water as a mesh sequence,
    cloth, bodies, particles as instanced spheres."""
    from motes.app.blend import blender_available, render_blend, write_blend
    from motes.io.lock import output_lock
    from motes.io.runfile import run_info
    from motes.render.movie import MovieSettings
    from motes.scene.load import parse_scene

    chosen = frames_option(frames)
    if not 1 <= samples <= 4096:
        fail(f"--samples must be between 1 and 4096, got {samples}")
    with user_errors():
        if not (output / "run.h5").exists():
            raise FileNotFoundError(f"{output}: no run.h5 (run a scene there first)")
        if not blender_available():
            fail(f"motes blend needs Blender's Python module: {BPY_HINT}")
        info = run_info(output)
        count = int(info["frame_count"])
        if chosen is not None and not (chosen[0] >= 0 and chosen[-1] < count):
            raise ValueError(f"--frames {frames}: the run has frames 0 to {count - 1}")
        scene = parse_scene(str(info["scene"]), "run.h5").scene
        settings = MovieSettings.from_scene(scene.render.model_dump(mode="json"))
        target = blend if blend is not None else output / "shot.blend"
        progress, stop = progress_bar(quiet)
        try:
            with output_lock(output):
                summary = write_blend(output, target, settings, progress, chosen)
                if render:
                    movie = render_blend(summary.path, output, summary.fps, samples, progress)
        except KeyboardInterrupt:
            fail("interrupted; nothing half-written was kept", code=130)
        finally:
            if stop is not None:
                stop()
    if not quiet:
        typer.echo(f"wrote {summary.path}")
        if render:
            typer.echo(f"wrote {movie}")
