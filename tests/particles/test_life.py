"""Life curves: the compiled ramp equals NumPy's ``interp`` bit for bit (so scenes that
ramp colour, alpha and size kept their results when it replaced it), at stops, outside
[0, 1], for one stop and for NaN."""

from __future__ import annotations

import numpy as np
import pytest

from motes.particles.life import Curve

FIRE = [[0.0, [1.0, 1.0, 0.9]], [0.12, [1.0, 0.85, 0.5]], [0.35, [1.0, 0.45, 0.12]],
        [0.65, [0.6, 0.12, 0.03]], [1.0, [0.08, 0.05, 0.05]]]


@pytest.mark.parametrize("stops", [FIRE, [[0.0, 0.0], [0.06, 1.0], [0.6, 0.55], [1.0, 0.0]],
                                   [[0.3, 2.0]], [[0.2, 1.0], [0.7, 3.0]]])
def test_a_curve_equals_numpy_interp_bit_for_bit(stops):
    curve = Curve(stops=stops)
    at = np.array([s[0] for s in stops])
    values = np.array([np.atleast_1d(s[1]) for s in stops])
    a = np.concatenate([np.random.default_rng(1).uniform(-0.2, 1.2, 5000), at,
                        [0.0, 1.0, np.nan]])
    expected = np.column_stack([np.interp(a, at, values[:, k]) for k in range(values.shape[1])])
    got = curve(a).reshape(len(a), -1)
    np.testing.assert_array_equal(got, expected)
