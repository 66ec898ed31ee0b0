"""The Vicsek model against the facts of Vicsek et al. 1995 (*Phys. Rev. Lett.* 75, 1226)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from motes.boids import cluster_count, nearest_neighbor_distance, polarization
from motes.neighbors.grid import Domain
from motes.scene.build import build_scene
from motes.scene.load import SceneError, load_scene


def _mean_polarization(noise: float, steps: int = 800, burn_in: int = 300,
                       **overrides: object) -> float:
    sets = [f"noise={noise}", f"steps={steps}", "output_every=1",
            *(f"{k}={v}" for k, v in overrides.items())]
    built = build_scene(load_scene("vicsek", tuple(sets)).scene)
    values: list[float] = []
    simulation = built.world
    for _ in range(steps):
        simulation.advance_frame()
        if simulation.steps > burn_in:
            values.append(polarization(simulation.system.particles.velocity))
    return float(np.mean(values))


def test_issue_overrides_work_exactly_as_written():
    scene = load_scene("vicsek", ("noise=2.0", "count=300", "box=7.0", "speed=0.03",
                                  "radius=1.0", "steps=500", "seed=1")).scene
    assert (scene.noise, scene.count, scene.box, scene.speed, scene.radius, scene.steps,
            scene.seed) == (2.0, 300, 7.0, 0.03, 1.0, 500, 1)
    built = build_scene(scene)
    assert built.world.primary.system.particles.n == 300
    speeds = np.linalg.norm(built.world.primary.system.particles.velocity, axis=1)
    np.testing.assert_allclose(speeds, 0.03)


def test_no_noise_aligns_completely():
    """η = 0: every heading the same within a few hundred steps (ρ ≈ 6: one connected group)."""
    assert _mean_polarization(0.0, steps=400, burn_in=300) > 0.999


def test_full_noise_is_disordered_like_random_headings():
    """η = 2π: v_a ≈ √π / (2√N), the mean length of the average of N random unit vectors.

    Headings are redrawn uniformly every step, so 500 samples of v_a (σ ≈ 0.027 each) pin the
    mean to about ±0.0012; 10 % is four standard errors.
    """
    expected = np.sqrt(np.pi) / (2.0 * np.sqrt(300))
    assert _mean_polarization(2.0 * np.pi) == pytest.approx(expected, rel=0.10)


@pytest.mark.slow  # 20 s; the validation suite's vicsek-transition runs in CI
def test_polarisation_falls_monotonically_with_noise():
    """N = 300, L = 7, v = 0.03, r = 1: v_a decreases with η, and is above 0.5 for η ≤ 2."""
    noises = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 2.0 * np.pi]
    values = [_mean_polarization(eta) for eta in noises]
    assert all(a > b for a, b in itertools.pairwise(values)), values
    assert values[2] > 0.5


def test_resume_is_bit_for_bit():
    """The noise is a hash of (seed, id, step): a restored state continues identically."""
    scene = load_scene("vicsek", ("steps=60", "output_every=1")).scene
    straight = build_scene(scene).world
    for _ in range(60):
        straight.advance_frame()
    first = build_scene(scene).world
    for _ in range(25):
        first.advance_frame()
    saved = first.state_dict()
    resumed = build_scene(scene).world
    resumed.load_state_dict(saved)
    for _ in range(35):
        resumed.advance_frame()
    np.testing.assert_array_equal(resumed.system.particles.position,
                                  straight.system.particles.position)


def test_steps_must_be_a_multiple_of_output_every():
    with pytest.raises(SceneError, match="multiple of output_every"):
        load_scene("vicsek", ("steps=333",))


def test_nearest_neighbor_distance_and_clusters_use_the_minimum_image():
    domain = Domain(lower=[0.0, 0.0], upper=[10.0, 10.0], periodic=[True, True])
    position = np.array([[0.1, 5.0], [9.9, 5.0], [5.0, 5.0], [5.0, 5.5]])
    # Pairs across the seam are 0.2 apart; the middle pair 0.5.
    assert nearest_neighbor_distance(position, domain) == pytest.approx((0.2 + 0.2 + 0.5
                                                                          + 0.5) / 4)
    assert cluster_count(position, 0.3, domain) == 3
    assert cluster_count(position, 0.6, domain) == 2
    assert cluster_count(position, 0.6) == 3  # open: the seam pair is 9.8 apart
    assert nearest_neighbor_distance(position) == pytest.approx((0.5 + 4.9 * 2 + 0.5) / 4)


def test_polarization_limits():
    assert polarization(np.tile([0.3, 0.4], (10, 1))) == pytest.approx(1.0)
    assert polarization(np.array([[1.0, 0.0], [-1.0, 0.0]])) == pytest.approx(0.0)
    assert polarization(np.zeros((3, 2))) == 0.0
