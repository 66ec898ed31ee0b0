"""HTML fragments for Jupyter's rich display: tables, figures and movies, inline.

Figures and movies are embedded as data URIs, so a saved notebook shows them offline, in
JupyterLab and in VS Code alike (no server, no widget library). A movie larger than
``MOVIE_LIMIT`` is linked by its path instead, to keep notebooks small.
"""

from __future__ import annotations

import base64
import html
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

__all__ = ["MOVIE_LIMIT", "figure_html", "image_html", "movie_html", "table_html"]

MOVIE_LIMIT = 40 * 2**20
"""Largest movie embedded in a notebook, bytes."""


def image_html(png: bytes, alt: str, width: int | None = None) -> str:
    """``<img>`` of PNG bytes as a data URI."""
    size = f' width="{width}"' if width else ""
    return (f'<img alt="{html.escape(alt)}"{size} '
            f'src="data:image/png;base64,{base64.b64encode(png).decode()}"/>')


def figure_html(plot: Callable[[Path], None], alt: str, width: int | None = None) -> str:
    """``<img>`` of the PNG that ``plot(path)`` writes (a temporary file, removed)."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "figure.png"
        plot(path)
        return image_html(path.read_bytes(), alt, width)


def movie_html(path: Path, width: int = 640) -> str:
    """``<video>`` (MP4) or ``<img>`` (GIF) of a movie file, embedded up to
    :data:`MOVIE_LIMIT`, a link beyond it."""
    size = path.stat().st_size
    if size > MOVIE_LIMIT:
        return (f'<p>movie: <a href="{html.escape(path.as_posix())}">{html.escape(path.name)}'
                f"</a> ({size / 2**20:.0f} MiB, too large to embed)</p>")
    data = base64.b64encode(path.read_bytes()).decode()
    if path.suffix == ".gif":
        return f'<img alt="movie" width="{width}" src="data:image/gif;base64,{data}"/>'
    return (f'<video width="{width}" controls autoplay loop muted playsinline '
            f'src="data:video/mp4;base64,{data}"></video>')


def table_html(columns: Sequence[str], rows: Sequence[Sequence[object]], title: str = "",
               notes: Sequence[str] = ()) -> str:
    """A small ``<table>``, its cells escaped, with an optional caption and notes."""
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in columns)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in row) + "</tr>"
                   for row in rows)
    caption = f"<caption>{html.escape(title)}</caption>" if title else ""
    under = "".join(f"<p>{html.escape(n)}</p>" for n in notes)
    return f"<table>{caption}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>{under}"
