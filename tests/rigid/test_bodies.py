"""Rigid bodies alone against analytic truth: mass properties of a mesh box against the
closed form, free fall, torque-free tumbling (energy and angular momentum are invariants
of the exact flow; the step is first order, so their errors must halve with the step),
the intermediate-axis instability, loads at points, and bit-for-bit state round trips."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motes.geometry.mesh import TriangleMesh
from motes.rigid import Body, RigidBodies
from motes.rigid import mass as shapes
from motes.rigid.rotation import quaternion_matrix
from motes.world import World


def _box_mesh(size, offset, rotation=None):
    """The 12 outward triangles of a box of edges ``size`` centred at ``offset``."""
    corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5)
                        for z in (-0.5, 0.5)]) * size
    faces = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
             [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    rotation = np.eye(3) if rotation is None else rotation
    return TriangleMesh(vertices=corners @ rotation.T + offset,
                        triangles=np.array(faces, dtype=np.int64))


def test_a_mesh_box_has_the_mass_centre_and_inertia_of_the_analytic_box():
    size, density = np.array([0.3, 0.2, 0.1]), 700.0
    angle = 0.4
    rotation = np.array([[math.cos(angle), -math.sin(angle), 0.0],
                         [math.sin(angle), math.cos(angle), 0.0], [0.0, 0.0, 1.0]])
    offset = np.array([1.0, -2.0, 0.5])
    meshed = shapes.mesh(_box_mesh(size, offset, rotation), density)
    exact = shapes.box(size, density)
    assert meshed.volume == pytest.approx(0.006, rel=1e-12)
    assert meshed.mass == pytest.approx(exact.mass, rel=1e-12)
    np.testing.assert_allclose(meshed.center, offset, atol=1e-12)
    np.testing.assert_allclose(meshed.inertia, rotation @ exact.inertia @ rotation.T,
                               atol=1e-12 * exact.mass)


def test_an_inside_out_mesh_is_refused():
    box = _box_mesh(np.ones(3), np.zeros(3))
    flipped = TriangleMesh(vertices=box.vertices, triangles=box.triangles[:, ::-1].copy())
    with pytest.raises(ValueError, match="encloses no volume"):
        shapes.mesh(flipped, 1.0)


def _fall(dt):
    bodies = RigidBodies([Body(properties=shapes.sphere(0.1, 1000.0))], [[0.0, 0.0, 1.0]],
                         velocity=[[1.0, 0.0, 2.0]], gravity=[0.0, 0.0, -9.81], max_step=dt)
    World([bodies], fps=10.0).run(frames=5)  # 0.5 s
    exact = np.array([0.5, 0.0, 1.0 + 2.0 * 0.5 - 0.5 * 9.81 * 0.25])
    return float(np.linalg.norm(bodies.position[0] - exact))


def test_free_fall_converges_to_the_parabola_at_first_order():
    errors = [_fall(dt) for dt in (4e-3, 2e-3, 1e-3)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 5e-3
    np.testing.assert_allclose(orders, 1.0, atol=0.1)


def test_a_released_body_is_held_until_then_and_falls_from_rest():
    # Held (pushed or not) until t = 0.2 s, then the parabola from rest: the same first-order
    # step as free fall, so within g·t·dt of it after another 0.3 s.
    bodies = RigidBodies([Body(properties=shapes.sphere(0.1, 1000.0), release=0.2)],
                         [[0.0, 0.0, 1.0]], gravity=[0.0, 0.0, -9.81], max_step=1e-3)
    world = World([bodies], fps=10.0)
    world.run(frames=1)
    bodies.add_loads(np.zeros(1, np.int64), np.array([[5.0, 0.0, 0.0]]),
                     np.array([[0.0, 0.1, 1.0]]))  # a push while held is not taken
    world.run(frames=1)
    np.testing.assert_array_equal(bodies.position[0], [0.0, 0.0, 1.0])
    world.run(frames=3)
    assert bodies.position[0, 2] == pytest.approx(1.0 - 0.5 * 9.81 * 0.3**2, abs=9.81 * 0.3e-3)
    assert bodies.position[0, 0] == 0.0 and not np.any(bodies.angular_velocity)


INERTIA = np.diag([1.0, 2.0, 3.0])


def _top(omega, dt, seconds):
    properties = shapes.MassProperties(mass=1.0, center=np.zeros(3), inertia=INERTIA,
                                       volume=1.0)
    bodies = RigidBodies([Body(properties=properties)], [[0.0, 0.0, 0.0]], angular_velocity=[omega],
                         max_step=dt)
    return bodies, World([bodies], fps=1.0 / seconds)


def test_torque_free_tumbling_keeps_energy_and_angular_momentum_to_first_order():
    omega = np.array([0.3, 1.0, 0.2])
    energy0 = 0.5 * omega @ INERTIA @ omega
    momentum0 = INERTIA @ omega
    drifts = []
    for dt in (4e-3, 2e-3, 1e-3):
        bodies, world = _top(omega, dt, 10.0)
        world.run(frames=1)
        drifts.append((abs(bodies.kinetic_energy() / energy0 - 1.0),
                       float(np.linalg.norm(bodies.angular_momentum() - momentum0)
                             / np.linalg.norm(momentum0))))
    drifts_array = np.array(drifts)
    assert np.all(drifts_array[-1] < 2e-2)
    orders = np.log2(drifts_array[:-1] / drifts_array[1:])
    np.testing.assert_allclose(orders, 1.0, atol=0.25)


@pytest.mark.parametrize(("axis", "flips"), [
    pytest.param(0, False, marks=pytest.mark.slow), (1, True),  # the stable two: slow set
    pytest.param(2, False, marks=pytest.mark.slow)])
def test_only_the_intermediate_axis_is_unstable(axis, flips):
    """Spin about each principal axis with a 1e-3 wobble: about the largest and smallest
    moments it stays; about the intermediate one it flips over (Dzhanibekov)."""
    omega = np.full(3, 1e-3)
    omega[axis] = 2.0
    bodies, world = _top(omega, 1e-3, 0.1)
    along = []
    for _ in range(300):  # 30 s
        world.advance_frame()
        body_frame = quaternion_matrix(bodies.orientation[0]).T @ bodies.angular_velocity[0]
        along.append(body_frame[axis] / 2.0)
    assert bool(min(along) < -0.9) == flips
    if not flips:
        assert min(along) > 0.99


def test_a_force_at_a_point_pushes_and_turns_a_disc_as_newton_says():
    disc = shapes.sphere(0.5, 2.0, dim=2)  # m = π/2, I = m r²/2
    bodies = RigidBodies([Body(properties=disc)], [[0.0, 0.0]], max_step=1e-3)
    bodies.add_loads(np.array([0]), np.array([[0.0, 3.0]]), np.array([[0.5, 0.0]]))
    bodies.step(0.0, 1e-3)
    np.testing.assert_allclose(bodies.velocity[0], [0.0, 3.0 / disc.mass * 1e-3], rtol=1e-12)
    assert bodies.angular_velocity[0] == pytest.approx(0.5 * 3.0 / disc.inertia * 1e-3)
    bodies.step(1e-3, 1e-3)  # loads are cleared after each step
    assert bodies.angular_velocity[0] == pytest.approx(0.5 * 3.0 / disc.inertia * 1e-3)


def test_the_state_round_trips_bit_for_bit():
    def world():
        bodies = RigidBodies([Body(properties=shapes.box([0.3, 0.2, 0.1], 500.0)),
                              Body(properties=shapes.cylinder(0.1, 0.4, 800))],
                             [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]],
                             angular_velocity=[[1.0, 2.0, 0.5], [0.0, 3.0, 0.1]],
                             gravity=[0.0, 0.0, -9.81], max_step=2e-3)
        return bodies, World([bodies], fps=20.0)

    straight, whole = world()
    whole.run(frames=4)
    _, half = world()
    half.run(frames=2)
    again, resumed = world()
    resumed.load_state_dict(half.state_dict())
    resumed.run(frames=2)
    for key, value in straight.frame_arrays().items():
        assert np.array_equal(value, again.frame_arrays()[key]), key


@pytest.mark.parametrize(("make", "message"), [
    (lambda: shapes.box([1.0, -1.0], 1.0), "positive lengths"),
    (lambda: shapes.sphere(1.0, 0.0), "density must be > 0"),
    (lambda: shapes.cylinder(0.0, 1.0, 1.0), "radius and height must be > 0"),
    (lambda: RigidBodies([Body(properties=shapes.sphere(1.0, 1.0))], [[0.0, 0.0, 0.0]],
                         max_step=0.0),
     "max_step must be > 0"),
    (lambda: RigidBodies([Body(properties=shapes.sphere(1.0, 1.0))],
                         [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]),
     "one per body"),
])
def test_bad_bodies_are_refused(make, message):
    with pytest.raises(ValueError, match=message):
        make()
