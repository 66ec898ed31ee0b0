"""``motes lab``: the integrator lab's studies.

Each command parses its options, runs its study and hands it to :func:`report`, which
prints JSON or the study's tables and writes its figure (:class:`motes.lab.study.Study`).
"""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from motes.app.cli.app import lab_app
from motes.app.cli.common import fail, print_json, writable_file

if TYPE_CHECKING:
    from motes.lab.study import Study

AsJson = Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")]


class LabSystem(StrEnum):
    oscillator = "oscillator"
    kepler = "kepler"


def report(study: Study, as_json: bool, plot: Path | None = None) -> None:
    """Write the figure if asked, then print the study as JSON or as its tables."""
    if plot is not None:
        study.plot(plot)
    if as_json:
        print_json(study.to_json())
        return
    from rich.console import Console
    from rich.table import Table

    console = Console()
    for table in study.tables():
        shown = Table(title=table.title)
        shown.add_column(table.columns[0])
        for column in table.columns[1:]:
            shown.add_column(column, justify="right")
        for row in table.rows:
            shown.add_row(*row)
        console.print(shown)
        for note in table.notes:
            console.print(note, highlight=False)


@lab_app.command("convergence")
def lab_convergence(
    system: Annotated[LabSystem, typer.Option(help="Test problem.")] = LabSystem.oscillator,
    as_json: AsJson = False,
    plot: Annotated[Path | None, typer.Option(help="Write a log–log plot (PNG).")] = None,
) -> None:
    """Error against step size for every method, with the order fitted from the log–log slope."""
    from motes.lab.convergence import run_convergence

    if plot is not None:
        writable_file(plot)
    report(run_convergence(system.value), as_json, plot)


@lab_app.command("stability")
def lab_stability(
    k: Annotated[float, typer.Option(help="Decay rate k of x' = -kx, 1/s (> 0).")] = 10.0,
    as_json: AsJson = False,
    plot: Annotated[Path | None, typer.Option(help="Write Euler's trajectories (PNG).")] = None,
) -> None:
    """Where each method starts to oscillate and to diverge on x' = -kx."""
    from motes.lab.stability import run_stability

    if not k > 0 or k != k or k == float("inf"):
        fail(f"--k must be a finite number > 0, got {k}")
    if plot is not None:
        writable_file(plot)
    report(run_stability(k), as_json, plot)


@lab_app.command("stiffness")
def lab_stiffness(
    stiffness: Annotated[float, typer.Option(help="Spring stiffness k_s, N/m.")] = 1e4,
    counts: Annotated[int, typer.Option(help="Nodes along each side of the cloth.")] = 12,
    duration: Annotated[float, typer.Option(help="Simulated seconds per run.")] = 0.5,
    as_json: AsJson = False,
) -> None:
    """One stiff hanging cloth with rk4, verlet and backward_euler across step sizes."""
    from motes.lab.stiffness import run_stiffness

    if not 1e-3 <= stiffness <= 1e9:
        fail(f"--stiffness must be within [1e-3, 1e9] N/m, got {stiffness}")
    if not 2 <= counts <= 200:
        fail(f"--counts must be between 2 and 200, got {counts}")
    if not 0 < duration <= 60:
        fail(f"--duration must be in (0, 60] s, got {duration}")
    report(run_stiffness(stiffness, counts, duration), as_json)


@lab_app.command("dam-break")
def lab_dam_break(
    resolutions: Annotated[list[int] | None, typer.Option(
        "--resolution", help="Particles across the column width a (repeat for a study).")
    ] = None,
    solver: Annotated[str, typer.Option(help="Pressure solver: wcsph or dfsph.")] = "dfsph",
    until: Annotated[float, typer.Option(help="Last non-dimensional time T.")] = 3.0,
    as_json: AsJson = False,
    plot: Annotated[Path | None, typer.Option(help="Write Z(T) against the data (PNG).")] = None,
) -> None:
    """The 2-D dam break's surge front against Martin & Moyce (1952), under refinement."""
    from motes.lab.dam_break import run_dam_break
    from motes.sph import PRESSURE_SOLVERS

    chosen = resolutions or [20, 40]
    if solver not in PRESSURE_SOLVERS:
        fail(f"--solver must be one of {', '.join(PRESSURE_SOLVERS)}, got {solver!r}")
    if any(not 5 <= r <= 400 for r in chosen):
        fail(f"--resolution must be between 5 and 400, got {chosen}")
    if not 0.5 <= until <= 3.0:
        fail(f"--until must be in [0.5, 3] (the tank is 4a long), got {until}")
    if plot is not None:
        writable_file(plot)
    report(run_dam_break(chosen, solver, until), as_json, plot)


@lab_app.command("field")
def lab_field(
    dt: Annotated[float, typer.Option(help="Step size.")] = 0.1,
    turns: Annotated[float, typer.Option(help="Revolutions to integrate.")] = 2.0,
    as_json: AsJson = False,
    plot: Annotated[
        Path | None, typer.Option(help="Write the field and trajectories (PNG).")
    ] = None,
) -> None:
    """The rotation field f(x, y) = (-y, x) and each method's trajectory from (1, 0)."""
    from motes.lab.field import run_field

    if not 0 < dt < 10 or not 0 < turns <= 100:
        fail(f"need 0 < --dt < 10 and 0 < --turns <= 100, got dt={dt}, turns={turns}")
    if plot is not None:
        writable_file(plot)
    report(run_field(dt=dt, turns=turns), as_json, plot)
