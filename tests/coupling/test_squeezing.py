"""Soft porous bodies: a saturated sponge squeezed between two plates.

* **Squeeze release** (the issue's check): water and the sponge's skeleton are both
  incompressible, so squeezing a saturated sponge from volume V₀ to V = f V₀ (measured
  here as the convex hull of its nodes, apart from the code's own volume measure) must
  release ``ρ_w (V₀ − V)`` of water — ``(1 − f)/φ`` of its pore water. Tolerance 10 %
  (the issue's band); with φ = 0.9 this is 11 % more than the issue's ``(1 − f)``, which
  holds in the limit φ → 1 (reported beside it). Gravity is off, so nothing drains but
  what the squeeze pushes out.
* The water books (pores, buffered, dripping) hold to 1e-12 through squeeze and release;
  node mass minus dry mass is the water held; let go, the sponge takes nothing back (no
  water touches it) and its saturation falls as its pores open.
* The lattice measure: J = f for a uniform compression, in 2-D and 3-D.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from motes.coupling import Squeezing
from motes.forces import DampedSprings
from motes.geometry.keyframes import Keyframes
from motes.particles import ParticleModel, ParticleSystem
from motes.particles.pins import MovingPins
from motes.porous import MATERIALS, PorousBody, PorousModel
from motes.porous.lattice import cell_volumes, lattice_cells, lattice_springs, volume_ratio
from motes.sph import fluid_block
from motes.state import FieldSpec, Particles

SPACING = 0.01
STIFFNESS = 50.0  # N/m: E ≈ 5 kPa, a soft foam
STEP = 1.0 / 60.0


def _sponge(dim: int, squeeze: float) -> tuple[PorousBody, ParticleModel, Squeezing]:
    """A saturated 2-D (10 × 6) or 3-D (6 × 6 × 5) sponge, bottom face held, top face
    pressed down by ``squeeze`` of its height over 1 s, held, and let go over 1 s."""
    upper = [0.1, 0.06] if dim == 2 else [0.06, 0.06, 0.05]
    position = fluid_block(np.zeros(dim), upper, SPACING)
    material = MATERIALS["sponge"]
    body = PorousBody(position=position, spacing=SPACING, material=material,
                      gravity=np.zeros(dim), initial_saturation=1.0, deforming=True,
                      squeeze_modulus=STIFFNESS / SPACING)
    height = position[:, -1]
    bottom, top = height == height.min(), height == height.max()
    particles = Particles(dim, capacity=body.n, fields={"pinned": FieldSpec(default=0.0)})
    particles.add(position, None, material.solid_density * body.volume + body.water,
                  pinned=(bottom | top).astype(float))
    springs = DampedSprings.from_positions(lattice_springs(position, SPACING), position,
                                           stiffness=STIFFNESS, damping=0.05)
    travel = squeeze * (height.max() - height.min())
    down = np.zeros(dim)
    down[-1] = -travel
    keys = Keyframes([(0.0, np.zeros(dim)), (1.0, down), (1.6, down), (2.6, np.zeros(dim))])
    held = np.flatnonzero(top)
    system = ParticleSystem(particles=particles, forces=[springs],
                            projections=[MovingPins(held, position[held].copy(), keys)])
    nodes = ParticleModel(system, "backward_euler", STEP, name="sponge")
    squeezing = Squeezing(PorousModel([body]), 0, nodes, name="sponge")
    return body, nodes, squeezing


def _run(nodes: ParticleModel, squeezing: Squeezing, body: PorousBody, until: float,
         t: float = 0.0) -> tuple[float, float]:
    """Step to ``until``; what seeps out falls away at once (no fluid to drip into).
    Returns the time and the water that left, kg (kg/m in 2-D)."""
    left = 0.0
    while t < until - 1e-9:
        squeezing.publish(t)
        nodes.step(t, STEP)
        body.transport(STEP)
        left += float(body.drip.sum())
        body.drip[:] = 0.0
        t += STEP
    squeezing.publish(t)
    return t, left


@pytest.mark.parametrize("dim", [2, 3])
def test_volume_ratio_of_a_uniform_compression(dim):
    position = fluid_block(np.zeros(dim), [0.05] * dim, SPACING)
    cells = lattice_cells(position, SPACING)
    rest = cell_volumes(position, cells)
    assert len(cells) == 4**dim and np.allclose(rest, SPACING**dim, rtol=1e-12)
    squashed = position * np.r_[np.ones(dim - 1), 0.7]
    assert np.allclose(volume_ratio(squashed, cells, rest), 0.7, rtol=1e-12)
    assert len(lattice_springs(position, SPACING)) == (
        2 * 5 * 4 + 2 * 16 if dim == 2 else 3 * 100 + 6 * 80 + 4 * 64)


@pytest.mark.parametrize(("dim", "squeeze"), [(2, 0.4), (3, 0.4)])
def test_squeezing_releases_the_volume_it_loses(dim, squeeze):
    body, nodes, squeezing = _sponge(dim, squeeze)
    start = body.total_water()
    hull0 = ConvexHull(nodes.particles.position).volume
    t, released = _run(nodes, squeezing, body, 1.6)
    f = ConvexHull(nodes.particles.position).volume / hull0
    pores = start  # saturated: all of it in the pores
    expected = (1.0 - f) / body.material.porosity
    assert 0.4 < f < 0.75
    assert released / pores == pytest.approx(expected, rel=0.10)
    print(f"dim {dim}: f = {f:.3f}, released {released / pores:.4f} of the pore water; "
          f"(1 − f)/φ = {expected:.4f}, the issue's (1 − f) = {1 - f:.4f}")
    assert abs(body.total_water() + released - start) < 1e-12 * start
    assert float(body.buffer.sum()) < 0.01 * released  # what the squeeze freed has left
    dry = body.material.solid_density * body.volume
    assert np.allclose(nodes.particles.mass - dry, body.water + body.buffer + body.drip,
                       rtol=0, atol=1e-15)
    # Let go: it opens again and takes nothing back.
    held = float(body.water.sum() + body.buffer.sum())
    _, more = _run(nodes, squeezing, body, 2.8, t)
    assert float(body.water.sum() + body.buffer.sum()) <= held * (1 + 1e-12)
    assert abs(body.total_water() + released + more - start) < 1e-12 * start
    assert float(body.saturation.mean()) < 1.0 - 0.8 * (1.0 - f)


def test_a_sponge_that_folds_stops_with_the_reason():
    body, nodes, squeezing = _sponge(2, 0.5)  # half its height: the lattice folds
    with pytest.raises(FloatingPointError, match="soft body sponge folded at t = "):
        _run(nodes, squeezing, body, 1.6)
