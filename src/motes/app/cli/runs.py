"""Commands that simulate and re-draw: run, resume, render, export, pack, demo."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from motes.app.cli.app import app
from motes.app.cli.common import (
    MovieFormat,
    SetOption,
    check_export,
    check_threads,
    fail,
    finish,
    load,
    progress_printer,
    stage_props,
    user_errors,
    writable_file,
)

if TYPE_CHECKING:
    from motes.app.runner import RunResult


def _drive(start: Callable[[Any], RunResult], quiet: bool) -> RunResult:
    """Run or resume with a progress display; Ctrl-C ends with the checkpoint's note."""
    from motes.app.runner import RunInterruptedError

    progress, stop = progress_printer(quiet)
    try:
        return start(progress)
    except RunInterruptedError as note:
        fail(str(note), code=130)
    finally:
        if stop is not None:
            stop()


@app.command("run")
def run(
    scene: Annotated[str, typer.Argument(help="Scene file or built-in scene name.")],
    output: Annotated[Path | None, typer.Option("-o", "--output",
                                                help="Output folder [motes-out/<scene>].")] = None,
    overrides: SetOption = None,
    seed: Annotated[int | None, typer.Option(help="Random seed (overrides the scene's).")] = None,
    frames: Annotated[int | None, typer.Option(help="Frames to simulate.")] = None,
    duration: Annotated[float | None, typer.Option(help="Simulated seconds.")] = None,
    render: Annotated[MovieFormat, typer.Option(help="Movie format.")] = MovieFormat.mp4,
    export: Annotated[str | None, typer.Option(help="Comma list of ply, vtu, usd.")] = None,
    threads: Annotated[int | None, typer.Option(help="Numba threads.")] = None,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress output.")] = False,
    force: Annotated[bool, typer.Option("--force",
                                        help="Replace a run already in OUTPUT.")] = False,
) -> None:
    """Simulate a scene: run.h5, diagnostics.csv, checkpoint.h5 and a movie in OUTPUT."""
    from motes.app.runner import run_scene
    from motes.io.lock import output_lock

    if frames is not None and duration is not None:
        fail("give --frames or --duration, not both")
    if frames is not None and not 1 <= frames <= 1_000_000:
        fail(f"--frames must be between 1 and 1000000, got {frames}")
    if duration is not None and not 0 < duration < 1e7:
        fail(f"--duration must be a positive number of seconds, got {duration}")
    check_threads(threads)
    check_export(export)
    with user_errors():
        loaded = load(scene, overrides, seed)
        out = output or Path("motes-out") / loaded.scene.name
        with output_lock(out):
            result = _drive(lambda progress: run_scene(loaded, out, frames=frames,
                                                       duration=duration, progress=progress,
                                                       force=force),
                            quiet)
            if not quiet:
                typer.echo(f"simulated {result.frames} frames ({result.steps} steps) in "
                           f"{result.seconds:.1f} s into {out}")
            finish(out, render, export, quiet, loaded.scene.render.model_dump(mode="json"))


@app.command("resume")
def resume(
    output: Annotated[Path, typer.Argument(help="Run folder with a checkpoint.h5.")],
    frames: Annotated[int | None, typer.Option(help="Total frames to reach.")] = None,
    render: Annotated[MovieFormat, typer.Option(help="Movie format.")] = MovieFormat.mp4,
    export: Annotated[str | None, typer.Option(help="Comma list of ply, vtu, usd.")] = None,
    threads: Annotated[int | None, typer.Option(help="Numba threads.")] = None,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress output.")] = False,
) -> None:
    """Continue a run from its checkpoint, bit for bit."""
    from motes.app.runner import resume_run
    from motes.io.lock import output_lock
    from motes.io.runfile import run_info
    from motes.scene.load import parse_scene

    check_threads(threads)
    check_export(export)
    with user_errors():
        if not output.is_dir():
            raise FileNotFoundError(f"{output}: no checkpoint.h5 to resume from (no such "
                                    "folder)")
        with output_lock(output):
            result = _drive(lambda progress: resume_run(output, frames=frames,
                                                        progress=progress), quiet)
            if not quiet:
                typer.echo(f"resumed to frame {result.frames} in {result.seconds:.1f} s")
            scene = parse_scene(str(run_info(output)["scene"]), "run.h5").scene
            finish(output, render, export, quiet, scene.render.model_dump(mode="json"))


