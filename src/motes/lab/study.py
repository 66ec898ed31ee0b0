"""The interface every lab study shares: plain data, tables, a figure.

How to add a study
------------------
Run it into a dataclass with :meth:`Study.to_json` (plain data for ``--json``),
:meth:`Study.tables` (what the terminal shows: :class:`StudyTable` records, formatted
already) and, if it has a figure, :meth:`Study.plot` with ``has_plot = True``. The
``motes lab`` command then only parses its options, runs the study and hands it to the
one report (:func:`motes.app.cli.lab.report`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Protocol

__all__ = ["Inline", "Study", "StudyTable"]


@dataclass(frozen=True)
class StudyTable:
    """One table of a study's report: a title, column headings, rows of text, and lines
    printed under it."""

    title: str
    columns: list[str]
    rows: list[list[str]]
    notes: list[str] = field(default_factory=list)


class Study(Protocol):
    """A finished lab study."""

    has_plot: ClassVar[bool]

    def to_json(self) -> dict[str, Any]:
        """The study as plain data."""

    def tables(self) -> list[StudyTable]:
        """The study as tables of text."""

    def plot(self, path: Path) -> None:
        """Write the study's figure (PNG)."""


class Inline:
    """Mixin: a study shown in Jupyter as its tables and its figure (:meth:`_repr_html_`)."""

    def _repr_html_(self) -> str:
        from motes.render.inline import figure_html, table_html

        study: Study = self  # type: ignore[assignment]
        parts = [table_html(t.columns, t.rows, t.title, t.notes) for t in study.tables()]
        if study.has_plot:
            parts.append(figure_html(study.plot, type(self).__name__, width=640))
        return "".join(parts)
