"""``OUT/sweep.csv``: one row per run, rewritten atomically as runs finish."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

from motes.io.atomic import atomic_path
from motes.sweeps.plan import RunSpec

__all__ = ["failed_record", "write_table"]

LEADING = ["run_id", "index"]
TRAILING = ["seed", "status", "attempts", "wall_s", "frames", "error"]


def failed_record(spec: RunSpec, error: BaseException, attempts: int) -> dict[str, Any]:
    """The row of a run that failed for good, with its error on one line."""
    message = " ".join(str(error).split()) or type(error).__name__
    return {"run_id": spec.run_id, "index": spec.index, **spec.values, "seed": spec.seed,
            "status": "failed", "attempts": attempts, "wall_s": "", "frames": "",
            "error": f"{type(error).__name__}: {message}"[:500]}


def write_table(path: Path, specs: list[RunSpec], records: dict[int, dict[str, Any]]) -> None:
    """Write the rows known so far (finished or failed), in sweep order."""
    keys = list(specs[0].values) if specs else []
    observed: list[str] = []
    for record in records.values():
        for column in record:
            if column.startswith(("final_", "mean_")) and column not in observed:
                observed.append(column)
    columns = [*LEADING, *keys, *TRAILING, *sorted(observed)]
    with atomic_path(path) as temporary, temporary.open("w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        for index in sorted(records):
            row = dict(records[index])
            row.setdefault("attempts", 1)
            writer.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
    with atomic_path(path.with_suffix(".json")) as temporary:
        temporary.write_text(json.dumps([records[i] for i in sorted(records)], indent=1))
