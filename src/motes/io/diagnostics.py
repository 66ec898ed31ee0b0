"""``OUT/diagnostics.csv``: one row of observables per frame, appended as it is finished.

The file is written whole (temporary name, then rename) when a run starts or resumes, and
one line is appended per frame (constant cost: rewriting it every frame grew with the
run). A run killed mid-line leaves that last line cut; a resume keeps only the rows of the
frames it continues from.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

from motes.io.atomic import atomic_path

__all__ = ["DiagnosticsWriter"]


class DiagnosticsWriter:
    """Collects one row per frame and keeps ``diagnostics.csv`` complete after every frame.

    Parameters
    ----------
    path : Path
    keep_frames : int
        Rows of an existing file to keep (resume): the first ``keep_frames``, one per frame.
    """

    def __init__(self, path: Path, keep_frames: int = 0) -> None:
        self.path = Path(path)
        self.rows: list[dict[str, float | int]] = []
        self.columns: list[str] = []
        if keep_frames and self.path.exists():
            with self.path.open(newline="") as file:
                reader = csv.DictReader(file)
                self.columns = list(reader.fieldnames or [])
                for index, row in enumerate(reader):
                    if index < keep_frames:
                        self.rows.append({k: _number(v) for k, v in row.items()})
        self._rewrite()

    def _rewrite(self) -> None:
        """The whole file, atomically: its header and the rows kept."""
        with atomic_path(self.path) as temporary, temporary.open("w", newline="") as file:
            if self.columns:
                writer = csv.DictWriter(file, fieldnames=self.columns)
                writer.writeheader()
                writer.writerows(_cells(item) for item in self.rows)

    def add(self, row: dict[str, float | int]) -> None:
        """Append a row (the first one also writes the header); rows are not kept in
    memory."""
        if not self.columns:
            self.columns, self.rows = list(row), [row]
            self._rewrite()
            return
        line = io.StringIO()
        csv.DictWriter(line, fieldnames=self.columns).writerow(_cells(row))
        with self.path.open("a", newline="") as file:
            file.write(line.getvalue())  # one write: a line is there whole or cut at the end


def _cells(row: dict[str, float | int]) -> dict[str, str | int]:
    """Floats as their repr (round-trips exactly)."""
    return {k: repr(v) if isinstance(v, float) else v for k, v in row.items()}


def _number(text: str) -> float | int:
    """A CSV cell back as the int or float (nan and inf included) it was written from."""
    try:
        return int(text)
    except ValueError:
        return float(text)
