"""The ``motes`` command line.

Each command imports what it needs inside its body, so ``motes --help`` stays fast.
User mistakes end with one line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

app = typer.Typer(
    help="motes: physically-based particle animation.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
lab_app = typer.Typer(help="The integrator lab: convergence, stability and the rotation field.",
                      no_args_is_help=True)
app.add_typer(lab_app, name="lab")


class UserError(Exception):
    """A mistake in the user's input: reported in one line, exit code 2."""


def fail(message: str, code: int = 2) -> NoReturn:
    """Print ``motes: error: message`` to stderr and exit."""
    typer.echo(f"motes: error: {message}", err=True)
    raise typer.Exit(code)


def _writable_file(path: Path) -> Path:
    if not path.parent.exists():
        fail(f"cannot write {path}: folder {path.parent} does not exist")
    if path.is_dir():
        fail(f"cannot write {path}: it is a folder")
    return path


def _print_json(data: Any) -> None:
    typer.echo(json.dumps(data, indent=2, default=float))


class LabSystem(StrEnum):
    oscillator = "oscillator"
    kepler = "kepler"


@lab_app.command("convergence")
def lab_convergence(
    system: Annotated[LabSystem, typer.Option(help="Test problem.")] = LabSystem.oscillator,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
    plot: Annotated[Path | None, typer.Option(help="Write a log–log plot (PNG).")] = None,
) -> None:
    """Error against step size for every method, with the order fitted from the log–log slope."""
    from motes.lab.convergence import plot_convergence, run_convergence

    if plot is not None:
        _writable_file(plot)
    study = run_convergence(system.value)
    if plot is not None:
        plot_convergence(study, plot)
    if as_json:
        _print_json(study.to_json())
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"Convergence on the {study.system} (t = {study.t_end:.4g})")
    table.add_column("method")
    table.add_column("expected", justify="right")
    table.add_column("fitted order", justify="right")
    for h in next(iter(study.methods.values())).h:
        table.add_column(f"error h={h:.3g}", justify="right")
    for name, result in study.methods.items():
        table.add_row(name, str(result.expected_order), f"{result.order:.3f}",
                      *(f"{e:.3e}" for e in result.error))
    console = Console()
    console.print(table)
    for name, run in study.adaptive.items():
        pairs = ", ".join(
            f"rtol={r:g}: error {e:.2e} in {n} evaluations"
            for r, e, n in zip(run.rtol, run.error, run.nfev, strict=True)
        )
        console.print(f"adaptive {name}: {pairs}")


@lab_app.command("stability")
def lab_stability(
    k: Annotated[float, typer.Option(help="Decay rate k of x' = -kx, 1/s (> 0).")] = 10.0,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
    plot: Annotated[Path | None, typer.Option(help="Write Euler's trajectories (PNG).")] = None,
) -> None:
    """Where each method starts to oscillate and to diverge on x' = -kx."""
    from motes.lab.stability import plot_stability, run_stability

    if not k > 0 or k != k or k == float("inf"):
        fail(f"--k must be a finite number > 0, got {k}")
    if plot is not None:
        _writable_file(plot)
    study = run_stability(k)
    if plot is not None:
        plot_stability(study, plot)
    if as_json:
        _print_json(study.to_json())
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"Stability on x' = -kx, k = {k:g} (1/k = {1 / k:.4g}, 2/k = {2 / k:.4g})")
    table.add_column("method")
    table.add_column("test equation")
    table.add_column("oscillates above h", justify="right")
    table.add_column("diverges above h", justify="right")

    def limit(value: float | None) -> str:
        return "never" if value is None else f"{value:.5g} = {value * k:.4g}/k"

    for name, result in study.methods.items():
        table.add_row(name, result.equation, limit(result.oscillates_above),
                      limit(result.diverges_above))
    console = Console()
    console.print(table)
    short = {"monotone": "mono", "oscillates": "osc", "diverges": "DIV"}
    runs = Table(title="Behaviour of runs at h (mono: decays monotonically, osc: oscillates)")
    runs.add_column("method")
    for run in next(iter(study.methods.values())).runs:
        runs.add_column(f"{run['h'] * k:.2g}/k", justify="center")
    for name, result in study.methods.items():
        runs.add_row(name, *(short[r["behaviour"]] for r in result.runs))
    console.print(runs)


