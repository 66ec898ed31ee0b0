"""The lecture's notebooks (examples/notebooks) run top to bottom in a fresh kernel, each
within its time budget, and are stored without outputs."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat", reason="nbformat is in the dev extra")
nbclient = pytest.importorskip("nbclient", reason="nbclient is in the dev extra")

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "examples" / "notebooks")
                   .glob("*.ipynb"))
BUDGET = 120.0
"""Seconds each notebook may take on 2 cores (the issue's "a couple of minutes")."""


def test_there_are_notebooks():
    assert len(NOTEBOOKS) >= 4


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_a_notebook_is_stored_without_outputs(path):
    book = nbformat.read(path, as_version=4)
    code = [c for c in book.cells if c.cell_type == "code"]
    assert code and all(not c.outputs and c.execution_count is None for c in code)


def _execute(path: Path, folder: Path) -> tuple[object, float]:
    """Run one notebook in a fresh kernel whose working folder is ``folder``; the executed
    notebook and its wall time."""
    book = nbformat.read(path, as_version=4)
    started = time.perf_counter()
    client = nbclient.NotebookClient(book, timeout=int(BUDGET), kernel_name="python3",
                                     resources={"metadata": {"path": str(folder)}})
    # One Numba thread: the test's other worker has the other core.
    client.execute(env={**os.environ, "NUMBA_NUM_THREADS": "1"})
    return book, time.perf_counter() - started


@pytest.mark.slow
@pytest.mark.ci
@pytest.mark.parametrize("path", NOTEBOOKS[::-1], ids=[p.stem for p in NOTEBOOKS[::-1]])
def test_a_notebook_runs_top_to_bottom_within_its_budget(tmp_path, path):
    """One test a notebook, the last first: the later topics (fluids, porous bodies) take
    longest, and the two workers take them in turn."""
    book, seconds = _execute(path, tmp_path)
    assert seconds < BUDGET, f"{path.name} took {seconds:.0f} s"
    shown = [o for c in book.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in shown if o.output_type == "error"], path.name
    # Each ends in a picture or a movie: a figure of its own (matplotlib's inline PNG)
    # or a Run's or a study's display (the video or the plot as data URIs).
    data = [o.get("data", {}) for o in shown
            if o.output_type in ("execute_result", "display_data")]
    html = "".join(d.get("text/html", "") for d in data)
    assert ("data:image/png;base64," in html or "data:video/mp4;base64," in html
            or any("image/png" in d for d in data)), path.name
