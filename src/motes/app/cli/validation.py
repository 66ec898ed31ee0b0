"""``motes lab validation``: run every validation case, print the table, write the report."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from motes.app.cli.app import lab_app
from motes.app.cli.common import fail, print_json


@lab_app.command("validation")
def lab_validation(
    out: Annotated[Path | None, typer.Option(
        "--out", "-o", help="Folder for validation.md and its figures.")] = None,
    quick: Annotated[bool, typer.Option(
        "--quick", help="Coarse versions of the cases (a few minutes on 2 cores).")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")
                       ] = False,
    only: Annotated[list[str] | None, typer.Option(
        "--case", help="Run only this case (repeat for several).")] = None,
) -> None:
    """Run motes against analytic solutions, conservation laws, measurements and LAMMPS.

    Exit code 1 if any case fails; cases that cannot run here (LAMMPS missing) are skipped,
    saying why.
    """
    from motes.lab.validation import CASES

    unknown = [name for name in only or [] if name not in CASES]
    if unknown:
        fail(f"unknown --case {', '.join(unknown)}; choose from {', '.join(CASES)}")
    if out is not None and out.exists() and not out.is_dir():
        fail(f"cannot write the report into {out}: it is a file")
    if out is not None and not out.parent.exists():
        fail(f"cannot write the report into {out}: folder {out.parent} does not exist")
    from motes.lab.validation.report import summary_table, write_report
    from motes.lab.validation.suite import run_suite

    chosen = [CASES[name] for name in only] if only else list(CASES.values())
    progress, stop = _progress(len(chosen), as_json)
    try:
        suite = run_suite(chosen, quick, progress)
    finally:
        if stop is not None:
            stop()
    if out is not None:
        command = "motes lab validation" + (" --quick" if quick else "") + f" -o {out}"
        write_report(suite, out, command)
    if as_json:
        print_json(suite.to_json())
    else:
        from rich.console import Console
        from rich.table import Table

        table = summary_table(suite)
        shown = Table(title=table.title)
        for index, column in enumerate(table.columns):
            shown.add_column(column, overflow="fold", no_wrap=index == 0)
        for row in table.rows:
            shown.add_row(*row)
        console = Console()
        if not console.is_terminal:  # a log or a pipe: wide enough for the sources
            console = Console(width=160)
        console.print(shown)
        for note in table.notes:
            console.print(note, highlight=False)
    if suite.failed:
        sys.exit(1)


def _progress(total: int, quiet: bool):  # type: ignore[no-untyped-def]
    """Before each case: a rich bar on a terminal, a line on stderr elsewhere
    (``[3/20] rk4-order``), nothing with ``--json`` off a terminal."""
    from rich.console import Console

    console = Console(stderr=True)
    if console.is_terminal:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

        bar = Progress(TextColumn("validation"), BarColumn(), MofNCompleteColumn(),
                       TextColumn("{task.description}"), console=console, transient=True)
        task = bar.add_task("", total=total)
        bar.start()

        def advance(name: str, index: int) -> None:
            bar.update(task, completed=index, description=name)

        return advance, bar.stop

    def show(name: str, index: int) -> None:
        if not quiet:
            console.print(f"[{index + 1}/{total}] {name}", highlight=False)

    return show, None
