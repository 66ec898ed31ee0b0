"""Reynolds' rules, one at a time, and steer-to-avoid (issue 6's scripted cases)."""

from __future__ import annotations

import numpy as np
import pytest

from motes.boids import Flock, Goal, polarization
from motes.boids import _kernels as kernels
from motes.contact.colliders import Box, Plane, Sphere
from motes.neighbors.grid import NeighborSearch
from motes.particles.operators import StepContext
from motes.particles.projections import SpeedLimit
from motes.particles.system import ParticleSystem
from motes.state import FieldSpec, Particles
from motes.world.simulation import Simulation

QUIET = {"avoidance": 0.0, "separation": 0.0, "alignment": 0.0, "cohesion": 0.0}


def _flock_system(position, velocity, flock, limits=(0.0, np.inf), leader=None):
    n, dim = np.shape(position)
    particles = Particles(dim, capacity=n, fields={"leader": FieldSpec(default=0.0)})
    particles.add(np.asarray(position, float), np.asarray(velocity, float), 1.0,
                  leader=np.zeros(n) if leader is None else leader)
    return ParticleSystem(particles=particles, forces=[flock],
                          neighbors=NeighborSearch(skin=0.2),
                          projections=[SpeedLimit(minimum=limits[0], maximum=limits[1])])


def _acceleration(system):
    out = np.zeros((system.particles.n, system.dim))
    system.forces_at(0.0, system.state(), out)
    return out / system.particles.mass[:, None]


def _run(system, seconds, dt=0.01, observe=None):
    simulation = Simulation(system=system, method="symplectic_euler", dt=dt, fps=1.0 / dt)
    for _ in range(round(seconds / dt)):
        simulation.advance_frame()
        if observe is not None:
            observe(system)
    return simulation


def test_two_boids_too_close_separate():
    flock = Flock(**{**QUIET, "separation": 1.0}, radius=1.0, separation_radius=0.5,
                  field_of_view=360)
    system = _flock_system([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0]], np.zeros((2, 3)), flock)
    accel = _acceleration(system)
    assert accel[0, 0] < 0 < accel[1, 0]  # pushed apart along the line between them
    np.testing.assert_allclose(accel[0], -accel[1])
    _run(system, 1.0)
    gap = np.linalg.norm(system.particles.position[1] - system.particles.position[0])
    assert gap >= 0.5 - 1e-9  # apart until separation stops acting, at the separation radius


@pytest.mark.parametrize("dim", [2, 3])
def test_alignment_alone_drives_polarisation_to_one(dim):
    rng = np.random.default_rng(4)
    n = 60
    position = rng.uniform(-0.6, 0.6, (n, dim))  # all within one another's radius
    velocity = rng.normal(size=(n, dim))
    velocity /= np.linalg.norm(velocity, axis=1, keepdims=True)
    # A radius wide enough that the group, flying apart at first, stays one neighbourhood.
    flock = Flock(**{**QUIET, "alignment": 1.0}, radius=50.0, field_of_view=360,
                  max_speed=1.0, max_accel=2.0)
    system = _flock_system(position, velocity, flock, limits=(1.0, 1.0))
    before = polarization(system.particles.velocity)
    _run(system, 15.0, dt=0.02)
    assert before < 0.5
    assert polarization(system.particles.velocity) > 0.999


def test_cohesion_alone_contracts_the_group():
    rng = np.random.default_rng(5)
    position = rng.uniform(-1.0, 1.0, (40, 3))
    flock = Flock(**{**QUIET, "cohesion": 1.0}, radius=5.0, field_of_view=360,
                  max_speed=1.0, max_accel=1.0)
    system = _flock_system(position, np.zeros((40, 3)), flock)
    spread = np.linalg.norm(position - position.mean(axis=0), axis=1).mean()
    _run(system, 3.0)
    after = system.particles.position
    assert np.linalg.norm(after - after.mean(axis=0), axis=1).mean() < 0.8 * spread


def test_field_of_view_excludes_boids_behind():
    flock = Flock(**{**QUIET, "cohesion": 1.0}, radius=2.0, field_of_view=180)
    # Boid 0 flies along +x; boid 1 is behind it, boid 2 ahead.
    system = _flock_system([[0.0, 0.0], [-1.0, 0.0], [5.0, 0.0]],
                           [[1.0, 0.0], [1.0, 0.0], [1.0, 0.0]], flock)
    accel = _acceleration(system)
    np.testing.assert_array_equal(accel[0], 0.0)  # its only neighbour is behind it
    assert accel[1, 0] > 0  # boid 1 sees boid 0 ahead and closes in
    wide = Flock(**{**QUIET, "cohesion": 1.0}, radius=2.0, field_of_view=360)
    system = _flock_system([[0.0, 0.0], [-1.0, 0.0], [5.0, 0.0]],
                           [[1.0, 0.0], [1.0, 0.0], [1.0, 0.0]], wide)
    assert _acceleration(system)[0, 0] < 0  # seen all round, it steers back toward boid 1


