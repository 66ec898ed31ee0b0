"""The sponge scene: water books, saturation fields, the sinking wet front, resuming."""

from __future__ import annotations

import csv

import h5py
import numpy as np

from motes.runner import resume_run, run_scene
from motes.scene.load import load_scene

SHORT = ("simulation.frames=24",)  # 0.8 s: the pour soaks in, the front sinks


def _rows(out):
    with open(out / "diagnostics.csv") as handle:
        return list(csv.DictReader(handle))


def test_sponge_books_balance_and_saturation_stays_in_range(tmp_path):
    run_scene(load_scene("sponge", SHORT), tmp_path)
    rows = _rows(tmp_path)
    total = np.array([float(r["total_water"]) for r in rows])
    fed = np.array([float(r["fed_water"]) for r in rows])
    parts = np.array([[float(r[k]) for k in ("free_water", "absorbed_water", "buffered_water")]
                      for r in rows])
    # Free + pore + buffered water is what the tap fed in, to round-off.
    np.testing.assert_allclose(parts.sum(axis=1), total, rtol=1e-12)
    assert np.all(np.abs(total - fed) <= 1e-12 * max(fed.max(), 1.0))
    assert int(rows[-1]["absorbed_particles"]) > 100
    with h5py.File(tmp_path / "run.h5") as file:
        for name in file["frames"]:
            saturation = file["frames"][name]["models/porous/saturation"][()]
            assert np.all((saturation >= 0.0) & (saturation <= 1.0))
        last = file["frames"][sorted(file["frames"])[-1]]
        assert last["models/porous/saturation"][()].max() > 0.5
    # Poured on top, the wet front sinks.
    front = [float(r["wet_front"]) for r in rows if r["wet_front"] != "nan"]
    assert len(front) > 5 and front[-1] < front[0]


def test_resumed_sponge_continues_bit_for_bit(tmp_path):
    whole, part = tmp_path / "whole", tmp_path / "part"
    run_scene(load_scene("sponge", ("simulation.frames=8",)), whole)
    run_scene(load_scene("sponge", ("simulation.frames=4", "simulation.checkpoint_every=1")),
              part)
    resume_run(part, frames=8)
    with h5py.File(whole / "run.h5") as a, h5py.File(part / "run.h5") as b:
        last = sorted(a["frames"])[-1]
        for key in ("position", "models/porous/saturation", "models/porous/buffer"):
            np.testing.assert_array_equal(a["frames"][last][key][()], b["frames"][last][key][()])
