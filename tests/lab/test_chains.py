"""The hanging chain's reference statics, against closed forms it must reduce to."""

from __future__ import annotations

import math

import pytest

from motes.lab.validation.chains import catenary_sag, chain_sag


def test_two_links_hang_as_a_triangle():
    # Two 1 m rods from pins 1.6 m apart: the joint hangs √(1 − 0.8²) = 0.6 m low.
    assert chain_sag(2, 1.0, 1.6) == pytest.approx(0.6, rel=1e-12)


def test_many_links_approach_the_catenary_as_one_over_n_squared():
    continuous = catenary_sag(2.0, 1.6)
    gaps = [chain_sag(n, 2.0 / n, 1.6) - continuous for n in (20, 40, 80)]
    assert gaps[0] > gaps[1] > gaps[2] > 0
    assert gaps[0] / gaps[1] == pytest.approx(4.0, rel=0.05)
    assert gaps[1] / gaps[2] == pytest.approx(4.0, rel=0.05)


def test_the_catenary_has_its_length():
    sag = catenary_sag(2.0, 1.6)
    # Solve a from the sag, then check the arc length 2 a sinh(D / 2a) = 2.
    from scipy.optimize import brentq

    a = brentq(lambda a: a * (math.cosh(0.8 / a) - 1.0) - sag, 0.01, 100.0)
    assert 2 * a * math.sinh(0.8 / a) == pytest.approx(2.0, rel=1e-9)


def test_a_chain_that_cannot_span_is_refused():
    with pytest.raises(ValueError, match="even number of links"):
        chain_sag(3, 1.0, 1.0)
    with pytest.raises(ValueError, match="span"):
        chain_sag(2, 1.0, 2.5)
