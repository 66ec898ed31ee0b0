"""Rigid bodies against walls: a box set on the floor stays put (no jitter, no sinking);
a dropped ball rebounds to e² of its height; a box slides down an incline with Coulomb
friction at g (sin α − μ cos α) and stays put where μ ≥ tan α."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motes.rigid import Ball, Body, Box, RigidBodies, Wall
from motes.world import World

G = 9.81


def test_a_box_set_on_the_floor_stays_at_rest():
    box = RigidBodies([Body.of(Box((0.2, 0.1)), density=500.0)], [[0.0, 0.05]],
                      gravity=[0.0, -G], walls=[Wall.make([0.0, 0.0], [0.0, 1.0])],
                      max_step=1e-3)
    world = World([box], fps=10.0)
    heights = []
    for _ in range(20):  # 2 s
        world.advance_frame()
        heights.append(float(box.position[0, 1]))
    assert np.ptp(heights) < 1e-9 and abs(heights[-1] - 0.05) < 1e-9  # no sinking
    assert np.abs(box.velocity).max() < 1e-9 and abs(box.angular_velocity[0]) < 1e-9


@pytest.mark.parametrize("restitution", [0.5, pytest.param(0.8, marks=pytest.mark.slow)])
def test_a_dropped_ball_rebounds_to_restitution_squared(restitution):
    radius, drop = 0.05, 1.0
    ball = RigidBodies([Body.of(Ball(radius, dim=2), density=1000.0)], [[0.0, radius + drop]],
                       gravity=[0.0, -G], max_step=1e-4,
                       walls=[Wall.make([0.0, 0.0], [0.0, 1.0], restitution=restitution)])
    world = World([ball], fps=200.0)
    bounced, top = False, 0.0
    for _ in range(300):  # 1.5 s: down, up and over the top
        world.advance_frame()
        if ball.velocity[0, 1] > 0:
            bounced = True
        if bounced:
            top = max(top, float(ball.position[0, 1]) - radius)
    # Tolerance: a step of 1e-4 s at 4.4 m/s moves 0.44 mm, 0.1 % of the drop.
    assert top == pytest.approx(restitution**2 * drop, rel=0.01)


@pytest.mark.parametrize(("angle", "mu"), [(30.0, 0.2), (30.0, 0.4), (20.0, 0.5)])
def test_a_box_on_an_incline_slides_at_the_coulomb_acceleration(angle, mu):
    alpha = math.radians(angle)
    normal = np.array([-math.sin(alpha), math.cos(alpha)])  # the slope rises to +x
    w, h = 0.2, 0.1
    start = normal * h / 2  # resting on the slope, its bottom face along it
    box = RigidBodies([Body.of(Box((w, h)), density=500.0)], [start], orientation=[alpha],
                      gravity=[0.0, -G], walls=[Wall.make([0.0, 0.0], normal, friction=mu)],
                      max_step=1e-3)
    World([box], fps=10.0).run(frames=10)  # 1 s
    along = -np.array([math.cos(alpha), math.sin(alpha)])  # downhill
    speed = float(box.velocity[0] @ along)
    expected = max(G * (math.sin(alpha) - mu * math.cos(alpha)), 0.0)
    if expected == 0.0:
        assert abs(speed) < 1e-9  # static friction holds it (tan 20° = 0.36 < 0.5)
    else:
        assert speed == pytest.approx(expected, rel=0.02)
    assert abs(float(box.orientation[0]) - alpha) < 1e-6  # it slides, it does not tip


def test_a_3d_box_dropped_flat_comes_to_rest_on_the_floor():
    size = np.array([0.3, 0.2, 0.1])
    box = RigidBodies([Body.of(Box(tuple(size)), density=500.0)], [[0.0, 0.0, 0.15]],
                      gravity=[0.0, 0.0, -G],
                      walls=[Wall.make([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], restitution=0.3,
                                       friction=0.5)],
                      max_step=1e-3)
    world = World([box], fps=10.0)
    world.run(frames=10)  # 1 s: falls 0.1 m, bounces, settles
    heights = []
    for _ in range(10):
        world.advance_frame()
        heights.append(float(box.position[0, 2]))
    assert np.ptp(heights) < 1e-9 and abs(heights[-1] - 0.05) < 1e-9
    assert np.abs(box.velocity).max() < 1e-9 and np.abs(box.angular_velocity).max() < 1e-9
