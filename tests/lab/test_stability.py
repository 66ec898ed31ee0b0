"""The stability lab finds the lecture's Euler limits by computation."""

import pytest

from motes.lab.stability import run_stability
from motes.ode import METHODS


@pytest.mark.parametrize("k", [1.0, 10.0, 250.0])
def test_euler_limits_are_one_and_two_over_k(k):
    euler = run_stability(k, methods=["euler"]).methods["euler"]
    assert euler.oscillates_above == pytest.approx(1.0 / k, rel=1e-9)
    assert euler.diverges_above == pytest.approx(2.0 / k, rel=1e-9)


def test_euler_behaviour_in_each_band():
    k = 10.0
    study = run_stability(k, methods=["euler"], multiples=(0.3, 0.99, 1.01, 1.99, 2.01, 4.0))
    behaviours = [run["behaviour"] for run in study.methods["euler"].runs]
    assert behaviours == ["monotone", "monotone", "oscillates", "oscillates", "diverges",
                          "diverges"]


def test_known_stability_limits_of_other_methods():
    """Real-axis limits: RK2 at hk = 2, RK4 at hk ≈ 2.785; leapfrog on x'' = −k²x at hk = 2."""
    study = run_stability(1.0)
    assert study.methods["midpoint"].diverges_above == pytest.approx(2.0, rel=1e-9)
    assert study.methods["midpoint"].oscillates_above is None
    assert study.methods["rk4"].diverges_above == pytest.approx(2.785293563, rel=1e-8)
    assert study.methods["verlet"].diverges_above == pytest.approx(2.0, rel=1e-9)
    assert study.methods["symplectic_euler"].diverges_above == pytest.approx(2.0, rel=1e-9)


@pytest.mark.parametrize("name", sorted(METHODS))
def test_every_method_is_stable_for_small_steps(name):
    study = run_stability(5.0, methods=[name], multiples=(0.05,))
    run = study.methods[name].runs[0]
    assert run["behaviour"] in ("monotone", "oscillates")
    assert abs(run["amplification"]) <= 1.0 + 1e-12
