"""Matplotlib helpers for headless figures."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

__all__ = ["figure"]


@contextmanager
def figure(path: Path, *, size: tuple[float, float] = (6.4, 4.8), dpi: int = 120) -> Iterator[Any]:
    """Yield ``(fig, ax)`` on the non-interactive Agg canvas and save it to ``path`` on exit.

    The image is written to a temporary name and renamed, so a failed plot leaves no
    half-written file.
    """
    import matplotlib as mpl

    mpl.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=size)
    try:
        yield fig, ax
        fig.tight_layout()
        path = Path(path)
        partial = path.with_name(f".{path.name}.partial")
        fig.savefig(partial, dpi=dpi, format=path.suffix.lstrip(".") or "png")
        partial.replace(path)
    finally:
        plt.close(fig)