@lab_app.command("stiffness")
def lab_stiffness(
    stiffness: Annotated[float, typer.Option(help="Spring stiffness k_s, N/m.")] = 1e4,
    counts: Annotated[int, typer.Option(help="Nodes along each side of the cloth.")] = 12,
    duration: Annotated[float, typer.Option(help="Simulated seconds per run.")] = 0.5,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
) -> None:
    """One stiff hanging cloth with rk4, verlet and backward_euler across step sizes."""
    from motes.lab.stiffness import run_stiffness

    if not 1e-3 <= stiffness <= 1e9:
        fail(f"--stiffness must be within [1e-3, 1e9] N/m, got {stiffness}")
    if not 2 <= counts <= 200:
        fail(f"--counts must be between 2 and 200, got {counts}")
    if not 0 < duration <= 60:
        fail(f"--duration must be in (0, 60] s, got {duration}")
    study = run_stiffness(stiffness, counts, duration)
    if as_json:
        _print_json(study.to_json())
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{counts}×{counts} cloth, k_s = {stiffness:g} N/m, 0.5 g nodes, "
                        f"{duration:g} s per run")
    table.add_column("method")
    steps = [r["dt"] for r in max(study.methods.values(), key=lambda m: len(m.runs)).runs]
    for dt in steps:
        table.add_column(f"1/{1 / dt:.0f} s", justify="center")
    table.add_column("largest stable dt", justify="right")
    table.add_column("wall s per simulated s", justify="right")
    for name, result in study.methods.items():
        marks = {r["dt"]: ("ok" if r["stable"] else "BLOWS UP") for r in result.runs}
        best, cost = result.largest_stable, result.cost_at_largest
        table.add_row(name, *(marks.get(dt, "-") for dt in steps),
                      "none" if best is None else f"{best:.3g} s",
                      "-" if cost is None else f"{cost:.3g}")
    Console().print(table)


@lab_app.command("dam-break")
def lab_dam_break(
    resolutions: Annotated[list[int] | None, typer.Option(
        "--resolution", help="Particles across the column width a (repeat for a study).")
    ] = None,
    solver: Annotated[str, typer.Option(help="Pressure solver: wcsph or dfsph.")] = "dfsph",
    until: Annotated[float, typer.Option(help="Last non-dimensional time T.")] = 3.0,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
    plot: Annotated[Path | None, typer.Option(help="Write Z(T) against the data (PNG).")] = None,
) -> None:
    """The 2-D dam break's surge front against Martin & Moyce (1952), under refinement."""
    from motes.lab.dam_break import WIDTH, martin_moyce, plot_study, refinement_study, study_json
    from motes.sph import PRESSURE_SOLVERS

    chosen = resolutions or [20, 40]
    if solver not in PRESSURE_SOLVERS:
        fail(f"--solver must be one of {', '.join(PRESSURE_SOLVERS)}, got {solver!r}")
    if any(not 5 <= r <= 400 for r in chosen):
        fail(f"--resolution must be between 5 and 400, got {chosen}")
    if not 0.5 <= until <= 3.0:
        fail(f"--until must be in [0.5, 3] (the tank is 4a long), got {until}")
    if plot is not None:
        _writable_file(plot)
    curves = refinement_study(chosen, solver, until)
    if plot is not None:
        plot_study(curves, plot)
    data = study_json(curves, until)
    if as_json:
        _print_json(data)
        return
    from rich.console import Console
    from rich.table import Table

    T, Z = martin_moyce(until)
    table = Table(title=f"dam-break-2d ({solver}): Z_motes / Z_measured − 1, a = {WIDTH} m")
    table.add_column("a / spacing")
    table.add_column("particles", justify="right")
    for t, z in zip(T, Z, strict=True):
        table.add_column(f"T={t:.2f}\nZ={z:.2f}", justify="right")
    table.add_column("wall s", justify="right")
    for run in data["runs"]:
        table.add_row(str(run["resolution"]), str(run["particles"]),
                      *(f"{d:+.1%}" for d in run["deviation"]), f"{run['seconds']:.1f}")
    Console().print(table)


