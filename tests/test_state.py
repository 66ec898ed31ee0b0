"""Particles: the state block, views, growth, removal and stable ids."""

import numpy as np
import pytest

from motes.state import FieldSpec, Particles


@pytest.mark.parametrize("dim", [2, 3])
def test_views_share_memory_with_the_state_block(dim):
    particles = Particles(dim, capacity=2)
    particles.add(np.ones((5, dim)), np.full((5, dim), 2.0))
    state = particles.state()
    assert state.shape == (2 * 5 * dim,)
    assert np.shares_memory(state, particles.position)
    assert np.shares_memory(state, particles.velocity)
    np.testing.assert_array_equal(state[: 5 * dim], 1.0)
    np.testing.assert_array_equal(state[5 * dim :], 2.0)
    particles.position[0, 0] = 7.0
    assert state[0] == 7.0


def test_the_block_is_told_from_a_copy_of_it():
    particles = Particles(3, capacity=4)
    particles.add(np.ones((3, 3)))
    assert particles.holds_state(particles.state())
    assert not particles.holds_state(particles.state().copy())
    assert not particles.holds_state(particles.state()[:-1])


def test_growth_keeps_data_and_ids():
    particles = Particles(2, capacity=1, fields={"age": FieldSpec(default=0.5)})
    first = particles.add([[0.0, 0.0]], [[1.0, 1.0]], mass=2.0)
    second = particles.add(np.arange(20.0).reshape(10, 2), age=3.0)
    assert particles.capacity >= 11
    np.testing.assert_array_equal(particles.id, np.concatenate([first, second]))
    np.testing.assert_array_equal(particles.velocity[0], [1.0, 1.0])
    assert particles.mass[0] == 2.0
    assert particles.field("age")[0] == 0.5
    np.testing.assert_array_equal(particles.field("age")[1:], 3.0)


def test_remove_keeps_order_and_never_reuses_ids():
    particles = Particles(3)
    particles.add(np.arange(30.0).reshape(10, 3), np.arange(30.0).reshape(10, 3) * 10)
    dead = np.zeros(10, dtype=bool)
    dead[[1, 4, 5]] = True
    assert particles.remove(dead) == 3
    np.testing.assert_array_equal(particles.id, [0, 2, 3, 6, 7, 8, 9])
    np.testing.assert_array_equal(particles.position[:, 0], [0, 6, 9, 18, 21, 24, 27])
    np.testing.assert_array_equal(particles.velocity[:, 0], [0, 60, 90, 180, 210, 240, 270])
    new = particles.add([[0.0, 0.0, 0.0]])
    assert new[0] == 10


def test_remove_moves_every_array_with_its_particle():
    particles = Particles(2, fields={"color": FieldSpec(shape=(3,)), "age": FieldSpec()})
    rng = np.random.default_rng(2)
    x, v = rng.normal(size=(50, 2)), rng.normal(size=(50, 2))
    color, mass = rng.uniform(size=(50, 3)), rng.uniform(1.0, 2.0, 50)
    particles.add(x, v, mass=mass, color=color, age=np.arange(50.0))
    dead = rng.uniform(size=50) < 0.4
    assert particles.remove(dead) == dead.sum()
    alive = ~dead
    for got, want in ((particles.position, x), (particles.velocity, v),
                      (particles.mass, mass), (particles.field("color"), color),
                      (particles.field("age"), np.arange(50.0)), (particles.id, np.arange(50))):
        np.testing.assert_array_equal(got, want[alive])
    assert particles.remove(np.ones(particles.n, dtype=bool)) == alive.sum()
    assert particles.n == 0 and particles.position.shape == (0, 2)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"position": [[0.0, 0.0]], "mass": -1.0}, ValueError, "masses must be positive"),
        ({"position": [[0.0, 0.0]], "mass": 0.0}, ValueError, "masses must be positive"),
        ({"position": [[0.0, 0.0, 0.0]]}, ValueError, r"shape \(k, 2\), got \(1, 3\)"),
        ({"position": [[0.0, 0.0]], "unknown": 1.0}, KeyError, "unknown particle fields"),
    ],
)
def test_bad_particles_are_refused(kwargs, error, message):
    with pytest.raises(error, match=message):
        Particles(2).add(**kwargs)


def test_dimension_must_be_two_or_three():
    with pytest.raises(ValueError, match="dim"):
        Particles(4)


def test_an_added_field_starts_at_its_default_grows_and_survives_removal():
    particles = Particles(2, capacity=2)
    particles.add(np.zeros((2, 2)), mass=1.0)
    particles.add_field("heat", FieldSpec(default=3.0))
    np.testing.assert_array_equal(particles.field("heat"), [3.0, 3.0])
    particles.field("heat")[1] = 7.0
    particles.add(np.ones((3, 2)), mass=1.0)  # past the capacity: the field grows too
    np.testing.assert_array_equal(particles.field("heat"), [3.0, 7.0, 3.0, 3.0, 3.0])
    particles.remove(np.array([True, False, False, False, False]))
    np.testing.assert_array_equal(particles.field("heat"), [7.0, 3.0, 3.0, 3.0])
    with pytest.raises(ValueError, match="particle field 'heat' exists already"):
        particles.add_field("heat")
    with pytest.raises(ValueError, match="particle field 'position' exists already"):
        particles.add_field("position")
