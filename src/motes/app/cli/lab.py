"""``motes lab``: the integrator lab's studies."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from motes.app.cli.app import lab_app
from motes.app.cli.common import fail, print_json, writable_file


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
        writable_file(plot)
    study = run_convergence(system.value)
    if plot is not None:
        plot_convergence(study, plot)
    if as_json:
        print_json(study.to_json())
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
        writable_file(plot)
    study = run_stability(k)
    if plot is not None:
        plot_stability(study, plot)
    if as_json:
        print_json(study.to_json())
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
        print_json(study.to_json())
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
        writable_file(plot)
    curves = refinement_study(chosen, solver, until)
    if plot is not None:
        plot_study(curves, plot)
    data = study_json(curves, until)
    if as_json:
        print_json(data)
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
        writable_file(plot)
    study = run_field(dt=dt, turns=turns)
    if plot is not None:
        plot_field(study, plot)
    if as_json:
        print_json(study.to_json())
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
