"""Sweep plans: parameter axes, products, zips, seeds and run ids."""

from __future__ import annotations

import pytest

from motes.sweeps.plan import parse_axis, plan_runs


def test_axes_from_lists_and_ranges():
    assert parse_axis("noise=0.5,1,2.5") == ("noise", [0.5, 1, 2.5])
    assert parse_axis("simulation.method=rk4,verlet") == ("simulation.method", ["rk4", "verlet"])
    key, values = parse_axis("noise=0:6.2832:13")
    assert key == "noise" and len(values) == 13
    assert values[0] == 0.0 and values[-1] == pytest.approx(6.2832)


@pytest.mark.parametrize("text", ["noise", "=1,2", "noise=", "noise=1:2:x", "noise=1:2:0"])
def test_malformed_axes_are_refused_with_the_parameter_named(text):
    with pytest.raises(ValueError, match="--param"):
        parse_axis(text)


def test_product_times_seeds_with_stable_unique_ids():
    runs = plan_runs([("a", [1, 2]), ("b", [0.5, 0.25, 0.125])], seeds=2, base_seed=7)
    assert len(runs) == 12
    assert len({r.run_id for r in runs}) == 12
    assert [r.seed for r in runs[:2]] == [7, 8]
    assert runs[0].overrides == ("a=1", "b=0.5", "seed=7")
    again = plan_runs([("a", [1, 2]), ("b", [0.5, 0.25, 0.125])], seeds=2, base_seed=7)
    assert [r.run_id for r in runs] == [r.run_id for r in again]


def test_zip_pairs_and_needs_equal_lengths():
    runs = plan_runs([("a", [1, 2]), ("b", [3, 4])], zipped=True)
    assert [r.values for r in runs] == [{"a": 1, "b": 3}, {"a": 2, "b": 4}]
    with pytest.raises(ValueError, match="same number"):
        plan_runs([("a", [1, 2]), ("b", [3])], zipped=True)
    with pytest.raises(ValueError, match="swept twice"):
        plan_runs([("a", [1]), ("a", [2])])


def test_long_parameter_names_make_short_folder_names():
    runs = plan_runs([("emitters[0].rate_variation_that_is_long" * 3, [1.0])])
    assert len(runs[0].run_id) <= 110
    assert all(c.isalnum() or c in "._-" for c in runs[0].run_id)
