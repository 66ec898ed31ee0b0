"""Rigid bodies against each other, against analytic truth: a head-on collision of two
balls conserves momentum and leaves at e times the approach speed (Newton's law of
restitution); a stack of boxes on the floor stays at rest (no jitter, no sinking, in 2-D
and 3-D); a ball dropped on a fixed body rebounds to e² of its drop; a keyframed body
carries what rests on it."""

from __future__ import annotations

import numpy as np
import pytest

from motes.geometry.keyframes import Keyframes
from motes.rigid import Ball, Body, Box, Cylinder, RigidBodies, Wall
from motes.world import World

G = 9.81


@pytest.mark.parametrize("restitution", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("dim", [2, 3])
def test_a_head_on_collision_follows_newtons_law_of_restitution(restitution, dim):
    radius, m1, m2 = 0.1, 1000.0, 3000.0  # densities: a heavy ball hit by a light one
    start = np.zeros((2, dim))
    start[1, 0] = 0.5
    velocity = np.zeros((2, dim))
    velocity[0, 0] = 2.0
    balls = RigidBodies([Body.of(Ball(radius, dim=dim), density=m1, restitution=restitution),
                         Body.of(Ball(radius, dim=dim), density=m2, restitution=restitution)],
                        start, velocity=velocity, max_step=1e-3)
    mass = balls.mass_of.copy()
    before = balls.momentum().copy()
    World([balls], fps=10.0).run(frames=5)  # 0.5 s: they meet after 0.15 s
    np.testing.assert_allclose(balls.momentum(), before, atol=1e-12 * np.abs(before).max())
    u1, u2 = 2.0, 0.0
    expected_1 = (mass[0] * u1 + mass[1] * u2 - mass[1] * restitution * (u1 - u2)) / mass.sum()
    expected_2 = (mass[0] * u1 + mass[1] * u2 + mass[0] * restitution * (u1 - u2)) / mass.sum()
    np.testing.assert_allclose(balls.velocity[:, 0], [expected_1, expected_2], atol=1e-9)
    np.testing.assert_allclose(balls.velocity[:, 1:], 0.0, atol=1e-12)
    # They never overlap by more than round-off.
    gap = float(np.linalg.norm(balls.position[1] - balls.position[0])) - 2 * radius
    assert gap > -1e-9


@pytest.mark.parametrize("dim", [2, pytest.param(3, marks=pytest.mark.slow)])  # 12 s in 3-D
def test_a_stack_of_boxes_on_the_floor_stays_at_rest(dim):
    size = (0.3, 0.2, 0.1)[-dim:] if dim == 3 else (0.3, 0.1)
    height = size[-1]
    up = np.eye(dim)[-1]
    floor = Wall.make(np.zeros(dim), up)
    bodies = [Body.of(Box(size), density=d, friction=0.5) for d in (800.0, 500.0, 300.0)]
    start = np.array([(0.5 + k) * height * up for k in range(3)])
    start[1, 0] += 0.05  # not quite aligned: the top ones overhang
    stack = RigidBodies(bodies, start, gravity=-G * up, walls=[floor], max_step=1e-3)
    world = World([stack], fps=10.0)
    world.run(frames=5)
    settled = stack.position.copy()
    world.run(frames=10)  # 1 s more
    np.testing.assert_allclose(stack.position, settled, atol=1e-9)
    np.testing.assert_allclose(stack.position[:, -1], start[:, -1], atol=1e-9)
    assert np.abs(stack.velocity).max() < 1e-9 and np.abs(stack.angular_velocity).max() < 1e-9


@pytest.mark.parametrize("restitution", [pytest.param(0.5, marks=pytest.mark.slow),
                                         pytest.param(0.8, marks=pytest.mark.slow)])
def test_a_ball_dropped_on_a_fixed_cylinder_rebounds_to_restitution_squared(restitution):
    # Both in the slow set (CI time, 13 s each): the ball on the floor (tests/rigid/
    # test_contact.py) keeps the 0.5 rebound in CI.
    radius, drop = 0.05, 0.5
    top = 0.1  # the cylinder's top face, 0.2 m tall centred at z = 0
    ball = Body.of(Ball(radius), density=1000.0, restitution=restitution, friction=0.0)
    post = Body.of(Cylinder(0.2, 0.2), density=1000.0, restitution=restitution,
                   dynamic=False)
    bodies = RigidBodies([ball, post], [[0.0, 0.0, top + radius + drop], [0.0, 0.0, 0.0]],
                         gravity=[0.0, 0.0, -G], max_step=1e-4)
    world = World([bodies], fps=200.0)
    bounced, peak = False, 0.0
    for _ in range(200):  # 1 s: down, up and over the top
        world.advance_frame()
        bounced = bounced or bodies.velocity[0, 2] > 0
        if bounced:
            peak = max(peak, float(bodies.position[0, 2]) - top - radius)
    # Tolerance as for the floor: a 1e-4 s step at 3.1 m/s moves 0.3 mm, 0.06 % of the drop.
    assert peak == pytest.approx(restitution**2 * drop, rel=0.01)
    np.testing.assert_array_equal(bodies.position[1], [0.0, 0.0, 0.0])  # it does not move


def test_a_keyframed_platform_carries_a_box_resting_on_it():
    platform = Body.of(Box((1.0, 0.1)), density=1000.0, dynamic=False, friction=1.0,
                       path=Keyframes([(0.0, [0.0, 0.0]), (1.0, [0.0, 0.5])]))
    box = Body.of(Box((0.2, 0.2)), density=500.0, friction=1.0)
    bodies = RigidBodies([platform, box], [[0.0, 0.0], [0.0, 0.15]], gravity=[0.0, -G],
                         max_step=1e-3)
    World([bodies], fps=10.0).run(frames=10)  # lifted 0.5 m at 0.5 m/s
    np.testing.assert_allclose(bodies.position[0], [0.0, 0.5], atol=1e-12)
    assert bodies.position[1, 1] == pytest.approx(0.65, abs=1e-6)  # still on top of it
    assert abs(bodies.position[1, 0]) < 1e-9
