"""The potential-flow added mass behind the towed-cylinder energy bound, against what is
known of it: 1 in unbounded water; ``1 ± 2 (a/2d)²`` at a distance d ≫ a from a rigid
wall (+) or a free surface (−), the leading term of its image dipole; and, touching a
rigid wall, the contact value ``π²/3 − 1`` for motion along it."""

from __future__ import annotations

import numpy as np
import pytest

from motes.lab.added_mass import towed_cylinder_added_mass

A = 0.03


def test_far_from_the_floor_and_the_surface_it_is_one():
    assert towed_cylinder_added_mass(A, 10.0, 10.0, images=5) == pytest.approx(1.0, abs=1e-5)


@pytest.mark.parametrize("near", ["floor", "surface"])
def test_a_wall_or_a_surface_ten_radii_off_adds_or_takes_its_image_dipoles_share(near):
    # Band 5 %: the next term is O((a/d)²) = 1 % of this one, the far boundary (100
    # radii off) adds 4 % of it.
    d, far = 10 * A, 3.0
    below, above, sign = (d, far, 1.0) if near == "floor" else (far, d, -1.0)
    change = towed_cylinder_added_mass(A, below, above, images=3) - 1.0
    assert change == pytest.approx(sign * 2 * (A / (2 * d)) ** 2, rel=0.05)


@pytest.mark.slow
def test_touching_a_rigid_wall_it_tends_to_the_contact_value():
    # Gaps of 2, 1 and 0.5 % of the radius, extrapolated to contact with the first two
    # terms of the approach, C(ε) = C0 + k √ε + m ε (fitted exactly through the three).
    gaps = np.array([0.02, 0.01, 0.005])
    values = [towed_cylinder_added_mass(A, A * (1 + g), 50.0, order=order, images=1)
              for g, order in zip(gaps, (150, 250, 400), strict=True)]
    fit = np.linalg.solve(np.stack([np.ones(3), np.sqrt(gaps), gaps], axis=1), values)
    assert fit[0] == pytest.approx(np.pi**2 / 3 - 1, rel=0.005)
