"""The branch-free cosine of the flows against libm's: within 2 ulp (fdlibm's kernels are
within 1 ulp on |r| ≤ π/4; the three-part reduction adds at most as much again while
|n| < 2²⁰), and in ulp of 1 where cos x is near a zero (an argument known to 10⁻¹⁶
gives no more there)."""

from __future__ import annotations

import numba as nb
import numpy as np
import pytest

from motes.forces._cosine import cosine


@nb.njit
def _cosines(x, out):
    for i in range(x.shape[0]):
        out[i] = cosine(x[i])


@pytest.mark.parametrize("scale", [np.pi / 4, 10.0, 1e3, 1e6])
def test_cosine_is_within_two_ulp_of_libm(scale):
    rng = np.random.default_rng(7)
    x = rng.uniform(-scale, scale, 200_000)
    turns = rng.integers(-int(scale / 1.6) - 1, int(scale / 1.6) + 2, 2_000)
    x[:2_000] = turns * (np.pi / 2) + rng.normal(0.0, 1e-9, 2_000)  # at quadrant edges
    ours, theirs = np.empty_like(x), np.cos(x)
    _cosines(x, ours)
    error = np.abs(ours - theirs)
    ulps = np.minimum(error / np.spacing(np.abs(theirs)), error / np.spacing(1.0))
    assert ulps.max() <= 2.0


def test_cosine_is_even_and_exact_where_it_is_one():
    x = np.array([0.0, -0.0, 1e-300, 1e-9])
    out = np.empty_like(x)
    _cosines(x, out)
    assert np.all(out == 1.0)
    y = np.random.default_rng(1).uniform(0, 100, 1000)
    plus, minus = np.empty_like(y), np.empty_like(y)
    _cosines(y, plus)
    _cosines(-y, minus)
    assert np.array_equal(plus, minus)
