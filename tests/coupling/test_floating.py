"""Archimedes for a floating 2-D slab (REFERENCES §7.3: a 2:1 slab is upright-stable):
``float-2d``'s box body, 0.2 m wide and 0.1 m tall (10 spacings), of density ratio s, in
its 0.5 m pool but in a tank 2 m wide (the scene's is 1 m), settles with draft s·H within
5 % (the issue's bound), averaged from 2 s to 4 s. It is let go at rest at its draft; the
draft comes from mass conservation (``motes.lab.validation.buoyancy.slab_drafts`` says how,
and why the wider tank). A slab twice as dense as water sinks and rests on the floor.
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.lab.validation.buoyancy import slab_drafts
from motes.scene.build import build_scene
from motes.scene.load import load_scene

S, HEIGHT = 0.01, 0.1


@pytest.mark.slow
# s = 0.5 runs in the validation suite's archimedes-slab case.
@pytest.mark.parametrize("ratio", [0.25, 0.75])
def test_a_floating_slab_settles_at_the_archimedes_draft(ratio):
    # In a 2 m tank: the 1 m tank's side walls bias the level (slab_drafts; s = 0.25 reads
    # +6.3 % there, +2.1 % in 2 m, −0.4 % in 4 m).
    _, drafts, tilts = slab_drafts(ratio, spacing=S, tank=2.0, frames=120)  # 4 s
    assert np.abs(tilts).max() < 0.05  # it stays upright
    assert np.mean(drafts[60:]) == pytest.approx(ratio * HEIGHT, rel=0.05)


@pytest.mark.slow
@pytest.mark.parametrize("coupling", [pytest.param("strong", marks=pytest.mark.xfail(
    strict=True, reason="since the samples carry hydrostatic pressure, one jolt at 1.75 s "
    "on the film under it: 0.3 mm and 10.4 mm/s against the 10 mm/s band (≤ 2.5 mm/s "
    "after 2.1 s; docs/rigid.md)")), pytest.param("weak", marks=pytest.mark.xfail(
    reason="the added-mass instability of a weak coupling throws the slab out of the "
           "water as the film under it closes (docs/rigid.md)", strict=True))])
def test_a_heavy_slab_sinks_and_rests_on_the_floor(coupling):
    # Density ratio 2 at H = 10 spacings. Bands set from the issue's "rests without
    # jitter": over the last half second its height changes by less than a tenth of a
    # spacing, it sinks or rises at under 1 cm/s and tilts less than 0.01 rad, and its
    # bottom is within a spacing of the floor (one row of water stays trapped under it at
    # this resolution). Sideways it may drift with the pool's sloshing: on that film
    # nothing holds it (measured: up to 1.6 cm/s).
    built = build_scene(load_scene("float-2d", ("bodies[0].density=2000",
                                                f"fluid.body_coupling={coupling}")).scene)
    world, slab = built.world, built.world.models["bodies"]
    heights, tilts, speeds = [], [], []
    for frame in range(60):  # 2 s; it reaches the floor at about 0.8 s
        world.advance_frame()
        assert slab.position[0, 1] < 0.56  # never thrown up out of the water
        if frame >= 45:
            heights.append(slab.position[0, 1])
            tilts.append(abs(float(slab.orientation[0])))
            speeds.append(abs(slab.velocity[0, 1]))
    assert np.ptp(heights) < 0.1 * S
    assert max(tilts) < 0.01 and max(speeds) < 0.01
    assert min(heights) >= HEIGHT / 2 and max(heights) - HEIGHT / 2 < S
