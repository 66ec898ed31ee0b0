"""``motes mesh``: fluid surfaces of a finished run, one PLY per frame."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from motes.app.cli.app import app
from motes.app.cli.common import fail, user_errors


def frames_option(text: str | None) -> range | None:
    """``A:B`` (B excluded) or ``A`` → a range; None for every frame."""
    if text is None:
        return None
    try:
        parts = [int(p) for p in text.split(":")]
    except ValueError:
        fail(f"--frames must be START:STOP or one frame number, got {text!r}")
    if len(parts) == 1:
        return range(parts[0], parts[0] + 1)
    if len(parts) != 2 or parts[0] < 0 or parts[1] <= parts[0]:
        fail(f"--frames must be START:STOP with 0 ≤ START < STOP, got {text!r}")
    return range(parts[0], parts[1])


@app.command("mesh")
def mesh_command(
    output: Annotated[Path, typer.Argument(help="Run folder of a 3-D fluid run.")],
    frames: Annotated[str | None, typer.Option(help="START:STOP (STOP excluded) or one "
                                                     "frame; every frame by default.")] = None,
    anisotropic: Annotated[bool, typer.Option(
        "--anisotropic/--isotropic",
        help="Yu & Turk's anisotropic kernels (flat sheets, no blobs), or splashsurf's "
             "spheres.")] = True,
    resolution: Annotated[float, typer.Option(
        help="Marching-cubes cell in particle radii (smaller is finer).")] = 0.75,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")] = False,
) -> None:
    """Mesh the fluid's surface in every frame into OUTPUT/surface/NNNNNN.ply."""
    from motes.app.meshing import mesh_run
    from motes.io.lock import output_lock
    from motes.surface import SurfaceSettings

    chosen = frames_option(frames)
    with user_errors():
        settings = SurfaceSettings(kernel="anisotropic" if anisotropic else "isotropic",
                                   cube_size=resolution)
        if not (output / "run.h5").exists():
            raise FileNotFoundError(f"{output}: no run.h5 (run a scene there first)")
        progress, stop = progress_bar(quiet)
        try:
            with output_lock(output):
                paths = mesh_run(output, settings, chosen, progress)
        except KeyboardInterrupt:
            fail("interrupted; the meshes written so far are whole", code=130)
        finally:
            if stop is not None:
                stop()
    if not quiet:
        typer.echo(f"wrote {len(paths)} meshes to {output / 'surface'}")


def progress_bar(quiet: bool):  # type: ignore[no-untyped-def]
    if quiet:
        return None, None
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    console = Console(stderr=True)
    if not console.is_terminal:
        return None, None
    bar = Progress("meshing", BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                   console=console, transient=True)
    task = bar.add_task("mesh", total=1)
    bar.start()

    def update(done: int, total: int) -> None:
        bar.update(task, completed=done, total=total)

    return update, bar.stop
