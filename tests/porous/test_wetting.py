"""Porous scenes: water books, saturation fields, wet fronts, resuming, export, looks."""

from __future__ import annotations

import csv

import h5py
import numpy as np
import pytest
from plyfile import PlyData

from motes.app.runner import run_scene
from motes.coupling import Wetting
from motes.io.export import export_run
from motes.porous import MATERIALS, PorousBody
from motes.scene.build import build_scene
from motes.scene.fluid.porous import porous_models
from motes.scene.load import load_scene

POROUS_SCENES = {"sponge": ("simulation.frames=24",),
                 "wicking": ("simulation.frames=15",),  # 1.5 s of rise
                 "soak": ("simulation.frames=9",)}  # the splash hits the ring
FRONT = {"sponge": "sinks", "wicking": "climbs", "soak": None}


def _rows(out):
    with open(out / "diagnostics.csv") as handle:
        return list(csv.DictReader(handle))


@pytest.mark.parametrize("name", sorted(POROUS_SCENES))
def test_water_books_balance_and_pore_water_stays_in_range(tmp_path, name):
    loaded = load_scene(name, POROUS_SCENES[name])
    run_scene(loaded, tmp_path)
    rows = _rows(tmp_path)
    total = np.array([float(r["total_water"]) for r in rows])
    fed = np.array([float(r["fed_water"]) for r in rows])
    # All the water (free, in pores, buffered) is what there was plus what the tap fed in,
    # to round-off.
    start = total[0] - fed[0]
    assert np.all(np.abs(total - fed - start) <= 1e-12 * total.max())
    assert int(rows[-1]["absorbed_particles"]) > 30
    wetting = next(c for c in build_scene(loaded.scene).world.couplings
                   if isinstance(c, Wetting))
    capacity = np.concatenate([np.full(b.n, b.capacity) for b in wetting.bodies])
    with h5py.File(tmp_path / "run.h5") as file:
        for frame in file["frames"]:
            # The raw pore water, not the saturation (which is clipped to [0, 1]).
            models = file["frames"][frame]["models/porous"]
            water, buffer = models["water"][()], models["buffer"][()]
            assert np.all((water >= 0.0) & (water <= capacity * (1 + 1e-12))), frame
            assert np.all(buffer >= 0.0), frame
        last = file["frames"][sorted(file["frames"])[-1]]
        assert last["models/porous/saturation"][()].max() > 0.5
    # Poured on top, the sponge's wet front sinks; the strip's climbs from the pool.
    front = [float(r["wet_front"]) for r in rows if r["wet_front"] != "nan"]
    assert len(front) > 2
    if FRONT[name] == "sinks":
        assert front[-1] < front[0]
    elif FRONT[name] == "climbs":
        assert front[-1] > front[0]


def test_resumed_sponge_continues_bit_for_bit(resumes_bit_for_bit):
    resumes_bit_for_bit("sponge", split=4, total=8)


def test_porous_samples_export_their_saturation(tmp_path):
    run_scene(load_scene("sponge", ("simulation.frames=6",)), tmp_path)
    export_run(tmp_path, ("ply",))
    vertex = PlyData.read(tmp_path / "export/ply/porous_000006.ply")["vertex"]
    with h5py.File(tmp_path / "run.h5") as file:
        saturation = file["frames/000006/models/porous/saturation"][()]
    np.testing.assert_array_equal(vertex["saturation"], saturation)


def test_wet_samples_render_darker_and_glossier():
    body = PorousBody(position=np.array([[0.0, 0.0], [0.01, 0.0]]), spacing=0.01,
                      material=MATERIALS["sponge"], gravity=(0.0, -9.81),
                      initial_saturation=np.array([0.0, 1.0]))
    arrays = porous_models([body])["porous"]
    dry, wet = arrays["color"]
    np.testing.assert_allclose(dry, MATERIALS["sponge"].dry_color)
    np.testing.assert_allclose(wet, dry * (1 - MATERIALS["sponge"].wet_darkening))
    assert arrays["gloss"][1] > arrays["gloss"][0]


def test_column_pressure_is_the_weight_of_the_water_above():
    """ρ0 g h under a block h deep, half that half-way up, nothing beside it; a gap in
    the column (a drop above the air) adds only the drop."""
    from motes.coupling.wetting import column_pressure
    from motes.sph import fluid_block

    d, g = 0.005, 9.81
    block = fluid_block([0.0, 0.1], [0.2, 0.2], d)
    drop = np.array([[0.0525, 0.35]])
    position = np.concatenate([block, drop])
    mass = np.full(len(position), 1000.0 * d * d)
    points = np.array([[0.0525, 0.1], [0.1025, 0.15], [0.3, 0.1], [0.0525, 0.3]])
    pressure = column_pressure(position, mass, points, np.array([0.0, -g]), d, 1000.0)
    np.testing.assert_allclose(pressure, [1000 * g * (0.1 + d), 1000 * g * 0.05, 0.0,
                                          1000 * g * d], rtol=1e-12)