@pytest.mark.parametrize("arbitration", ["priority", "sum"])
def test_allocation_never_exceeds_the_maximum_acceleration(arbitration):
    rng = np.random.default_rng(6)
    n = 400
    flock = Flock(radius=1.0, max_speed=2.0, max_accel=3.0, avoidance=1.0, separation=1.0,
                  alignment=1.0, cohesion=1.0, goal=1.0, migration=1.0, wander=1.0,
                  arbitration=arbitration, obstacles=[Sphere(center=[0, 0, 0], radius=1.0)],
                  goals=[Goal(center=[3.0, 0, 0])])
    system = _flock_system(rng.uniform(-2, 2, (n, 3)), rng.normal(size=(n, 3)), flock)
    accel = np.linalg.norm(_acceleration(system), axis=1)
    assert accel.max() <= 3.0 * (1 + 1e-12)
    assert accel.max() > 2.9  # the budget is used, not left idle


def test_priority_gives_avoidance_precedence():
    """A boid about to hit a wall spends all its acceleration on avoidance."""
    wall = Plane(point=[0.0, 0.0, 0.0], normal=[1.0, 0.0, 0.0])
    flock = Flock(avoidance=1.0, separation=0.0, alignment=0.0, cohesion=0.0, goal=1.0,
                  max_accel=5.0, max_speed=2.0, lookahead=1.0, margin=0.1,
                  obstacles=[wall], goals=[Goal(center=[-10.0, 3.0, 0.0])])
    # Inside the wall's margin (urgency 1), with a goal beyond the wall asking for more.
    system = _flock_system([[0.05, 0.0, 0.0]], [[-2.0, 0.0, 0.0]], flock)
    np.testing.assert_array_equal(_acceleration(system)[0], [5.0, 0.0, 0.0])
    # Farther out the avoidance request is smaller and the goal gets what is left.
    system = _flock_system([[0.6, 0.0, 0.0]], [[-2.0, 0.0, 0.0]], flock)
    accel = _acceleration(system)[0]
    avoid = 5.0 * (1.0 - 0.5 / 2.0)  # urgency 1 − gap / (lookahead × speed)
    goal = accel - [avoid, 0.0, 0.0]
    np.testing.assert_allclose(np.linalg.norm(goal), 5.0 - avoid, rtol=1e-12)
    summed = Flock(avoidance=1.0, separation=0.0, alignment=0.0, cohesion=0.0, goal=1.0,
                   max_accel=5.0, max_speed=2.0, lookahead=1.0, margin=0.1,
                   arbitration="sum", obstacles=[wall], goals=[Goal(center=[-10.0, 3.0, 0.0])])
    # A boid at rest: the goal asks for nearly a full −x acceleration, opposing avoidance.
    system = _flock_system([[0.05, 0.0, 0.0]], [[0.0, 0.0, 0.0]], flock)
    np.testing.assert_array_equal(_acceleration(system)[0], [5.0, 0.0, 0.0])
    system = _flock_system([[0.05, 0.0, 0.0]], [[0.0, 0.0, 0.0]], summed)
    assert _acceleration(system)[0, 0] < 1.0  # a weighted sum lets the goal cancel it


OBSTACLES = {
    "plane": (Plane(point=[0.0, 0.0, 0.0], normal=[1.0, 0.0, 0.0]),
              lambda x: x[:, 0]),
    "sphere": (Sphere(center=[-2.0, 0.0, 0.0], radius=1.5),
               lambda x: np.linalg.norm(x - [-2.0, 0.0, 0.0], axis=1) - 1.5),
    "box": (Box(lower=[-4.0, -1.5, -1.5], upper=[-1.0, 1.5, 1.5], inside=False),
            lambda x: Box(lower=[-4.0, -1.5, -1.5], upper=[-1.0, 1.5, 1.5],
                          inside=False).distance(x)),
}


@pytest.mark.parametrize("name", sorted(OBSTACLES))
def test_no_boid_enters_an_obstacle_flying_straight_at_it(name):
    """Scripted fly-at-the-wall: boids aimed at the obstacle, goals and migration beyond."""
    shape, distance = OBSTACLES[name]
    rng = np.random.default_rng(7)
    n = 200
    position = np.column_stack([rng.uniform(4.0, 8.0, n), rng.uniform(-1.2, 1.2, (n, 2))])
    velocity = np.tile([-3.0, 0.0, 0.0], (n, 1))
    flock = Flock(radius=0.6, separation_radius=0.3, max_speed=3.0, max_accel=10.0,
                  avoidance=1.0, separation=0.5, alignment=0.2, cohesion=0.2, migration=1.0,
                  migrate=[-1.0, 0.0, 0.0], lookahead=1.0, margin=0.2, obstacles=[shape])
    system = _flock_system(position, velocity, flock, limits=(1.0, 3.0))
    closest = []
    _run(system, 6.0, dt=0.01,
         observe=lambda s: closest.append(float(distance(s.particles.position).min())))
    assert min(closest) > 0.0
    assert min(closest) < 1.0  # they did reach the obstacle