@app.command("render")
def render_command(
    output: Annotated[Path, typer.Argument(help="Run folder with a run.h5.")],
    movie: Annotated[
        Path | None, typer.Option("-o", "--movie", help="Movie file to write.")
    ] = None,
    format: Annotated[MovieFormat, typer.Option(help="Movie format.")] = MovieFormat.mp4,
    mode: Annotated[str | None, typer.Option(
        help="shaded (surfaces where the run has them), spheres, additive or alpha.")] = None,
    width: Annotated[int | None, typer.Option(help="Width in pixels (even).")] = None,
    height: Annotated[int | None, typer.Option(help="Height in pixels (even).")] = None,
    color_by: Annotated[str | None, typer.Option(help="color, speed, heading or a field.")] = None,
    colormap: Annotated[str | None, typer.Option(help="A matplotlib colormap.")] = None,
    radius_scale: Annotated[float | None, typer.Option(help="Sprite size factor.")] = None,
    exposure: Annotated[float | None, typer.Option(help="Brightness factor.")] = None,
    tonemap: Annotated[str | None, typer.Option(
        help="clip (over-bright light burns to white) or hue (it keeps its colour).")] = None,
    projection: Annotated[str | None, typer.Option(help="perspective or orthographic.")] = None,
    fov: Annotated[float | None, typer.Option(help="Vertical field of view, degrees.")] = None,
    supersample: Annotated[int, typer.Option(
        help="Draw N times larger and average down: smooth edges (1 to 4).")] = 1,
    frame: Annotated[int | None, typer.Option(
        help="Only this frame, as a PNG still (OUTPUT/still_NNNNNN.png or --movie); "
             "negative counts from the end.")] = None,
) -> None:
    """Re-render a run from its run.h5 without simulating."""
    from motes.io.lock import output_lock
    from motes.io.runfile import run_info
    from motes.render.frames import TONEMAPS
    from motes.render.movie import MODES, MovieSettings, render_run
    from motes.scene.load import parse_scene
    from motes.scene.scenery import scenery_factory

    if format is MovieFormat.none:
        fail("--format none renders nothing; choose mp4, gif or png")
    for name, value in (("width", width), ("height", height)):
        if value is not None and (value < 16 or value > 8192 or value % 2):
            fail(f"--{name} must be an even number between 16 and 8192, got {value}")
    if mode is not None and mode not in MODES:
        fail(f"--mode must be one of {', '.join(MODES)}, got {mode!r}")
    if tonemap is not None and tonemap not in TONEMAPS:
        fail(f"--tonemap must be one of {', '.join(TONEMAPS)}, got {tonemap!r}")
    if projection is not None and projection not in ("perspective", "orthographic"):
        fail(f"--projection must be perspective or orthographic, got {projection!r}")
    if not 1 <= supersample <= 4:
        fail(f"--supersample must be 1, 2, 3 or 4, got {supersample}")
    with user_errors():
        if not (output / "run.h5").exists():
            raise FileNotFoundError(f"{output}: no run.h5 (run a scene there first)")
        scene = parse_scene(str(run_info(output)["scene"]), "run.h5").scene
        if colormap is not None:
            from matplotlib import colormaps

            if colormap not in colormaps:
                fail(f"--colormap: unknown colormap {colormap!r}")
        settings = MovieSettings.from_scene(
            scene.render.model_dump(mode="json"), mode=mode, width=width, height=height,
            color_by=color_by, colormap=colormap, radius_scale=radius_scale,
            exposure=exposure, tonemap=tonemap, projection=projection, fov=fov,
            supersample=supersample)
        if movie is not None:
            writable_file(movie)
        try:
            with output_lock(output):
                if frame is not None:
                    from motes.app.stills import write_still

                    path = write_still(output, settings, frame, movie)
                else:
                    path = render_run(output, settings, format.value, path=movie,
                                      scenery=scenery_factory(output, settings.color_by))
        except KeyboardInterrupt:
            fail("interrupted; no movie written (the run is untouched)", code=130)
        typer.echo(f"wrote {path}")


@app.command("export")
def export_command(
    output: Annotated[Path, typer.Argument(help="Run folder with a run.h5.")],
    format: Annotated[str, typer.Option("--format", help="Comma list of ply, vtu, usd.")],
) -> None:
    """Export a run's frames as PLY, VTU (+ PVD) or USD into OUTPUT/export."""
    from motes.io.export import export_run
    from motes.io.lock import output_lock

    check_export(format)
    with user_errors():
        if not (output / "run.h5").exists():
            raise FileNotFoundError(f"{output}: no run.h5 (run a scene there first)")
        try:
            with output_lock(output):
                paths = export_run(output, tuple(f.strip() for f in format.split(",")
                                                 if f.strip()), props=stage_props(output))
        except KeyboardInterrupt:
            fail("interrupted; the export is left as it was before", code=130)
        for path in paths:
            typer.echo(f"wrote {path}")


@app.command("pack")
def pack(
    output: Annotated[Path, typer.Argument(help="Run folder with a run.h5.")],
    target: Annotated[Path | None, typer.Option("-o", "--to",
                                                help="File to write [OUTPUT/packed.h5].")] = None,
) -> None:
    """Write a copy of run.h5 with every frame inside it, standing alone (no frames/)."""
    from motes.io.lock import output_lock
    from motes.io.runfile import pack_run

    with user_errors():
        if not (output / "run.h5").exists():
            raise FileNotFoundError(f"{output}: no run.h5 (run a scene there first)")
        path = target or output / "packed.h5"
        writable_file(path)
        with output_lock(output):
            typer.echo(f"wrote {pack_run(output, path)}")


@app.command("demo")
def demo(
    output: Annotated[Path, typer.Option("-o", "--output", help="Output folder.")] = Path(
        "motes-out/demo"
    ),
    frames: Annotated[int | None, typer.Option(help="Frames to simulate.")] = None,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress output.")] = False,
) -> None:
    """Run the best built-in scene and render OUTPUT/movie.mp4."""
    run(scene=DEMO_SCENE, output=output, overrides=None, seed=None, frames=frames,
        duration=None, render=MovieFormat.mp4, export=None, threads=None, quiet=quiet,
        force=True)


DEMO_SCENE = "fire"
"""The built-in scene ``motes demo`` runs; keep it the best-looking one."""
