"""Porous cloth: a cloth whose nodes carry a porous sheet's water.

* **Sag** (the issue's check): a strip pinned at both ends under a tension ``T₀`` sags
  under node loads ``P = m g`` as the linear string model says — nodes ``d`` apart,
  ``T₀ (y_{k−1} − 2 y_k + y_{k+1}) / d = P`` gives the mid-span sag ``P d N² / (8 T₀)``
  for N spans (a discrete parabola: the static balance of a taut string, independent of
  the solver). Dry and with a uniform saturation, within 5 %; the wet/dry sag ratio is
  the weight ratio within 5 %. A slow-wicking fabric (K = 1e-14 m²) keeps the water
  where it was put over the test, so the loads stay uniform.
* Mass follows the water: every node weighs its dry mass plus its water (to 1e-12), a
  wet node is darker, ``wet_stiffness`` weakens the springs by saturation, and the
  cloth's momentum changes only by what its water's moves carry (zero in sum for moves
  between free nodes).
* A wet cloth world resumes bit for bit from its state at a frame.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from motes.lab.validation.wet_cloth import (
    DRY_MASS,
    SPACING,
    SPANS,
    STIFFNESS,
    mid_sag,
    node_load,
    string_tension,
)
from motes.lab.validation.wet_cloth import wet_strip as _strip


def test_a_wet_strip_sags_as_a_taut_string_by_its_weight():
    tension = string_tension()
    sags, loads = {}, {}
    for name, saturation in {"dry": 0.0, "wet": 0.8}.items():
        world = _strip(saturation)
        world.run(frames=40)  # 4 s: the damped strip is at rest
        sags[name], loads[name] = mid_sag(world), node_load(world)
        predicted = loads[name] * SPACING * SPANS**2 / (8 * tension)
        assert sags[name] == pytest.approx(predicted, rel=0.05), (name, sags[name], predicted)
    assert loads["wet"] > 2 * loads["dry"]  # a real difference to measure
    assert sags["wet"] / sags["dry"] == pytest.approx(loads["wet"] / loads["dry"], rel=0.05)


def test_node_masses_colours_and_springs_follow_the_water():
    world = _strip(0.5, permeability=1e-10, wet_stiffness=0.5)
    world.run(frames=5)
    cloth = world.model("cloth")
    sheet = world.model("cloth_water").sheets[0]  # type: ignore[attr-defined]
    mass = cloth.particles.mass  # type: ignore[attr-defined]
    assert np.allclose(mass - DRY_MASS, sheet.water, rtol=0, atol=1e-12 * mass.max())
    assert abs(mass.sum() - DRY_MASS * mass.size - sheet.water.sum()) < 1e-12 * mass.sum()
    color = cloth.particles.field("color")  # type: ignore[attr-defined]
    darkest = np.argmax(sheet.saturation)
    assert color[darkest, 0] < 0.8 * (1 - 0.5 * sheet.saturation[darkest]) + 1e-12
    springs = cloth.system.forces[1]  # type: ignore[attr-defined]
    # Half as stiff when saturated: at S ≈ 0.5 about three quarters of the dry stiffness.
    assert springs.stiffness_now.max() < STIFFNESS
    assert springs.stiffness_now.min() > 0.5 * STIFFNESS


def test_water_moves_keep_the_cloths_momentum():
    count = (SPANS + 1) * 2
    world = _strip(np.linspace(0.1, 0.9, count), permeability=1e-9, pinned=False, seed=1)
    cloth, water = world.model("cloth"), world.model("cloth_water")
    coupling = world.couplings[0]
    coupling.publish(0.0)
    before = cloth.momentum()
    sheet = water.sheets[0]  # type: ignore[attr-defined]
    start = sheet.water.copy()
    water.step(0.0, 0.5)  # uneven: water moves along the strip, carrying momentum
    coupling.exchange(0.5, 0.5)
    assert sheet.drip.sum() == 0.0
    assert np.abs(sheet.water - start).max() > 0.01 * sheet.capacity.max()  # it moved
    particles = cloth.particles  # type: ignore[attr-defined]
    scale = float(np.abs(particles.mass[:, None] * particles.velocity).sum())
    assert np.abs(cloth.momentum() - before).max() < 1e-12 * scale


def test_a_wet_cloth_world_resumes_bit_for_bit():
    world = _strip(0.3, permeability=1e-9)
    world.run(frames=3)
    saved = copy.deepcopy(world.state_dict())
    world.run(frames=3)
    other = _strip(0.3, permeability=1e-9)
    other.load_state_dict(saved)
    other.run(frames=3)
    for name in ("cloth", "cloth_water"):
        a, b = world.model(name), other.model(name)
        assert np.array_equal(a.frame_arrays()["position"], b.frame_arrays()["position"])
    assert np.array_equal(world.model("cloth_water").frame_arrays()["water"],
                          other.model("cloth_water").frame_arrays()["water"])
    assert np.array_equal(world.model("cloth").particles.velocity,  # type: ignore[attr-defined]
                          other.model("cloth").particles.velocity)  # type: ignore[attr-defined]