@lab_app.command("field")
def lab_field(
    dt: Annotated[float, typer.Option(help="Step size.")] = 0.1,
    turns: Annotated[float, typer.Option(help="Revolutions to integrate.")] = 2.0,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
    plot: Annotated[
        Path | None, typer.Option(help="Write the field and trajectories (PNG).")
    ] = None,
) -> None:
    """The rotation field f(x, y) = (-y, x) and each method's trajectory from (1, 0)."""
    from motes.lab.field import plot_field, run_field

    if not 0 < dt < 10 or not 0 < turns <= 100:
        fail(f"need 0 < --dt < 10 and 0 < --turns <= 100, got dt={dt}, turns={turns}")
    if plot is not None:
        _writable_file(plot)
    study = run_field(dt=dt, turns=turns)
    if plot is not None:
        plot_field(study, plot)
    if as_json:
        _print_json(study.to_json())
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"Rotation field, h = {dt:g}, {turns:g} turns (exact radius 1)")
    table.add_column("method")
    table.add_column("final radius", justify="right")
    table.add_column("max |r - 1|", justify="right")
    final, worst = study.final_radius(), study.max_radius_error()
    for name in study.trajectories:
        table.add_row(name, f"{final[name]:.6f}", f"{worst[name]:.3e}")
    Console().print(table)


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
def _user_errors() -> Iterator[None]:
    """Turn the exceptions that mean "your input is wrong" into one line and exit code 2."""
    from motes.scene.load import SceneError
    from motes.simulation import SimulationError

    try:
        yield
    except SceneError as error:
        fail(str(error))
    except SimulationError as error:
        fail(str(error), code=1)
    except (ValueError, KeyError, FileNotFoundError) as error:
        fail(str(error).strip("'\""))
    except OSError as error:
        where = f" {error.filename}" if error.filename else ""
        fail(f"cannot write{where}: {error.strerror or error}")


def _load(scene: str, overrides: list[str] | None, seed: int | None = None) -> Any:
    from motes.scene.load import load_scene

    if seed is not None and seed < 0:
        fail(f"--seed must be ≥ 0, got {seed}")
    return load_scene(scene, tuple(overrides or ()), seed=seed)


def _progress_printer(quiet: bool) -> Any:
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


def _finish(out: Path, render: MovieFormat, export: str | None, quiet: bool,
            render_settings: dict[str, Any]) -> None:
    """Render and export after a run or resume."""
    if render is not MovieFormat.none:
        from motes.render.movie import MovieSettings, render_run

        path = render_run(out, MovieSettings.from_scene(render_settings), render.value)
        if not quiet:
            typer.echo(f"wrote {path}")
    if export:
        from motes.io.export import export_run

        for path in export_run(out, tuple(f.strip() for f in export.split(",") if f.strip())):
            if not quiet:
                typer.echo(f"wrote {path}")


def _check_threads(threads: int | None) -> None:
    if threads is None:
        return
    import numba

    limit = int(numba.config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]
    if not 1 <= threads <= limit:
        fail(f"--threads must be between 1 and {limit}, got {threads}")
    numba.set_num_threads(threads)


def _check_export(export: str | None) -> None:
    if export:
        from motes.io.export import EXPORT_FORMATS
        from motes.io.export_usd import usd_available

        for kind in (f.strip() for f in export.split(",") if f.strip()):
            if kind not in EXPORT_FORMATS:
                fail(f"--export: unknown format {kind!r}; allowed: {', '.join(EXPORT_FORMATS)}")
            if kind == "usd" and not usd_available():
                fail("--export usd needs usd-core: pip install 'motes[usd]'")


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
) -> None:
    """Simulate a scene: run.h5, diagnostics.csv, checkpoint.h5 and a movie in OUTPUT."""
    from motes.runner import RunInterruptedError, run_scene

    if frames is not None and duration is not None:
        fail("give --frames or --duration, not both")
    if frames is not None and not 1 <= frames <= 1_000_000:
        fail(f"--frames must be between 1 and 1000000, got {frames}")
    if duration is not None and not 0 < duration < 1e7:
        fail(f"--duration must be a positive number of seconds, got {duration}")
    _check_threads(threads)
    _check_export(export)
    with _user_errors():
        loaded = _load(scene, overrides, seed)
        out = output or Path("motes-out") / loaded.scene.name
        progress, stop = _progress_printer(quiet)
        try:
            result = run_scene(loaded, out, frames=frames, duration=duration, progress=progress)
        except RunInterruptedError as note:
            fail(str(note), code=130)
        finally:
            if stop is not None:
                stop()
        if not quiet:
            typer.echo(f"simulated {result.frames} frames ({result.steps} steps) in "
                       f"{result.seconds:.1f} s into {out}")
        _finish(out, render, export, quiet, loaded.scene.render.model_dump(mode="json"))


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
    from motes.runner import RunInterruptedError, resume_run
    from motes.scene.load import parse_scene

    _check_threads(threads)
    _check_export(export)
    with _user_errors():
        progress, stop = _progress_printer(quiet)
        try:
            result = resume_run(output, frames=frames, progress=progress)
        except RunInterruptedError as note:
            fail(str(note), code=130)
        finally:
            if stop is not None:
                stop()
        if not quiet:
            typer.echo(f"resumed to frame {result.frames} in {result.seconds:.1f} s")
        from motes.io.runfile import run_info

        scene = parse_scene(str(run_info(output)["scene"]), "run.h5").scene
        _finish(output, render, export, quiet, scene.render.model_dump(mode="json"))


