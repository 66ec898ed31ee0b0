"""What every command shares: one-line errors, scene loading, progress, render and export
after a run."""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer


def fail(message: str, code: int = 2) -> NoReturn:
    """Print ``motes: error: message`` to stderr and exit."""
    typer.echo(f"motes: error: {message}", err=True)
    raise typer.Exit(code)


def writable_file(path: Path) -> Path:
    if not path.parent.exists():
        fail(f"cannot write {path}: folder {path.parent} does not exist")
    if path.is_dir():
        fail(f"cannot write {path}: it is a folder")
    return path


def print_json(data: Any) -> None:
    typer.echo(json.dumps(data, indent=2, default=float))


class MovieFormat(StrEnum):
    mp4 = "mp4"
    gif = "gif"
    png = "png"
    none = "none"


SetOption = Annotated[
    list[str] | None,
    typer.Option("--set", help="Override a scene value: key.path=value (TOML syntax)."),
]


@contextmanager
def user_errors() -> Iterator[None]:
    """Turn the exceptions that mean "your input is wrong" into one line and exit code 2."""
    from motes.io.lock import OutputFolderError
    from motes.scene.load import SceneError
    from motes.world.simulation import SimulationError

    try:
        yield
    except SceneError as error:
        fail(str(error))
    except OutputFolderError as error:
        fail(str(error))
    except SimulationError as error:
        fail(str(error), code=1)
    except KeyError as error:  # str() of a KeyError quotes its message: take the message
        fail(str(error.args[0]) if error.args else "missing key")
    except (ValueError, FileNotFoundError) as error:
        fail(_one_line(str(error)))
    except OSError as error:
        # A read or a write that failed, with the file it names; one line (HDF5's errors
        # carry their library's stack on the lines after).
        where = f"{error.filename}: " if error.filename else ""
        fail(f"{where}{_one_line(error.strerror or str(error)) or 'input/output error'}")


def _one_line(message: str) -> str:
    lines = message.strip().splitlines()
    return lines[0] if lines else ""


def load(scene: str, overrides: list[str] | None, seed: int | None = None) -> Any:
    from motes.scene.load import load_scene

    if seed is not None and seed < 0:
        fail(f"--seed must be ≥ 0, got {seed}")
    return load_scene(scene, tuple(overrides or ()), seed=seed)


def progress_printer(quiet: bool) -> Any:
    """A per-frame callback: a rich bar on a terminal, plain lines elsewhere, nothing if quiet."""
    if quiet:
        return None, None
    import time

    from rich.console import Console

    console = Console(stderr=True)
    started = time.perf_counter()
    if console.is_terminal:
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        bar = Progress(TextColumn("frame {task.completed}/{task.total}"), BarColumn(),
                       TextColumn("t={task.fields[t]:.3f} s  {task.fields[rate]:.0f} steps/s"),
                       TimeRemainingColumn(), console=console, transient=True)
        task = bar.add_task("run", total=1, t=0.0, rate=0.0)
        bar.start()

        def update(sim: Any, total: int) -> None:
            elapsed = max(time.perf_counter() - started, 1e-9)
            bar.update(task, completed=sim.frame, total=total, t=sim.t, rate=sim.steps / elapsed)

        return update, bar.stop
    last = [0.0]

    def plain(sim: Any, total: int) -> None:
        now = time.perf_counter()
        if now - last[0] >= 2.0 or sim.frame == total:
            last[0] = now
            rate = sim.steps / max(now - started, 1e-9)
            console.print(f"frame {sim.frame}/{total}  t={sim.t:.4g} s  steps={sim.steps}  "
                          f"{rate:.0f} steps/s", highlight=False)

    return plain, None


def finish(out: Path, render: MovieFormat, export: str | None, quiet: bool,
            render_settings: dict[str, Any]) -> None:
    """Render and export after a run or resume."""
    if render is not MovieFormat.none:
        from motes.render.movie import MovieSettings, render_run
        from motes.scene.scenery import scenery_factory

        settings = MovieSettings.from_scene(render_settings)
        path = render_run(out, settings, render.value,
                          scenery=scenery_factory(out, settings.color_by))
        if not quiet:
            typer.echo(f"wrote {path}")
    if export:
        from motes.io.export import export_run

        for path in export_run(out, tuple(f.strip() for f in export.split(",") if f.strip()),
                               props=stage_props(out)):
            if not quiet:
                typer.echo(f"wrote {path}")


def stage_props(out: Path) -> Any:
    """The camera (orthographic for 2-D runs) and the tank's edges of a run, for its USD
    stage."""
    import numpy as np

    from motes.io.export_usd import StageProps
    from motes.io.runfile import run_info
    from motes.render.movie import MovieSettings, make_camera
    from motes.scene.load import parse_scene

    info = run_info(out)
    dim = int(info["dim"])
    segments = np.asarray(info.get("segments", np.zeros((0, 2, 3))), dtype=np.float64)
    spheres = np.asarray(info.get("spheres", np.zeros((0, 4))), dtype=np.float64)
    scene = parse_scene(str(info["scene"]), "run.h5").scene
    camera = make_camera(MovieSettings.from_scene(scene.render.model_dump(mode="json")),
                         np.asarray(info["bounds"], dtype=np.float64), dim)
    view = camera.view_height
    return StageProps(camera=(camera.position, camera.target, camera.up, camera.fov),
                      orthographic=((view * camera.width / camera.height, view)
                                    if camera.projection == "orthographic" else None),
                      segments=segments.reshape(-1, 2, 3), spheres=spheres.reshape(-1, 4),
                      surfaces=(stage_surfaces(out, camera.position) if dim == 3
                                else plane_surfaces(out)))


def stage_surfaces(out: Path, eye: Any) -> Any:
    """A frame's surfaces for the USD stage (the fluid's, cloth, bodies, the whole tank as
    a box open at the top where it is), or None for a run without any."""
    from motes.io.export_usd import Surface
    from motes.scene.scenery import run_scenery

    scenery = run_scenery(out, eye)
    if scenery is None:
        return None

    tank = ([] if scenery.container is None else
            [Surface("tank_walls", scenery.container.vertices, scenery.container.triangles)])

    def surfaces(frame: Any) -> list[Surface]:
        return tank + [Surface(layer.name, layer.vertices, layer.triangles, layer.colors,
                               water=layer.material == "water")
                       for layer in scenery.layers(frame) if layer.name != "tank"]

    return surfaces


def plane_surfaces(out: Path) -> Any:
    """A 2-D run's bodies, sponges and moving discs as flat meshes in its plane, or None."""
    from motes.io.export_usd import Surface
    from motes.scene.plane_solids import plane_solids

    solids = plane_solids(out)
    if solids is None:
        return None

    def surfaces(frame: Any) -> list[Surface]:
        return [Surface(layer.name, layer.vertices, layer.triangles, layer.colors)
                for layer in solids(frame)]

    return surfaces


def check_threads(threads: int | None) -> None:
    if threads is None:
        return
    import numba

    limit = int(numba.config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]
    if not 1 <= threads <= limit:
        fail(f"--threads must be between 1 and {limit}, got {threads}")
    numba.set_num_threads(threads)


def check_export(export: str | None) -> None:
    if export:
        from motes.io.export import EXPORT_FORMATS
        from motes.io.export_usd import usd_available

        for kind in (f.strip() for f in export.split(",") if f.strip()):
            if kind not in EXPORT_FORMATS:
                fail(f"--export: unknown format {kind!r}; allowed: {', '.join(EXPORT_FORMATS)}")
            if kind == "usd" and not usd_available():
                fail("--export usd needs usd-core: pip install 'motes[usd]'")
