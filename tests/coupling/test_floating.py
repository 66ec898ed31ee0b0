"""Archimedes for a floating 2-D slab (REFERENCES §7.3: a 2:1 slab is upright-stable): the
``float-2d`` scene — a box body 0.2 m wide and 0.1 m tall (10 spacings), density ratio s,
in a pool 0.5 m deep in a 1 m tank — settles with draft s·H, within 5 % (the issue's
bound), averaged from 2 s to 4 s. It is let go at rest with its bottom s·H under the
still water: where it then settles is its own equilibrium (a wrong buoyancy moves it
there within a heave period, ~0.4 s), and it bobs by ±1 % instead of the ±25 % it bobs
dropped onto the water from above (which left the 2–4 s mean ±5 % to chance).

The water level comes from mass conservation, not from the free surface (SPH's top row
sits a third of a spacing below where the lattice put it, and the pool's sloshing moves
it by millimetres): the fluid keeps its rest density (DFSPH, mean error 1e-4) and fills
the tank's width W = 1 m, so its N s² of area and the slab's submerged part fill the tank
to ``h = (N s² + w d)/W``, and the draft of a slab of width w whose bottom is at y_b is
``d = h − y_b``, i.e. ``d = (N s² − W y_b)/(W − w)``.
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.scene.build import build_scene
from motes.scene.load import load_scene

S, TANK, WIDTH, HEIGHT = 0.01, 1.0, 0.2, 0.1


@pytest.mark.slow
# s = 0.5 runs in CI as the validation suite's archimedes-slab case (tests/lab).
@pytest.mark.parametrize("ratio", [pytest.param(0.25, marks=pytest.mark.xfail(
    strict=True, reason="+8.8 %: its draft is 2.5 spacings, and the water level's "
    "definition alone moves it by ±0.4 spacing (docs/rigid.md)")), 0.75])
def test_a_floating_slab_settles_at_the_archimedes_draft(ratio):
    centre = 0.5 - ratio * HEIGHT + HEIGHT / 2
    built = build_scene(load_scene("float-2d", (f"bodies[0].density={1000 * ratio}",
                                                f"bodies[0].position=[0.5,{centre}]")).scene)
    world, slab = built.world, built.world.models["bodies"]
    area = world.primary.particles.n * S**2
    drafts, tilts = [], []
    for frame in range(120):  # 4 s
        world.advance_frame()
        angle = float(slab.orientation[0])
        bottom = (slab.position[0, 1] - HEIGHT / 2 * abs(np.cos(angle))
                  - WIDTH / 2 * abs(np.sin(angle)))
        tilts.append(abs(angle))
        if frame >= 60:
            drafts.append((area - TANK * bottom) / (TANK - WIDTH))
    assert max(tilts) < 0.05  # it stays upright
    assert np.mean(drafts) == pytest.approx(ratio * HEIGHT, rel=0.05)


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
