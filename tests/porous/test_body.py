"""Water inside a porous body, checked against Lucas–Washburn, Jurin and Darcy.

* Capillary imbibition into a dry horizontal column from a water table at one end: the
  wetted length grows as √t (Lucas 1918, Washburn 1921), log–log slope 0.5 ± 0.05.
* The same column upright: the rise stalls where the potential ``p_c + ρ_w g z`` is
  level, at ``z = p_e / (2 ρ_w g)`` for S = 0.5 with the linear retention curve; with
  Leverett's suction ``p_e ∝ √(φ/K)``, four times the permeability halves the height.
* A saturated slab of thickness L under a pond H deep, draining freely below, passes
  Darcy's flux ``q = K ρ_w g (H + L) / (μ L)`` (within 2 %). (Without the pond the flux
  is ``K ρ_w g / μ``, which is the seepage face's own formula, so the pond is what makes
  it a check: the pressure must drive the water through the whole column.)
* Total water is conserved to round-off, and the raw pore water never exceeds the pores'
  room nor goes negative, buffers neither (:attr:`PorousBody.saturation` is clipped to
  [0, 1], so checking it would prove nothing).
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
                      gravity=(0.0, -G if upright else 0.0), reservoir=reservoir,
                      side_seepage=False)


def _wetted_length(body: PorousBody) -> float:
    """Length of the wet (S ≥ 0.5) samples beyond the water table, m."""
    assert body.reservoir is not None
    return float(np.count_nonzero((body.saturation >= 0.5) & ~body.reservoir) * SPACING)


def _assert_water_in_range(body: PorousBody) -> None:
    """Raw pore water in [0, capacity] and buffers ≥ 0 (not the clipped saturation)."""
    assert np.all(body.water >= 0.0) and np.all(body.water <= body.capacity * (1 + 1e-12))
    assert np.all(body.buffer >= 0.0) and np.all(body.drip >= 0.0)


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
        _assert_water_in_range(body)
        if step % 25 == 0 and step * 0.01 >= 1.0:
            times.append(step * 0.01)
            lengths.append(_wetted_length(body))
    slope = np.polyfit(np.log(times), np.log(lengths), 1)[0]
    assert abs(slope - 0.5) < 0.05, slope
    assert lengths[-1] < 300 * SPACING / 2  # the front never reached the far end
    assert abs(_books(body, start)) < 1e-12 * body.capacity.sum()


def _stall_height(material: PorousMaterial, seconds: float) -> tuple[float, float]:
    body = _column(40, material, upright=True)
    body.transport(seconds / 2)
    half_time = _wetted_length(body)
    body.transport(seconds / 2)
    return half_time, _wetted_length(body)


@pytest.mark.slow
def test_capillary_rise_stalls_at_the_models_own_equilibrium():
    """A discretisation check: the height is the continuum model's (its linear retention
    curve's Jurin balance), so this shows the lattice reaches that model's equilibrium —
    not that the model matches a measured rise."""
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


# H = L here; the validation suite's ponded-darcy case (tests/lab) also runs H = 4 L.
@pytest.mark.slow  # 25 s; ponded-darcy in the validation suite and the pressure faces below
@pytest.mark.parametrize("pond_over_slab", [1.0])
def test_ponded_slab_passes_the_darcy_flux(pond_over_slab):
    material, count = MATERIALS["sponge"], 8
    length = (count - 0.5) * SPACING  # the held top row's centre to the bottom face
    pond = pond_over_slab * length
    position = np.zeros((count, 2))
    position[:, 1] = np.arange(count) * SPACING
    body = PorousBody(position=position, spacing=SPACING, material=material,
                      gravity=(0.0, -G), reservoir=np.arange(count) == count - 1,
                      reservoir_head=material.water_density * G * pond, side_seepage=False)
    body.water[:] = body.capacity  # saturated from the start
    start = body.total_water()
    # Pressure above the pores' water is buffered head: it diffuses in over L²/(ρ g K d/μ).
    relax = length**2 * material.water_viscosity / (
        material.water_density * G * material.permeability * SPACING)
    body.transport(4 * relax)
    dripped = body.drip.sum()
    body.transport(relax)
    flux = (body.drip.sum() - dripped) / relax  # kg/s (per metre) through the bottom face
    darcy = material.water_density * SPACING * material.permeability * material.water_density \
        * G * (pond + length) / (material.water_viscosity * length)
    assert flux == pytest.approx(darcy, rel=0.02)
    assert np.all(body.water == body.capacity)
    assert abs(_books(body, start)) < 1e-9 * body.capacity.sum()


def test_total_water_is_conserved_with_buffers_and_drops():
    rng = np.random.default_rng(7)
    x, y = np.meshgrid(np.arange(12), np.arange(8), indexing="ij")
    position = np.column_stack([x.ravel(), y.ravel()]) * SPACING
    body = PorousBody(position=position, spacing=SPACING, material=MATERIALS["sponge"],
                      gravity=(0.0, -G), initial_saturation=rng.uniform(0, 1, len(position)))
    # Absorbed water beyond the pores' room sits in buffers and drains.
    body.receive(rng.integers(0, body.n, 40), np.full(40, 0.6 * body.capacity[0]))
    start = body.total_water()
    for _ in range(400):
        body.transport(0.005)
        _assert_water_in_range(body)
    assert body.drip.sum() > 0  # the bottom face dripped
    assert abs(body.total_water() - start) < 1e-12 * start


@pytest.mark.parametrize("pond_over_slab", [0.0, 1.0, 4.0])
def test_a_pond_drives_water_through_a_saturated_slab_at_once(pond_over_slab):
    """Pressure faces: the pond's pressure on the top face, the air's on the bottom one;
    the steady saturated solve passes Darcy's ``K ρ_w g (H + L) / (μ L)`` through the
    slab from the first step (no head to store), in at the top as out at the bottom."""
    material, count = MATERIALS["sand"], 8
    length = count * SPACING  # top face to bottom face
    position = np.zeros((count, 2))
    position[:, 1] = np.arange(count) * SPACING
    body = PorousBody(position=position, spacing=SPACING, material=material,
                      gravity=(0.0, -G), side_seepage=False, pressure_faces=True)
    body.water[:] = body.capacity  # saturated
    body.wet_pressure[-1, 3] = material.water_density * G * pond_over_slab * length  # +y
    start, dt = body.total_water(), 0.01
    body.transport(dt)
    darcy = material.water_density * SPACING * material.permeability * material.water_density \
        * G * (pond_over_slab + 1.0) / material.water_viscosity
    assert body.intake.sum() / dt == pytest.approx(darcy, rel=1e-9)
    assert body.drip.sum() / dt == pytest.approx(darcy, rel=1e-9)
    assert abs(body.total_water() - start) < 1e-12 * start  # the intake is not yet water
