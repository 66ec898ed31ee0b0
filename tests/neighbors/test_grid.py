"""The cell list finds exactly the brute-force pairs (hypothesis), open and periodic."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motes.neighbors import Domain, NeighborSearch, brute_force_pairs


@settings(max_examples=60, deadline=None)
@given(
    dim=st.sampled_from([2, 3]),
    n=st.integers(0, 120),
    radius=st.floats(0.05, 0.45),
    periodic=st.lists(st.booleans(), min_size=3, max_size=3),
    seed=st.integers(0, 2**32 - 1),
    lengths=st.lists(st.floats(1.0, 3.0), min_size=3, max_size=3),
)
def test_cell_list_equals_brute_force(dim, n, radius, periodic, seed, lengths):
    rng = np.random.default_rng(seed)
    lower = np.zeros(dim)
    upper = np.array(lengths[:dim])
    position = rng.uniform(lower, upper, (n, dim))
    # Some particles a little outside the box, as between rewraps.
    if n:
        position[: n // 5] += rng.normal(0, 0.1, (n // 5, dim))
    domain = Domain(lower=lower, upper=upper, periodic=periodic[:dim])
    search = NeighborSearch(domain=domain)
    expected = brute_force_pairs(position, radius, domain)
    # The first build counts exactly; later ones take the one-pass path with row capacity.
    for _ in range(2):
        lists = search.build(position, radius)
        assert lists.pairs() == expected
        # Every pair appears from both sides.
        assert lists.indices.shape[0] == 2 * len(expected)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(1, 200), radius=st.floats(0.01, 2.0), seed=st.integers(0, 2**32 - 1))
def test_open_boundaries_with_any_spread(n, radius, seed):
    rng = np.random.default_rng(seed)
    position = rng.normal(0, rng.uniform(0.1, 5.0), (n, 3))
    search = NeighborSearch()
    expected = brute_force_pairs(position, radius)
    for _ in range(2):
        assert search.build(position, radius).pairs() == expected


def test_verlet_skin_reuses_lists_until_particles_move_half_the_skin():
    rng = np.random.default_rng(0)
    domain = Domain(lower=(0, 0, 0), upper=(5, 5, 5), periodic=(True, True, True))
    search = NeighborSearch(domain=domain, skin=0.4)
    position = rng.uniform(0, 5, (400, 3))
    first = search.query(position, 1.0)
    moved = position + 0.19 / np.sqrt(3)  # 0.19 < skin/2
    assert search.query(moved, 1.0) is first
    # Still complete for the true radius at the moved positions.
    listed = search.query(moved, 1.0).pairs()
    assert brute_force_pairs(moved, 1.0, domain) <= listed
    further = position + 0.25 / np.sqrt(3)
    assert search.query(further, 1.0) is not first
    assert search.builds == 2


@pytest.mark.parametrize("check", [True, False])
def test_every_keeps_the_lists_between_decisions_and_counts_the_dangerous_steps(check):
    """LAMMPS' ``neigh_modify every 3 check yes|no``: no rebuild before the third step,
    however far the particles move (those steps are counted as dangerous, once a step);
    at the third, a rebuild if they moved past half the skin, or regardless with check no."""
    rng = np.random.default_rng(1)
    domain = Domain(lower=(0, 0, 0), upper=(5, 5, 5), periodic=(True, True, True))
    search = NeighborSearch(domain=domain, skin=0.4, every=3, check=check)
    position = rng.uniform(0, 5, (400, 3))
    first = search.query(position, 1.0)  # in the first step
    far = position + 0.3 / np.sqrt(3)  # past skin/2
    assert search.query(far, 1.0) is first
    search.step()
    assert search.query(far, 1.0) is first and search.query(far, 1.0) is first
    assert search.dangerous == 2 and search.builds == 1
    search.step()
    near = position + 0.1 / np.sqrt(3)  # within skin/2
    assert (search.query(near, 1.0) is first) == check
    search.step()
    # Check yes: the far positions are past half the skin at the fourth step, a rebuild.
    # Check no: rebuilt at the third, and the fourth is not a decision.
    assert search.query(far, 1.0) is not first
    assert search.builds == 2
    assert NeighborSearch(skin=0.4, every=3).get_state()["steps"] == 0


def test_every_must_be_at_least_one():
    with pytest.raises(ValueError, match="every must be ≥ 1, got 0"):
        NeighborSearch(every=0)


def test_periodic_box_must_hold_twice_the_radius():
    domain = Domain(lower=(0, 0), upper=(1, 1), periodic=(True, True))
    with pytest.raises(ValueError, match="twice the search radius"):
        NeighborSearch(domain=domain).build(np.zeros((3, 2)), 0.6)


@pytest.mark.parametrize("first", ["lattice", "crowd"])
def test_a_crowd_too_big_for_memory_is_a_clear_error_not_a_memory_error(monkeypatch, first):
    """2,000 particles squeezed into one spot need 4e6 pairs: over a budget of 1e6 the build
    stops after counting, with the crowd's place in the message — from the first build, and
    after a build of spread-out particles whose row length would otherwise be reused."""
    import motes.neighbors.grid as grid

    monkeypatch.setattr(grid, "pair_budget", lambda: 1_000_000)
    search = NeighborSearch()
    side = np.arange(20) * 0.1
    spread = np.stack(np.meshgrid(side, side, side[:5]), axis=-1).reshape(-1, 3)
    if first == "lattice":
        assert len(search.build(spread, 0.15).indices) > 0
    crowd = np.full((2000, 3), 0.5)
    with pytest.raises(grid.CrowdedError, match=r"3,998,000 neighbour pairs .* around the "
                                                r"particle at \(0\.5, 0\.5, 0\.5\)"):
        search.build(crowd, 0.15)
    assert issubclass(grid.CrowdedError, FloatingPointError)  # the world's "blew up"
