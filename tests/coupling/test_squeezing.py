"""Soft porous bodies: a saturated sponge squeezed between two plates.

* **Squeeze release** (the issue's check): water and the sponge's skeleton are both
  incompressible, so squeezing a saturated sponge from volume V₀ to V = f V₀ (measured
  here as the convex hull of its nodes, apart from the code's own volume measure) must
  release ``ρ_w (V₀ − V)`` of water — ``(1 − f)/φ`` of its pore water; with pores that
  keep a fixed share φ of the volume (``pores = "proportional"``, the issue's model) it
  is ``(1 − f)``. Tolerance 10 % (the issue's band). Gravity is off, so nothing drains
  but what the squeeze pushes out.
* The water books (pores, buffered, dripping) hold to 1e-12 through squeeze and release;
  node mass minus dry mass is the water held; let go, the sponge takes nothing back (no
  water touches it) and its saturation falls as its pores open.
* The lattice measure: J = f for a uniform compression, in 2-D and 3-D.

The pressed sponge is the validation suite's ``squeeze-release`` case's
(:func:`motes.lab.validation.squeeze.pressed_sponge`).
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.lab.validation.squeeze import hull_volume, pressed_sponge
from motes.porous.lattice import cell_volumes, lattice_cells, lattice_springs, volume_ratio
from motes.sph import fluid_block

SPACING = 0.01


@pytest.mark.parametrize("dim", [2, 3])
def test_volume_ratio_of_a_uniform_compression(dim):
    position = fluid_block(np.zeros(dim), [0.05] * dim, SPACING)
    cells = lattice_cells(position, SPACING)
    rest = cell_volumes(position, cells)
    assert len(cells) == 4**dim and np.allclose(rest, SPACING**dim, rtol=1e-12)
    squashed = position * np.r_[np.ones(dim - 1), 0.7]
    assert np.allclose(volume_ratio(cell_volumes(squashed, cells), cells, rest, len(squashed)),
                       0.7, rtol=1e-12)
    assert len(lattice_springs(position, SPACING)) == (
        2 * 5 * 4 + 2 * 16 if dim == 2 else 3 * 100 + 6 * 80 + 4 * 64)


@pytest.mark.parametrize(("dim", "squeeze", "pores"), [
    (2, 0.4, "skeleton"), (2, 0.4, "proportional"),
    pytest.param(3, 0.4, "skeleton", marks=pytest.mark.slow)])  # 3-D: 10 s
def test_squeezing_releases_the_volume_it_loses(dim, squeeze, pores):
    sponge = pressed_sponge(dim, squeeze, pores)
    body, nodes = sponge.body, sponge.nodes
    start = body.total_water()
    hull0 = hull_volume(nodes.particles.position)
    t, released = sponge.run(1.6)
    f = hull_volume(nodes.particles.position) / hull0
    pore_water = start  # saturated: all of it in the pores
    # The skeleton kept: the volume lost; the pores a fixed share φ: that share of it.
    expected = (1.0 - f) / (body.material.porosity if pores == "skeleton" else 1.0)
    assert 0.4 < f < 0.75
    assert released / pore_water == pytest.approx(expected, rel=0.10)
    print(f"dim {dim} {pores}: f = {f:.3f}, released {released / pore_water:.4f} of the "
          f"pore water against {expected:.4f}")
    assert abs(body.total_water() + released - start) < 1e-12 * start
    assert float(body.buffer.sum()) < 0.01 * released  # what the squeeze freed has left
    dry = body.material.solid_density * body.volume
    assert np.allclose(nodes.particles.mass - dry, body.water + body.buffer + body.drip,
                       rtol=0, atol=1e-15)
    # Let go: it opens again and takes nothing back.
    held = float(body.water.sum() + body.buffer.sum())
    _, more = sponge.run(2.8, t)
    assert float(body.water.sum() + body.buffer.sum()) <= held * (1 + 1e-12)
    assert abs(body.total_water() + released + more - start) < 1e-12 * start
    assert float(body.saturation.mean()) < 1.0 - 0.8 * (1.0 - f)


def test_a_sponge_that_folds_stops_with_the_reason():
    sponge = pressed_sponge(2, 0.5)  # half its height: the lattice folds
    with pytest.raises(FloatingPointError, match="soft body sponge folded at t = "):
        sponge.run(1.6)