def test_leaders_pull_followers():
    """Followers weigh a leader more; the leader itself ignores the flock."""
    flock = Flock(**{**QUIET, "cohesion": 1.0}, radius=3.0, field_of_view=360,
                  leader_weight=10.0)
    position = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]
    system = _flock_system(position, np.zeros((3, 2)), flock, leader=np.array([0.0, 1.0, 0.0]))
    accel = _acceleration(system)
    np.testing.assert_array_equal(accel[1], 0.0)
    plain = _flock_system(position, np.zeros((3, 2)), flock)
    towards_leader = accel[0] @ [1.0, 0.0]
    assert towards_leader > _acceleration(plain)[0] @ [1.0, 0.0]


@pytest.mark.parametrize("kind", ["seek", "arrive", "flee"])
def test_goals(kind):
    goal = Goal(center=[2.0, 0.0], kind=kind, radius=5.0)
    flock = Flock(**QUIET, goal=1.0, max_speed=1.0, max_accel=1.0, goals=[goal])
    system = _flock_system([[0.0, 0.0]], [[0.0, 0.0]], flock)
    accel = _acceleration(system)[0]
    if kind == "flee":
        assert accel[0] < 0
    else:
        assert accel[0] > 0
    if kind == "arrive":  # slows within its radius: asks for 2/5 of the top speed
        np.testing.assert_allclose(accel, [0.4, 0.0])


def test_goal_orbits():
    goal = Goal(center=[0.0, 0.0, 1.0], orbit_radius=2.0, orbit_period=4.0)
    np.testing.assert_allclose(goal.position(0.0), [2.0, 0.0, 1.0])
    np.testing.assert_allclose(goal.position(1.0), [0.0, 2.0, 1.0], atol=1e-12)


def test_wander_is_deterministic_and_smooth():
    flock = Flock(**QUIET, wander=1.0, wander_rate=1.0, seed=9)
    system = _flock_system([[0.0, 0.0, 0.0], [9.0, 0.0, 0.0]], [[1.0, 0, 0], [1.0, 0, 0]], flock)
    out = [np.zeros((2, 3)) for _ in range(3)]
    for k, t in enumerate((0.30, 0.30, 0.31)):
        system.forces_at(t, system.state(), out[k])
    np.testing.assert_array_equal(out[0], out[1])
    assert 0 < np.abs(out[2] - out[0]).max() < 0.1  # changes a little over 0.01 s
    assert np.abs(out[0][0] - out[0][1]).max() > 0.01  # each boid its own


def test_hash_uniform_is_uniform():
    draws = np.array([kernels.hash_uniform(3, i, 5, 0) for i in range(20000)])
    assert draws.min() >= 0 and draws.max() < 1
    counts, _ = np.histogram(draws, bins=10, range=(0, 1))
    chi_square = float(((counts - 2000.0) ** 2 / 2000.0).sum())
    assert chi_square < 27.9  # 99.9 % point of χ² with 9 degrees of freedom


def test_speed_limit():
    particles = Particles(2, capacity=3)
    particles.add(np.zeros((3, 2)), [[0.1, 0.0], [0.0, 5.0], [0.0, 0.0]], 1.0)
    assert SpeedLimit(minimum=0.5, maximum=2.0).apply(particles, StepContext(t=0.0, dt=0.0))
    np.testing.assert_allclose(particles.velocity, [[0.5, 0.0], [0.0, 2.0], [0.0, 0.0]])
    with pytest.raises(ValueError, match="speed limits"):
        SpeedLimit(minimum=2.0, maximum=1.0)


def test_bad_parameters():
    with pytest.raises(ValueError, match="field_of_view"):
        Flock(field_of_view=0.0)
    with pytest.raises(ValueError, match="strengths"):
        Flock(cohesion=2.0)
    with pytest.raises(ValueError, match="solid"):
        Flock(obstacles=[Sphere(center=[0, 0, 0], radius=1.0, inside=True)])
    with pytest.raises(ValueError, match="goal kind"):
        Goal(center=[0.0, 0.0], kind="chase")  # type: ignore[arg-type]


def test_spatial_sort_changes_storage_order_not_the_flight():
    """Sorting into cell order is a relabelling: the same boids fly the same paths."""
    from motes.particles.projections import SpatialSort

    rng = np.random.default_rng(11)
    position, velocity = rng.uniform(0, 6, (300, 3)), rng.normal(size=(300, 3))
    runs = []
    for sort in (False, True):
        flock = Flock(radius=1.0, max_speed=2.0, max_accel=4.0)
        system = _flock_system(position, velocity, flock, limits=(0.5, 2.0))
        if sort:
            system.operators.insert(0, SpatialSort(every=3, cell=1.0))
        _run(system, 0.2, dt=0.02)
        by_id = np.argsort(system.particles.id)
        runs.append((system.particles.id.copy(), system.particles.position[by_id]))
    assert not np.array_equal(runs[0][0], runs[1][0])  # stored in another order
    # Equal up to the summation order of the neighbour gathers.
    np.testing.assert_allclose(runs[1][1], runs[0][1], atol=1e-10)
