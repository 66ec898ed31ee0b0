"""One sweep run as a self-contained task: what a Dask worker executes.

A run is simulated into a private folder ``OUT/.partial/<run_id>-<token>`` and renamed to
``OUT/<run_id>`` only when it is complete (with ``result.json``), so a worker that dies
mid-run leaves nothing that looks finished, and a run that is executed twice (rescheduled
after a lost worker) still lands once.
"""

from __future__ import annotations

import csv
import json
import math
import os
import shutil
import time
import uuid
from pathlib import Path
from typing import Any

from motes.io.atomic import atomic_path
from motes.sweeps.plan import RunSpec

__all__ = ["RESULT_FILE", "read_result", "run_task", "summarize_diagnostics"]

RESULT_FILE = "result.json"
"""Written last into a finished run's folder: the run's row of sweep.csv."""

STILL_FILE = "last.png"
"""The run's last frame, for the contact sheet."""

BOOKKEEPING = {"frame", "step", "time"}
"""Diagnostics columns that are not observables."""


def summarize_diagnostics(path: Path) -> dict[str, float]:
    """``final_<column>`` and ``mean_<column>`` (over every row) of each observable."""
    with path.open(newline="") as file:
        rows = list(csv.DictReader(file))
    summary: dict[str, float] = {}
    if not rows:
        return summary
    for column in rows[0]:
        if column in BOOKKEEPING:
            continue
        try:
            values = [float(row[column]) for row in rows]
        except (TypeError, ValueError):
            continue
        finite = [v for v in values if math.isfinite(v)]
        summary[f"final_{column}"] = values[-1]
        summary[f"mean_{column}"] = sum(finite) / len(finite) if finite else math.nan
    return summary


def read_result(folder: Path) -> dict[str, Any] | None:
    """The record of a finished run folder, or None if it is not finished."""
    path = folder / RESULT_FILE
    if not path.is_file():
        return None
    try:
        result = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    return result if isinstance(result, dict) else None


def _still(folder: Path, render: dict[str, Any], width: int) -> None:
    import imageio.v3 as iio

    from motes.render.movie import MovieSettings, render_still
    from motes.scene.scenery import scenery_factory

    aspect = float(render.get("height", 540)) / float(render.get("width", 960))
    height = max(16, 2 * round(width * aspect / 2))
    settings = MovieSettings.from_scene(render, width=width, height=height)
    iio.imwrite(folder / STILL_FILE, render_still(
        folder, settings, scenery=scenery_factory(folder, settings.color_by)))


def run_task(scene_text: str, origin: str, spec: RunSpec, out_root: str,
             threads: int | None = None, still_width: int = 320) -> dict[str, Any]:
    """Simulate one run of a sweep into ``out_root/<run_id>`` and return its record.

    A folder that is already finished is not run again: its record is returned as is.
    Errors propagate (so the scheduler can retry); the record of a failed run is made by
    the caller from the final exception.
    """
    from motes.app.runner import run_scene
    from motes.scene.load import parse_scene

    root = Path(out_root)
    final = root / spec.run_id
    done = read_result(final)
    if done is not None:
        return done
    if threads is not None:
        import numba

        limit = int(numba.config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]
        numba.set_num_threads(max(1, min(threads, limit)))
    loaded = parse_scene(scene_text, origin, spec.overrides)
    partial = root / ".partial" / f"{spec.run_id}-{uuid.uuid4().hex[:8]}"
    start = time.perf_counter()
    try:
        result = run_scene(loaded, partial)
        render = loaded.scene.render.model_dump(mode="json")
        if still_width:
            _still(partial, render, still_width)
        record: dict[str, Any] = {
            "run_id": spec.run_id, "index": spec.index, **spec.values, "seed": spec.seed,
            "status": "ok", "wall_s": time.perf_counter() - start, "frames": result.frames,
            "error": "", **summarize_diagnostics(partial / "diagnostics.csv")}
        with atomic_path(partial / RESULT_FILE) as temporary:
            temporary.write_text(json.dumps(record))
        try:
            os.rename(partial, final)
        except OSError:
            # Someone else finished the same run first (a rescheduled duplicate): keep theirs.
            other = read_result(final)
            if other is None:
                raise
            shutil.rmtree(partial, ignore_errors=True)
            return other
        return record
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise
