"""Commands about scenes and runs that simulate nothing here: scenes, validate, show,
schema, version, sweep, view."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from motes.app.cli.app import app
from motes.app.cli.common import SetOption, fail, load, print_json, user_errors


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
    with user_errors():
        loaded = load(scene, overrides)
        count = loaded.scene.particle_count()
        typer.echo(f"ok: {loaded.origin}: {loaded.scene.name}, {count} particles")


@app.command("show")
def show(
    scene: Annotated[str, typer.Argument(help="Scene file or built-in scene name.")],
    overrides: SetOption = None,
) -> None:
    """Print the resolved scene (every default filled in) as TOML."""
    with user_errors():
        typer.echo(load(scene, overrides).resolved_toml(), nl=False)


@app.command("schema")
def schema() -> None:
    """Print the JSON Schema of scene files."""
    from motes.scene.kinds import SCENE_KINDS

    schemas = {name: model.model_json_schema() for name, model in SCENE_KINDS.items()}
    print_json(schemas if len(schemas) > 1 else next(iter(schemas.values())))


@app.command("version")
def version() -> None:
    """Print the motes version."""
    from motes import __version__

    typer.echo(__version__)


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
    with user_errors():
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
    with user_errors():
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