@app.command("render")
def render_command(
    output: Annotated[Path, typer.Argument(help="Run folder with a run.h5.")],
    movie: Annotated[
        Path | None, typer.Option("-o", "--movie", help="Movie file to write.")
    ] = None,
    format: Annotated[MovieFormat, typer.Option(help="Movie format.")] = MovieFormat.mp4,
    mode: Annotated[str | None, typer.Option(help="shaded, additive or alpha.")] = None,
    width: Annotated[int | None, typer.Option(help="Width in pixels (even).")] = None,
    height: Annotated[int | None, typer.Option(help="Height in pixels (even).")] = None,
    color_by: Annotated[str | None, typer.Option(help="color, speed, heading or a field.")] = None,
    colormap: Annotated[str | None, typer.Option(help="A matplotlib colormap.")] = None,
    radius_scale: Annotated[float | None, typer.Option(help="Sprite size factor.")] = None,
    exposure: Annotated[float | None, typer.Option(help="Brightness factor.")] = None,
    projection: Annotated[str | None, typer.Option(help="perspective or orthographic.")] = None,
    fov: Annotated[float | None, typer.Option(help="Vertical field of view, degrees.")] = None,
) -> None:
    """Re-render a run from its run.h5 without simulating."""
    from motes.io.runfile import run_info
    from motes.render.movie import MovieSettings, render_run
    from motes.scene.load import parse_scene

    if format is MovieFormat.none:
        fail("--format none renders nothing; choose mp4, gif or png")
    for name, value in (("width", width), ("height", height)):
        if value is not None and (value < 16 or value > 8192 or value % 2):
            fail(f"--{name} must be an even number between 16 and 8192, got {value}")
    if mode is not None and mode not in ("shaded", "additive", "alpha"):
        fail(f"--mode must be shaded, additive or alpha, got {mode!r}")
    if projection is not None and projection not in ("perspective", "orthographic"):
        fail(f"--projection must be perspective or orthographic, got {projection!r}")
    with _user_errors():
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
            exposure=exposure, projection=projection, fov=fov)
        if movie is not None:
            _writable_file(movie)
        path = render_run(output, settings, format.value, path=movie)
        typer.echo(f"wrote {path}")


@app.command("export")
def export_command(
    output: Annotated[Path, typer.Argument(help="Run folder with a run.h5.")],
    format: Annotated[str, typer.Option("--format", help="Comma list of ply, vtu, usd.")],
) -> None:
    """Export a run's frames as PLY, VTU (+ PVD) or USD into OUTPUT/export."""
    from motes.io.export import export_run

    _check_export(format)
    with _user_errors():
        if not (output / "run.h5").exists():
            raise FileNotFoundError(f"{output}: no run.h5 (run a scene there first)")
        for path in export_run(output, tuple(f.strip() for f in format.split(",") if f.strip())):
            typer.echo(f"wrote {path}")


