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


def _reference(dt, age, lifetime, position, region, tint, color, alpha_birth, alpha, size,
               radius_birth, min_intensity):
    """The NumPy passes the life kernel replaced: new ages, colours, alphas, radii, deaths."""
    age = age + dt
    dead = age > lifetime
    dead |= np.any((position < region[0]) | (position > region[1]), axis=1)
    a = np.clip(age / lifetime, 0.0, 1.0)
    colors = tint * color(a)
    alphas = alpha_birth * alpha(a)
    dead |= alphas * np.max(colors, axis=1) < min_intensity
    return age, colors, alphas, radius_birth * size(a), dead


def test_one_life_pass_equals_the_numpy_passes_bit_for_bit():
    """``Life.apply`` (one compiled pass) against ageing, the three ramps and the death
    tests written out in NumPy, on particles of every age, some outside the region, some
    faded under the intensity floor: the survivors' fields are the same bits."""
    from motes.particles.life import Life
    from motes.particles.operators import StepContext
    from motes.state import FieldSpec, Particles

    rng = np.random.default_rng(7)
    n, dt, region = 20_000, 0.01, ([-1.0, -1.0, 0.0], [1.0, 1.0, 2.0])
    color, alpha = Curve(stops=FIRE), Curve(stops=[[0.0, 0.0], [0.06, 1.0], [1.0, 0.0]])
    size = Curve(stops=[[0.0, 0.6], [0.3, 1.0], [1.0, 1.8]])
    particles = Particles(3, capacity=n, fields={
        name: FieldSpec(shape=(3,) if name in ("tint", "color") else ())
        for name in ("age", "lifetime", "tint", "color", "alpha", "alpha_birth", "radius",
                     "radius_birth")})
    position = rng.uniform(-1.1, 2.1, (n, 3))
    fields = {"age": rng.uniform(0.0, 0.6, n), "lifetime": rng.uniform(0.2, 0.5, n),
              "tint": rng.uniform(0.0, 1.0, (n, 3)), "alpha_birth": rng.uniform(0, 1, n),
              "radius_birth": rng.uniform(0.01, 0.1, n)}
    particles.add(position, np.zeros((n, 3)), np.ones(n), **fields)
    ids = particles.id[:n].copy()
    age, colors, alphas, radii, dead = _reference(
        dt, fields["age"], fields["lifetime"], position, np.array(region), fields["tint"],
        color, fields["alpha_birth"], alpha, size, fields["radius_birth"], 0.05)
    assert 0 < dead.sum() < n
    life = Life(color=color, alpha=alpha, size=size, min_intensity=0.05, region=region)
    life.apply(particles, StepContext(t=dt, dt=dt))
    assert life.deaths == dead.sum()
    kept = np.isin(ids, particles.id[:particles.n])
    np.testing.assert_array_equal(kept, ~dead)
    order = np.argsort(particles.id[:particles.n])  # survivors by id, as ids were given
    for name, expected in (("age", age), ("color", colors), ("alpha", alphas),
                           ("radius", radii)):
        np.testing.assert_array_equal(particles.field(name)[order], expected[~dead])
