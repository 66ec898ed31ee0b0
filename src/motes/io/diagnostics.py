"""``OUT/diagnostics.csv``: one row of observables per frame, rewritten atomically."""

from __future__ import annotations

import csv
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

    def add(self, row: dict[str, float | int]) -> None:
        """Append a row and rewrite the file."""
        if not self.columns:
            self.columns = list(row)
        self.rows.append(row)
        with atomic_path(self.path) as temporary, temporary.open("w", newline="") as file:
            writer = csv.DictWriter(file, fieldnames=self.columns)
            writer.writeheader()
            for item in self.rows:
                writer.writerow({k: repr(v) if isinstance(v, float) else v
                                 for k, v in item.items()})


def _number(text: str) -> float | int:
    """A CSV cell back as the int or float (nan and inf included) it was written from."""
    try:
        return int(text)
    except ValueError:
        return float(text)