@app.command("sweep")
def sweep_command(
    scene: Annotated[str, typer.Argument(help="Scene file or built-in scene name.")],
    param: Annotated[list[str] | None, typer.Option(
        "--param", help="key.path=v1,v2,... or key.path=start:stop:count (repeatable).")] = None,
    zipped: Annotated[bool, typer.Option("--zip", help="Pair the --param lists.")] = False,
    seeds: Annotated[int, typer.Option(help="Seeds per combination.")] = 1,
    workers: Annotated[int | None, typer.Option(help="LocalCluster worker processes.")] = None,
    scheduler: Annotated[str | None, typer.Option(
        help="Address of an existing Dask scheduler, e.g. tcp://host:8786.")] = None,
    output: Annotated[Path | None, typer.Option(
        "-o", "--output", help="Sweep folder [motes-out/<scene>-sweep].")] = None,
    plot: Annotated[str | None, typer.Option(help="X:Y - draw diagnostic Y against X.")] = None,
    retries: Annotated[int, typer.Option(help="Retries of a failing run.")] = 2,
    overrides: SetOption = None,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress output.")] = False,
) -> None:
    """Run a parameter sweep on Dask: OUT/<run-id>/ per run, OUT/sweep.csv, a contact sheet."""
    if not param:
        fail("give at least one --param key.path=values")
    if seeds < 1:
        fail(f"--seeds must be ≥ 1, got {seeds}")
    if workers is not None and workers < 1:
        fail(f"--workers must be ≥ 1, got {workers}")
    if workers is not None and scheduler is not None:
        fail("give --workers or --scheduler, not both")
    if retries < 0:
        fail(f"--retries must be ≥ 0, got {retries}")
    from motes.sweeps.plan import parse_axis
    from motes.sweeps.run import sweep

    def report(record: dict[str, object], done: int, total: int) -> None:
        if quiet:
            return
        detail = record.get("error") or f"{float(str(record.get('wall_s') or 0)):.1f} s"
        typer.echo(f"[{done}/{total}] {record['run_id']}: {record['status']} ({detail})")

    name = Path(scene).stem if scene.endswith(".toml") else scene
    out = output or Path("motes-out") / f"{name}-sweep"
    with _user_errors():
        axes = dict(parse_axis(text) for text in param)
        try:
            rows = sweep(scene, axes, out=out, seeds=seeds, zipped=zipped,
                         overrides=tuple(overrides or ()), scheduler=scheduler,
                         workers=workers, retries=retries, plot=plot, progress=report)
        except KeyboardInterrupt:
            fail(f"interrupted; finished runs are kept in {out}: run the same command again "
                 "to finish the rest", code=130)
    failed = [r for r in rows if r.get("status") != "ok"]
    if not quiet:
        typer.echo(f"{len(rows) - len(failed)} of {len(rows)} runs finished; table in "
                   f"{out / 'sweep.csv'}")
    if failed:
        fail(f"{len(failed)} run(s) failed; see the error column of {out / 'sweep.csv'}",
             code=1)


@app.command("view")
def view(
    output: Annotated[Path, typer.Argument(help="Run folder with a run.h5.")],
    port: Annotated[int, typer.Option(help="Port to serve on (0: any free port).")] = 8765,
    host: Annotated[str, typer.Option(
        help="Address to bind; 127.0.0.1 keeps it to this machine.")] = "127.0.0.1",
) -> None:
    """Serve an interactive viewer of a run in the browser (orbit, timeline, colour, plots)."""
    from motes.view.server import serve

    if not 0 <= port <= 65535:
        fail(f"--port must be between 0 and 65535, got {port}")
    with _user_errors():
        try:
            server = serve(output, host, port)
        except FileNotFoundError:
            raise
        except OSError as error:
            fail(f"cannot listen on {host}:{port}: {error.strerror or error}")
    typer.echo(f"motes view: {server.url}  (Ctrl-C to stop)")
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()


@app.command("scenes")
def scenes() -> None:
    """List the built-in scenes."""
    from motes.scene.load import builtin_scenes

    for name, description in builtin_scenes().items():
        typer.echo(f"{name:<12} {description}")


@app.command("validate")
def validate(
    scene: Annotated[str, typer.Argument(help="Scene file or built-in scene name.")],
    overrides: SetOption = None,
) -> None:
    """Check a scene file; print 'ok' or one line naming the problem."""
    with _user_errors():
        loaded = _load(scene, overrides)
        count = getattr(loaded.scene, "particle_count", lambda: 0)()
        typer.echo(f"ok: {loaded.origin}: {loaded.scene.name}, {count} particles")


@app.command("show")
def show(
    scene: Annotated[str, typer.Argument(help="Scene file or built-in scene name.")],
    overrides: SetOption = None,
) -> None:
    """Print the resolved scene (every default filled in) as TOML."""
    with _user_errors():
        typer.echo(_load(scene, overrides).resolved_toml(), nl=False)


@app.command("schema")
def schema() -> None:
    """Print the JSON Schema of scene files."""
    from motes.scene.models import SCENE_MODELS

    schemas = {name: model.model_json_schema() for name, model in SCENE_MODELS.items()}
    _print_json(schemas if len(schemas) > 1 else next(iter(schemas.values())))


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
        duration=None, render=MovieFormat.mp4, export=None, threads=None, quiet=quiet)


DEMO_SCENE = "fire"
"""The built-in scene ``motes demo`` runs; keep it the best-looking one."""


@app.command("version")
def version() -> None:
    """Print the motes version."""
    from motes import __version__

    typer.echo(__version__)


def main() -> None:
    """Entry point of the ``motes`` script."""
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("motes: interrupted", err=True)
        sys.exit(130)

