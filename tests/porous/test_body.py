"""Water inside a porous body, checked against Lucas–Washburn, Jurin and Darcy.

* Capillary imbibition into a dry horizontal column from a water table at one end: the
  wetted length grows as √t (Lucas 1918, Washburn 1921), log–log slope 0.5 ± 0.05.
* The same column upright: the rise stalls where the potential ``p_c + ρ_w g z`` is
  level, at ``z = p_e / (2 ρ_w g)`` for S = 0.5 with the linear retention curve; with
  Leverett's suction ``p_e ∝ √(φ/K)``, four times the permeability halves the height.
* A saturated slab under gravity with a water table on top and a seepage face below
  passes the Darcy flux ``q = K ρ_w g / μ`` (within 5 %).
* Total water is conserved to round-off, and saturation stays in [0, 1], throughout.
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.porous import MATERIALS, PorousBody, PorousMaterial, lattice_faces

SPACING = 0.005
G = 9.81


def _column(count: int, material: PorousMaterial, *, upright: bool,
            water_table: str = "first") -> PorousBody:
    position = np.zeros((count, 2))
    position[:, 1 if upright else 0] = np.arange(count) * SPACING
    reservoir = np.zeros(count, dtype=bool)
    reservoir[0 if water_table == "first" else -1] = True
    return PorousBody(position=position, spacing=SPACING, material=material,
                      gravity=(0.0, -G if upright else 0.0), reservoir=reservoir)


def _wetted_length(body: PorousBody) -> float:
    """Length of the wet (S ≥ 0.5) samples beyond the water table, m."""
    assert body.reservoir is not None
    return float(np.count_nonzero((body.saturation >= 0.5) & ~body.reservoir) * SPACING)


def _books(body: PorousBody, start: float) -> float:
    """Water in the body minus what it held at the start and what the table supplied."""
    return body.total_water() - start - body.supplied


def test_lattice_faces_on_a_square():
    x, y = np.meshgrid(np.arange(3), np.arange(2), indexing="ij")
    position = np.column_stack([x.ravel(), y.ravel()]) * 0.1
    faces = lattice_faces(position, 0.1)
    # Sample (1, 0) has both x neighbours, no −y neighbour and (1, 1) above.
    i = 2
    assert np.allclose(position[i], [0.1, 0.0])
    assert list(faces[i]) == [0, 4, -1, 3]
    assert np.count_nonzero(faces >= 0) == 2 * (2 * 2 + 3 * 1)


def test_capillary_imbibition_follows_lucas_washburn():
    body = _column(300, MATERIALS["sponge"], upright=False)
    start = body.total_water()
    times, lengths = [], []
    for step in range(1, 2001):  # 20 s
        body.transport(0.01)
        assert np.all((body.saturation >= 0) & (body.saturation <= 1))
        if step % 25 == 0 and step * 0.01 >= 1.0:
            times.append(step * 0.01)
            lengths.append(_wetted_length(body))
    slope = np.polyfit(np.log(times), np.log(lengths), 1)[0]
    assert abs(slope - 0.5) < 0.05, slope
    assert lengths[-1] < 300 * SPACING / 2  # the front never reached the far end
    assert abs(_books(body, start)) < 1e-12 * body.capacity * body.n


def _stall_height(material: PorousMaterial, seconds: float) -> tuple[float, float]:
    body = _column(40, material, upright=True)
    body.transport(seconds / 2)
    half_time = _wetted_length(body)
    body.transport(seconds / 2)
    return half_time, _wetted_length(body)


@pytest.mark.slow
def test_capillary_rise_stalls_where_suction_balances_gravity():
    fine = MATERIALS["sponge"]
    coarse = fine.with_(permeability=4 * fine.permeability)
    heights = {}
    for name, material in {"fine": fine, "coarse": coarse}.items():
        half_time, final = _stall_height(material, 30.0)
        assert final - half_time <= SPACING  # stalled
        predicted = material.rise_height() / 2  # S = 0.5 on the linear profile
        # Samples sit at z = k d above the table's centre: the count resolves one sample.
        assert abs(final - predicted) <= SPACING, (name, final, predicted)
        heights[name] = final
    # Leverett: four times the permeability, half the suction, half the height.
    assert heights["coarse"] < heights["fine"]
    assert heights["fine"] / heights["coarse"] == pytest.approx(2.0, rel=0.15)


def test_saturated_slab_passes_the_darcy_flux():
    material = MATERIALS["sand"]
    body = _column(20, material, upright=True, water_table="last")
    body.water[:] = body.capacity  # saturated from the start
    start = body.total_water()
    dt = 1.0
    body.transport(200 * dt)  # reach the steady state
    dripped = body.drip.sum()
    body.transport(100 * dt)
    flux = (body.drip.sum() - dripped) / (100 * dt)  # kg/s through one sample's face
    darcy = material.water_density * (material.permeability * material.water_density * G
                                      / material.water_viscosity) * SPACING
    assert flux == pytest.approx(darcy, rel=0.05)
    assert np.all(body.saturation == 1.0)
    assert abs(_books(body, start)) < 1e-9 * body.capacity


def test_total_water_is_conserved_with_buffers_and_drops():
    rng = np.random.default_rng(7)
    x, y = np.meshgrid(np.arange(12), np.arange(8), indexing="ij")
    position = np.column_stack([x.ravel(), y.ravel()]) * SPACING
    body = PorousBody(position=position, spacing=SPACING, material=MATERIALS["sponge"],
                      gravity=(0.0, -G), initial_saturation=rng.uniform(0, 1, len(position)))
    # Absorbed water beyond the pores' room sits in buffers and drains.
    body.receive(rng.integers(0, body.n, 40), np.full(40, 0.6 * body.capacity))
    start = body.total_water()
    for _ in range(400):
        body.transport(0.005)
        assert np.all((body.saturation >= 0) & (body.saturation <= 1))
        assert np.all(body.water >= 0) and np.all(body.buffer >= 0)
    assert body.drip.sum() > 0  # the bottom face dripped
    assert abs(body.total_water() - start) < 1e-12 * start
