"""The rotation field: Euler spirals out, midpoint slowly, RK4 holds, symplectic stays bounded."""

import numpy as np
import pytest

from motes.lab.field import run_field


@pytest.fixture(scope="module")
def study():
    return run_field(dt=0.1, turns=2.0)


def test_euler_spirals_outward_by_its_amplification(study):
    path = study.trajectories["euler"]
    radius = np.hypot(path[:, 0], path[:, 1])
    assert np.all(np.diff(radius) > 0)
    steps = len(radius) - 1
    # |1 + i h| per step, except the clipped last step.
    assert radius[-2] == pytest.approx((1 + 0.01) ** ((steps - 1) / 2), rel=1e-9)


def test_midpoint_spirals_slowly(study):
    final = study.final_radius()
    assert 1.0 < final["midpoint"] < 1.01
    assert final["midpoint"] - 1 < (final["euler"] - 1) / 100


def test_rk4_holds_the_circle(study):
    assert study.max_radius_error()["rk4"] < 1e-5


@pytest.mark.parametrize("name", ["verlet", "symplectic_euler"])
def test_symplectic_methods_stay_bounded(name):
    long = run_field(dt=0.1, turns=50.0, methods=[name])
    assert long.max_radius_error()[name] < 0.06
