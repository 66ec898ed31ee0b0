"""Every Butcher tableau satisfies the consistency conditions; broken ones are refused."""

import numpy as np
import pytest

from motes.ode import METHODS, ButcherTableau, ExplicitRK, TableauError

TABLEAUS = {
    name: cls.tableau for name, cls in METHODS.items() if issubclass(cls, ExplicitRK)
}


@pytest.mark.parametrize("name", sorted(TABLEAUS))
def test_row_sums_equal_c(name):
    tableau = TABLEAUS[name]
    np.testing.assert_allclose(tableau.a.sum(axis=1), tableau.c, atol=1e-15)


@pytest.mark.parametrize("name", sorted(TABLEAUS))
def test_weights_sum_to_one(name):
    tableau = TABLEAUS[name]
    assert tableau.b.sum() == pytest.approx(1.0, abs=1e-15)
    if tableau.embedded:
        assert tableau.b_hat.sum() == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize("name", sorted(TABLEAUS))
def test_order_conditions(name):
    """The classical order conditions up to the tableau's claimed order (Butcher trees ≤ 4)."""
    t = TABLEAUS[name]
    a, b, c = t.a, t.b, t.c
    conditions = {
        1: [(b.sum(), 1.0)],
        2: [(b @ c, 1 / 2)],
        3: [(b @ c**2, 1 / 3), (b @ a @ c, 1 / 6)],
        4: [(b @ c**3, 1 / 4), (b @ (c * (a @ c)), 1 / 8), (b @ a @ c**2, 1 / 12),
            (b @ a @ a @ c, 1 / 24)],
    }
    for order in range(1, min(t.order, 4) + 1):
        for value, expected in conditions[order]:
            assert value == pytest.approx(expected, abs=1e-14), (name, order)
    # The next order must fail for a method that claims exactly order p < 4.
    if t.order < 4:
        assert any(
            abs(value - expected) > 1e-6 for value, expected in conditions[t.order + 1]
        )


def test_tableaus_are_read_only():
    with pytest.raises(ValueError, match="read-only"):
        TABLEAUS["rk4"].b[0] = 1.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"a": [[0, 0], [0.4, 0]], "b": [0.5, 0.5], "c": [0, 0.5]}, "row sums"),
        ({"a": [[0, 0], [1, 0]], "b": [0.5, 0.6], "c": [0, 1]}, "sum to"),
        ({"a": [[0, 1], [1, 0]], "b": [0.5, 0.5], "c": [1, 1]}, "lower triangular"),
        ({"a": [[0, 0], [1, 0]], "b": [0.5, 0.5], "c": [0, 1], "b_hat": [1.0, 0.5]}, "b_hat"),
    ],
)
def test_broken_tableau_is_refused(kwargs, message):
    with pytest.raises(TableauError, match=message):
        ButcherTableau(name="broken", order=2, error_order=1, **kwargs)
