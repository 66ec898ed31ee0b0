"""``model = "fluid"`` scenes: what a run writes, resuming, and bad input."""

from __future__ import annotations

import csv

import h5py
import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.scene.load import load_scene

SMALL = ("fluid.spacing=0.0146", "simulation.frames=4")


def test_dam_break_run_names_the_model_and_writes_the_front(tmp_path):
    run_scene(load_scene("dam-break-2d", SMALL), tmp_path)
    with h5py.File(tmp_path / "run.h5") as file:
        assert file.attrs["model"] == "fluid"
    with open(tmp_path / "diagnostics.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 5
    front = [float(r["front"]) for r in rows]
    assert front[0] == pytest.approx(0.146 - 0.5 * 0.0146)  # the column's face, in metres
    assert np.all(np.diff(front) >= 0) and front[-1] > front[0]
    assert all(float(r["mean_density_error"]) < 1e-2 for r in rows)


def test_resumed_fluid_run_continues_bit_for_bit(resumes_bit_for_bit):
    resumes_bit_for_bit("dam-break-2d", SMALL[:1])


@pytest.mark.parametrize(("override", "message"), [
    ("blocks[0].upper=[0.7, 0.2]", "reaches outside the container"),
    ("blocks[0].upper=[0.146, 0.2, 0.1]", "must have 2 components"),
    ("front_axis=z", "does not exist in 2-D"),
    ("fluid.solver=iisph", "Input should be 'wcsph' or 'dfsph'"),
])
def test_bad_fluid_scenes_say_what_is_wrong(override, message):
    with pytest.raises(ValueError, match=message):
        load_scene("dam-break-2d", (override,))


@pytest.mark.parametrize("change, key", [
    (("upper = [0.146, 0.292]", "upper = [0.146, 9.0]"), "blocks[0]: reaches outside"),
    (("min_step = 1e-06", "min_step = 1.0"), "simulation.min_step: exceeds"),
])
def test_cross_field_errors_name_their_key_and_line(change, key):
    from motes.scene.load import SceneError, parse_scene
    from motes.scene.toml_text import locate

    text = load_scene("dam-break-2d").resolved_toml().replace(*change, 1)
    with pytest.raises(SceneError) as caught:
        parse_scene(text, "db.toml")
    message = str(caught.value)
    path = key.split(":")[0]
    loc = tuple(int(p) if p.isdigit() else p for p in
                path.replace("[", ".").replace("]", "").split("."))
    assert message.startswith(f"db.toml:{locate(text, loc)}: {key}"), message


def test_wcsph_acoustic_step_limit_is_a_key_that_moves_the_front_by_less_than_a_spacing():
    from motes.scene.build import build_scene

    def run(courant):
        world = build_scene(load_scene("dam-break-2d", (
            SMALL[0], "simulation.frames=12", "fluid.solver=wcsph",
            f"fluid.acoustic_courant={courant}")).scene).world
        pressure = world.primary.stepper.pressure
        assert pressure.max_step(0.0146) == pytest.approx(courant * 0.0146
                                                          / pressure.sound_speed)
        for _ in range(12):
            world.advance_frame()
        # The front of the surge's body: the fifth particle from the tip (the lone tip
        # particles run ahead of it by up to a spacing, step rule or not).
        return world.steps, np.sort(world.primary.particles.position[:, 0])[-5]

    (safe_steps, safe_front), (long_steps, long_front) = run(0.4), run(0.75)
    assert long_steps < 0.7 * safe_steps  # the acoustic limit was the one that bound
    # SPlisHSPlasH's WCSPH has no acoustic limit; 0.75 is its 1 ms step at 59,319 particles
    # (docs/benchmarks.md). A spacing is the resolution of the front.
    assert abs(long_front - safe_front) < 0.0146
    with pytest.raises(ValueError, match="acoustic_courant"):
        load_scene("dam-break-2d", ("fluid.acoustic_courant=1.5",))
