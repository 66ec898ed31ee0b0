"""The ``motes`` command line.

Each command imports what it needs inside its body, so ``motes --help`` stays fast.
User mistakes end with one line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import json
import sys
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


@app.command("demo")
def demo(
    output: Annotated[Path, typer.Option("-o", "--output", help="Output folder.")] = Path(
        "motes-out/demo"
    ),
    frames: Annotated[int, typer.Option(help="Frames to simulate (30 fps).")] = 150,
    seed: Annotated[int, typer.Option(help="Random seed.")] = 1,
) -> None:
    """Simulate the built-in demo (jelly blocks in a box) and render it to OUTPUT/movie.gif."""
    if frames < 1 or frames > 100_000:
        fail(f"--frames must be between 1 and 100000, got {frames}")
    try:
        output.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        fail(f"cannot create output folder {output}: {error.strerror}")
    import numpy as np

    from motes.demo import build_jelly_box
    from motes.render.mpl import FrameRecorder, write_gif
    from motes.simulation import SimulationError

    simulation, springs = build_jelly_box(seed=seed)
    recorder = FrameRecorder()
    simulation.observers = [recorder]
    typer.echo(f"simulating {frames} frames of {simulation.system.particles.n} particles ...")
    try:
        simulation.run(frames=frames)
    except SimulationError as error:
        fail(str(error), code=1)
    movie = output / "movie.gif"
    typer.echo(f"rendering {movie} ...")
    particles = simulation.system.particles
    write_gif(movie, recorder.positions, bounds=(0.0, 2.0, 0.0, 1.6),
              colors=np.asarray(particles.field("color")), pairs=springs.index_pairs,
              fps=simulation.fps)
    typer.echo(f"wrote {movie}")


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

