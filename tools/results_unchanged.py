"""Check that a refactoring changed no result: every built-in scene, run for a few frames
with its default seed, against numbers saved from the code before the change.

    python tools/results_unchanged.py --save    # record (before the change)
    python tools/results_unchanged.py           # compare (after it); exit 1 on a difference
    python tools/results_unchanged.py --add     # record new scenes, keep the saved ones

Recorded per scene, through the public output (``run.h5`` and ``diagnostics.csv``, so the
check does not depend on the internals it guards): every diagnostics column of every frame,
and the last frame's positions and velocities, and each further model's arrays, matched by
id. A quantity matches when it is within 1e-9 of its own scale (its largest magnitude).
"""

from __future__ import annotations

import argparse
import csv
import sys
import tempfile
from pathlib import Path

import numpy as np

from motes.app.runner import run_scene
from motes.io.runfile import read_frame, run_info
from motes.scene import builtin_scenes, load_scene

SHORT = {"particles": ("simulation.frames=3",),
         "md": ("steps=6", "thermo_every=2", "lattice.cells=4"),
         "vicsek": ("steps=6", "output_every=2"), "flock": ("simulation.frames=3",),
         "fluid": ("simulation.frames=3", "simulation.fps=1000")}
"""Overrides that make each kind of built-in scene run three frames quickly."""

SAVED = Path(__file__).resolve().parent / "results_before.npz"
TOLERANCE = 1e-9


def record(name: str) -> dict[str, np.ndarray]:
    """The numbers of one built-in scene's short run, keyed ``name/quantity``."""
    model = load_scene(name).scene.model
    loaded = load_scene(name, SHORT[model])
    numbers: dict[str, np.ndarray] = {}
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "run"
        run_scene(loaded, out)
        with open(out / "diagnostics.csv", newline="") as handle:
            rows = list(csv.DictReader(handle))
        for column in rows[0]:
            values = [float(row[column]) if row[column] not in ("", "nan") else np.nan
                      for row in rows]
            numbers[f"{name}/diagnostics/{column}"] = np.array(values)
        last = read_frame(out, int(run_info(out)["frame_count"]) - 1)
        order = np.argsort(last.arrays["id"], kind="stable")
        for key in ("id", "position", "velocity"):
            numbers[f"{name}/last/{key}"] = np.asarray(last.arrays[key])[order]
        for model_name, arrays in last.models.items():
            for key, value in arrays.items():
                numbers[f"{name}/models/{model_name}/{key}"] = np.asarray(value)
    return numbers


def compare(before: dict[str, np.ndarray], after: dict[str, np.ndarray]) -> list[str]:
    """Lines naming every quantity that differs, is missing or is new."""
    problems = []
    for key in sorted(set(before) | set(after)):
        if key not in after:
            problems.append(f"{key}: missing now")
        elif key not in before:
            problems.append(f"{key}: new (not in the saved numbers)")
        elif before[key].shape != after[key].shape:
            problems.append(f"{key}: shape {before[key].shape} -> {after[key].shape}")
        elif before[key].size:
            a, b = before[key].astype(np.float64), after[key].astype(np.float64)
            finite = ~np.isnan(a)
            if not np.array_equal(finite, ~np.isnan(b)):
                problems.append(f"{key}: NaN in other places")
                continue
            if not finite.any():
                continue
            scale = max(float(np.abs(a[finite]).max()), 1e-300)
            error = float(np.abs(a[finite] - b[finite]).max())
            if error > TOLERANCE * scale:
                problems.append(f"{key}: differs by {error:.3g} (scale {scale:.3g})")
    return problems


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--save", action="store_true", help="record instead of comparing")
    parser.add_argument("--add", action="store_true",
                        help="record the scenes the saved numbers lack, keeping the others")
    parser.add_argument("scenes", nargs="*", help="built-in scenes (default: all)")
    args = parser.parse_args()
    names = args.scenes or sorted(builtin_scenes())
    if args.add:
        saved = dict(np.load(SAVED))
        known = {key.split("/", 1)[0] for key in saved}
        new = [name for name in names if name not in known]
        for name in new:
            saved.update(record(name))
            print(f"ran {name}", flush=True)
        np.savez_compressed(SAVED, **saved)
        print(f"added {', '.join(new) or 'no scene'} to {SAVED}")
        return 0
    after: dict[str, np.ndarray] = {}
    for name in names:
        after.update(record(name))
        print(f"ran {name}", flush=True)
    if args.save:
        np.savez_compressed(SAVED, **after)
        print(f"saved {len(after)} quantities of {len(names)} scenes to {SAVED}")
        return 0
    saved = np.load(SAVED)
    before = {key: saved[key] for key in saved.files
              if key.split("/", 1)[0] in names}
    problems = compare(before, after)
    for line in problems:
        print(line)
    print(f"{len(names)} scenes, {len(after)} quantities: "
          f"{'no change' if not problems else f'{len(problems)} differ'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
