"""The validation report: a terminal table, ``validation.md`` and one figure per case."""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import Any

from motes.lab.study import StudyTable
from motes.lab.validation.case import Figure
from motes.lab.validation.suite import CaseResult, SuiteResult

__all__ = ["summary_table", "write_report"]

MARK = {"pass": "pass", "fail": "FAIL", "error": "ERROR", "skip": "skipped"}


def _number(value: float) -> str:
    return f"{value:.4g}"


def summary_table(suite: SuiteResult) -> StudyTable:
    """One row per case: reference and source, measured, reference value, band, verdict."""
    rows = []
    for result in suite.results:
        case, outcome = result.case, result.outcome
        if outcome is None:
            rows.append([case.name, f"{case.reference} ({case.source})", "—", "—", "—",
                         f"{MARK[result.status]}: {result.message}"])
            continue
        rows.append([case.name, f"{case.reference} ({case.source})", _number(outcome.measured),
                     _number(outcome.expected), outcome.tolerance, MARK[result.status]])
    counts = suite.counts()
    notes = [f"{counts['pass']} passed, {counts['fail'] + counts['error']} failed, "
             f"{counts['skip']} skipped ({'quick' if suite.quick else 'full'} suite)"]
    return StudyTable(title="motes validation",
                      columns=["case", "reference (source)", "measured", "reference",
                               "tolerance", "result"], rows=rows, notes=notes)


def plot_figure(figure: Figure, title: str, path: Path) -> None:
    """Draw one case's figure (PNG)."""
    from matplotlib.figure import Figure  # not pyplot: its backend is global

    styles: dict[str, dict[str, Any]] = {
        "line": {"linestyle": "-"}, "dashed": {"linestyle": "--", "color": "0.3"},
        "points": {"linestyle": "none", "marker": "o", "mfc": "none"}}
    fig = Figure(figsize=(5.6, 3.6), dpi=100)
    axes = fig.subplots()
    for series in figure.series:
        axes.plot(series.x, series.y, label=series.label, **styles[series.style])
    if figure.log_x:
        axes.set_xscale("log")
    if figure.log_y:
        axes.set_yscale("log")
    axes.set(xlabel=figure.xlabel, ylabel=figure.ylabel, title=title)
    axes.title.set_fontsize(9)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)


def _section(result: CaseResult, images: str) -> list[str]:
    case, outcome = result.case, result.outcome
    lines = [f"### {case.name}: {case.title}", "",
             f"- **Reference**: {case.reference} — {case.source}",
             f"- **Result**: {MARK[result.status]} ({result.seconds:.1f} s)"]
    if outcome is None:
        return [*lines, f"- {result.message}", ""]
    lines += [f"- **Measured** {_number(outcome.measured)} against {_number(outcome.expected)}"
              f", tolerance {outcome.tolerance}", f"- {outcome.summary}"]
    lines += [f"- {name}: {value}" for name, value in outcome.rows]
    if outcome.figure is not None:
        lines += ["", f"![{case.name}]({images}/{case.name}.png)"]
    return [*lines, ""]


def write_report(suite: SuiteResult, out: Path, command: str) -> Path:
    """Write ``out/validation.md`` and its figures in ``out/validation/``; return the page."""
    images = out / "validation"
    images.mkdir(parents=True, exist_ok=True)
    for result in suite.results:
        if result.outcome is not None and result.outcome.figure is not None:
            plot_figure(result.outcome.figure, result.case.title,
                        images / f"{result.case.name}.png")
    table = summary_table(suite)
    today = dt.date.today().isoformat()
    lines = ["# Validation", "",
             "Every case runs motes and compares it with something motes did not make: an "
             "analytic solution, a conservation law, a published measurement or another "
             "code's output. Tolerances are fixed in the cases (`src/motes/lab/validation/`) "
             "and say where they come from.", "",
             f"Generated {today} by `{command}`: {table.notes[0]}.", "",
             "| " + " | ".join(table.columns) + " |",
             "|" + "---|" * len(table.columns)]
    lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |"
              for row in table.rows]
    lines += ["", "## Cases", ""]
    for result in suite.results:
        lines += _section(result, images.name)
    page = out / "validation.md"
    page.write_text("\n".join(lines))
    return page
