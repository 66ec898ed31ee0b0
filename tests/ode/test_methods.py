"""Generic checks for every registered integrator, plus the method-specific facts."""

import numpy as np
import pytest

from motes.lab.convergence import run_convergence
from motes.lab.problems import HarmonicOscillator
from motes.ode import METHODS, RungeKutta4, get_stepper, integrate

OSC = HarmonicOscillator()


@pytest.fixture(scope="module")
def oscillator_study():
    return run_convergence("oscillator")


@pytest.mark.parametrize("name", sorted(METHODS))
def test_fitted_order_matches_theory(name, oscillator_study):
    result = oscillator_study.methods[name]
    assert len(result.h) >= 4
    assert result.order == pytest.approx(result.expected_order, abs=0.15)


@pytest.mark.parametrize(
    ("name", "order"),
    [("euler", 1), ("midpoint", 2), ("heun", 2), ("rk4", 4), ("symplectic_euler", 1),
     ("verlet", 2)],
)
def test_required_orders(name, order, oscillator_study):
    assert oscillator_study.methods[name].order == pytest.approx(order, abs=0.15)


@pytest.mark.parametrize(
    ("name", "error"),
    [("euler", 5.70e-1), ("midpoint", 8.12e-3), ("rk4", 3.94e-6), ("symplectic_euler", 2.97e-2),
     ("verlet", 2.28e-3)],
)
def test_global_error_matches_reference_table(name, error):
    """|x(10) − cos 10| at h = 0.1 (the exact solution is cos t; the table is the lecture's)."""
    result = integrate(OSC.rhs, OSC.initial_state(), (0.0, 10.0), dt=0.1, method=name)
    assert OSC.error(result.y[-1]) == pytest.approx(error, rel=5e-3)


@pytest.mark.parametrize("name", sorted(METHODS))
def test_lands_exactly_on_end_time(name):
    result = integrate(OSC.rhs, OSC.initial_state(), (0.0, 1.0), dt=0.3, method=name)
    assert result.t[0] == 0.0
    assert result.t[-1] == 1.0
    assert np.all(np.diff(result.t) > 0)
    assert result.y.shape == (result.t.shape[0], 2)


@pytest.mark.parametrize("name", sorted(METHODS))
def test_keeps_the_shape_of_y0(name):
    y0 = np.array([[1.0, 0.5], [0.0, 0.0]])  # two positions then two velocities

    def rhs(t, y):
        return np.array([y[1], -y[0]])

    result = integrate(rhs, y0, (0.0, 0.5), dt=0.05, method=name)
    assert result.y.shape[1:] == (2, 2)
    exact = np.cos(0.5) * y0[0]
    np.testing.assert_allclose(result.y[-1, 0], exact, atol=0.05)


def test_rk4_uses_four_evaluations_per_step():
    calls = 0

    def rhs(t, y):
        nonlocal calls
        calls += 1
        return -y

    result = integrate(rhs, [1.0], (0.0, 1.0), dt=0.01, method="rk4")
    assert result.n_accepted == 100
    assert result.nfev == 4 * 100 == calls


def test_verlet_uses_one_evaluation_per_step():
    result = integrate(OSC.rhs, OSC.initial_state(), (0.0, 10.0), dt=0.1, method="verlet")
    assert result.nfev == result.n_accepted + 1


@pytest.mark.parametrize("rtol", [1e-4, 1e-6, 1e-8])
def test_rk45_stays_within_five_times_its_tolerance(rtol):
    result = integrate(OSC.rhs, OSC.initial_state(), (0.0, 10.0), method="rk45", rtol=rtol,
                       atol=rtol)
    exact = np.array([OSC.exact(t) for t in result.t])
    assert np.max(np.abs(result.y - exact)) <= 5 * rtol


def test_rk45_needs_fewer_evaluations_than_rk4_for_the_same_accuracy():
    target = 1e-6
    adaptive = integrate(OSC.rhs, OSC.initial_state(), (0.0, 10.0), method="rk45", rtol=1e-7,
                         atol=1e-7)
    assert OSC.error(adaptive.y[-1]) <= target
    # Smallest RK4 step count reaching the same accuracy.
    steps = 10
    while True:
        fixed = integrate(OSC.rhs, OSC.initial_state(), (0.0, 10.0), dt=10.0 / steps)
        if OSC.error(fixed.y[-1]) <= target:
            break
        steps = int(steps * 1.1) + 1
    assert adaptive.nfev < fixed.nfev


@pytest.mark.parametrize("name", ["rk45", "bs23"])
def test_adaptive_methods_reject_and_recover_on_van_der_pol(name):
    """Van der Pol (μ = 5) has fast relaxation jumps; the controller must reject and recover.

    The reference is scipy's DOP853 at rtol = 1e-12, a peer's output.
    """
    from scipy.integrate import solve_ivp

    mu = 5.0

    def rhs(t, y):
        return np.array([y[1], mu * (1.0 - y[0] ** 2) * y[1] - y[0]])

    reference = solve_ivp(rhs, (0.0, 10.0), [2.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12)
    result = integrate(rhs, [2.0, 0.0], (0.0, 10.0), method=name, rtol=1e-8, atol=1e-8)
    assert result.n_rejected > 0
    np.testing.assert_allclose(result.y[-1], reference.y[:, -1], atol=2e-5)


def test_bs23_error_scales_with_tolerance():
    errors = [
        OSC.error(integrate(OSC.rhs, OSC.initial_state(), (0.0, 10.0), method="bs23",
                            rtol=tol, atol=tol).y[-1])
        for tol in (1e-4, 1e-7)
    ]
    assert errors[1] < errors[0] / 100


def test_unknown_method_lists_the_known_ones():
    with pytest.raises(ValueError, match="rk4"):
        get_stepper("rk5")


def test_instances_are_accepted():
    stepper = RungeKutta4()
    assert get_stepper(stepper) is stepper


def test_fixed_step_method_needs_dt():
    with pytest.raises(ValueError, match="needs dt"):
        integrate(OSC.rhs, OSC.initial_state(), (0.0, 1.0), method="rk4")


def test_wrong_sized_derivative_is_reported():
    with pytest.raises(ValueError, match="returned 3 values"):
        integrate(lambda t, y: np.zeros(3), [1.0, 2.0], (0.0, 1.0), dt=0.1)


def test_symplectic_methods_need_even_states():
    with pytest.raises(ValueError, match="even"):
        integrate(lambda t, y: -y, [1.0], (0.0, 1.0), dt=0.1, method="verlet")
