"""Matplotlib helpers for headless figures."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

__all__ = ["figure"]


@contextmanager
def figure(path: Path, *, size: tuple[float, float] = (6.4, 4.8), dpi: int = 120) -> Iterator[Any]:
    """Yield ``(fig, ax)`` and save the figure to ``path`` on exit.

    The figure is a bare ``matplotlib.figure.Figure`` (drawn by Agg), not one of pyplot's:
    pyplot's backend is global, and switching it to Agg here would silence a notebook's
    own inline plots. The image is written to a temporary name and renamed, so a failed
    plot leaves no half-written file.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    ax = fig.subplots()
    yield fig, ax
    fig.tight_layout()
    path = Path(path)
    partial = path.with_name(f".{path.name}.partial")
    fig.savefig(partial, dpi=dpi, format=path.suffix.lstrip(".") or "png")
    partial.replace(path)
