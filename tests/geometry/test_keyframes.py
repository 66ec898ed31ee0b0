"""Keyframes: piecewise-linear paths, held outside their keys, with segment velocities."""

from __future__ import annotations

import numpy as np
import pytest

from motes.geometry.keyframes import Keyframes


def test_keyframes_interpolate_hold_and_give_segment_velocities():
    path = Keyframes([(1.0, [0.0, 0.0]), (2.0, [0.5, -1.0]), (4.0, [0.5, 1.0])])
    np.testing.assert_allclose(path.at(0.0), [0.0, 0.0])  # held before the first key
    np.testing.assert_allclose(path.at(1.5), [0.25, -0.5])
    np.testing.assert_allclose(path.at(3.0), [0.5, 0.0])
    np.testing.assert_allclose(path.at(9.0), [0.5, 1.0])  # and after the last
    np.testing.assert_allclose(path.velocity(0.5), [0.0, 0.0])
    np.testing.assert_allclose(path.velocity(1.0), [0.5, -1.0])  # a segment holds its start
    np.testing.assert_allclose(path.velocity(2.5), [0.0, 1.0])
    np.testing.assert_allclose(path.velocity(4.0), [0.0, 1.0])  # and the last its end
    np.testing.assert_allclose(path.velocity(4.5), [0.0, 0.0])
    with pytest.raises(ValueError, match="increase"):
        Keyframes([(1.0, [0.0]), (1.0, [2.0])])
    with pytest.raises(ValueError, match="same length"):
        Keyframes([(1.0, [0.0]), (2.0, [2.0, 1.0])])
