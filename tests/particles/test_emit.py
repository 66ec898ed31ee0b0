"""Reeves emitters and particle life: statistics, cones, lifetimes, steady state, ids."""

import numpy as np
import pytest

from motes.forces import CurlNoise, Gravity
from motes.particles.emit import LIFE_FIELDS, Emitter, sample_cone
from motes.particles.life import Curve, Life
from motes.particles.operators import StepContext
from motes.particles.system import ParticleSystem
from motes.state import FieldSpec, Particles
from motes.world.simulation import Simulation


def _particles(dim=3):
    fields = {name: FieldSpec(shape=(3,) if name in ("tint", "color") else (),
                              default=np.inf if name == "lifetime" else 1.0)
              for name in LIFE_FIELDS}
    return Particles(dim, fields=fields)


def test_uniform_counts_keep_the_mean_rate_exactly_in_the_long_run():
    emitter = Emitter(rate=1234.5, rate_variation=400.0, center=(0, 0, 0), seed=1)
    dt = 1 / 240
    counts = np.array([emitter.count(k * dt, dt) for k in range(24000)])
    # Fractions are carried, so the total differs from rate·T by less than one particle
    # plus the variation's random walk (uniform ±400/s each step).
    spread = 400.0 * dt * np.sqrt(len(counts) / 3)
    assert abs(counts.sum() - 1234.5 * dt * len(counts)) < 1 + 5 * spread


def test_poisson_counts_have_mean_and_variance_equal_to_rate_dt():
    emitter = Emitter(rate=600.0, distribution="poisson", center=(0, 0, 0), seed=2)
    dt = 0.01
    counts = np.array([emitter.count(0.0, dt) for _ in range(20000)])
    standard_error = np.sqrt(6.0 / len(counts))
    assert counts.mean() == pytest.approx(6.0, abs=5 * standard_error)
    assert counts.var() == pytest.approx(6.0, rel=0.05)


def test_rate_changes_linearly_and_stops():
    emitter = Emitter(rate=100.0, rate_change=50.0, start=1.0, stop=3.0, center=(0, 0, 0))
    assert emitter.mean_rate(0.5) == 0.0
    assert emitter.mean_rate(2.0) == pytest.approx(150.0)
    assert emitter.mean_rate(3.0) == 0.0


@pytest.mark.parametrize("dim", [2, 3])
def test_directions_lie_in_the_cone_and_fill_it_uniformly(dim):
    rng = np.random.default_rng(3)
    axis = np.array([0.3, 0.4, 0.87])[:dim]
    angle = np.radians(25.0)
    directions = sample_cone(axis, angle, 200000, rng)
    cosines = directions @ (axis / np.linalg.norm(axis))
    assert np.all(cosines >= np.cos(angle) - 1e-12)
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1.0, atol=1e-12)
    if dim == 3:
        # Uniform on the cap: cos θ uniform on [cos α, 1].
        assert cosines.mean() == pytest.approx((1 + np.cos(angle)) / 2, abs=1e-3)
    else:
        angles = np.arccos(np.clip(cosines, -1, 1))
        assert angles.mean() == pytest.approx(angle / 2, abs=2e-3)


def test_initial_attributes_follow_mean_and_variation():
    particles = _particles()
    emitter = Emitter(rate=1e6, center=(0, 0, 0), speed=3.0, speed_variation=1.0,
                      lifetime=2.0, lifetime_variation=0.5, color=(0.8, 0.4, 0.2),
                      color_variation=(0.1, 0.1, 0.1), seed=4)
    emitter.emit(particles, 0.0, 0.1)
    n = particles.n
    assert n == 100000
    speed = np.linalg.norm(particles.velocity, axis=1)
    # Uniform on [mean − var, mean + var]: variance var²/3.
    assert speed.mean() == pytest.approx(3.0, abs=0.01)
    assert speed.var() == pytest.approx(1.0 / 3.0, rel=0.02)
    lifetime = particles.field("lifetime")
    assert lifetime.min() >= 1.5 and lifetime.max() <= 2.5
    assert particles.field("tint")[:, 0].mean() == pytest.approx(0.8, abs=0.002)
    ages = particles.field("age")
    assert ages.min() >= 0.0 and ages.max() <= 0.1


def _fountain(rate=2000.0, lifetime=0.5, variation=0.2, seed=0):
    emitter = Emitter(rate=rate, center=(0, 0, 0), shape="disc", size=(0.1,), cone=20,
                      speed=2.0, lifetime=lifetime, lifetime_variation=variation, seed=seed)
    system = ParticleSystem(particles=_particles(), forces=[Gravity(acceleration=(0, 0, -9.8))],
                            emitters=[emitter], life=Life())
    return system


def test_lifetimes_are_honoured_and_the_steady_state_is_rate_times_lifetime():
    system = _fountain()
    counts = []

    def check(sim):
        particles = sim.system.particles
        assert np.all(particles.field("age") <= particles.field("lifetime"))
        counts.append(particles.n)

    Simulation(system=system, method="symplectic_euler", dt=0.002, fps=50,
               observers=[check]).run(frames=150)
    steady = np.array(counts[50:])
    assert steady.mean() == pytest.approx(2000.0 * 0.5, rel=0.03)


@pytest.mark.slow
def test_memory_stays_flat_in_a_steady_state():
    system = _fountain()
    simulation = Simulation(system=system, method="symplectic_euler", dt=0.002, fps=50)
    simulation.run(frames=150)
    capacity = system.particles.capacity
    simulation.run(frames=600)  # 12 more lifetimes, births = deaths
    assert system.particles.capacity == capacity
    assert capacity <= 4 * 2000 * 0.5  # geometric growth overshoots by at most 2×, twice


def test_ids_are_never_reused():
    system = _fountain(rate=500.0, lifetime=0.1, variation=0.05)
    seen = set()
    previous = set()

    def record(sim):
        nonlocal previous
        ids = set(sim.system.particles.id.tolist())
        born = ids - previous
        assert not (born & seen)  # no new particle carries an id that lived before
        seen.update(ids)
        previous = ids

    Simulation(system=system, method="symplectic_euler", dt=0.002, fps=50,
               observers=[record]).run(frames=60)
    assert len(seen) == pytest.approx(500 * 1.2, rel=0.1)  # rate × duration


def test_same_seed_same_run():
    runs = []
    for _ in range(2):
        system = _fountain(seed=9)
        Simulation(system=system, method="symplectic_euler", dt=0.002, fps=50).run(frames=20)
        runs.append(system.particles.position.copy())
    np.testing.assert_array_equal(runs[0], runs[1])


def test_ramps_interpolate_over_normalised_age():
    curve = Curve(stops=[(0.0, (1.0, 1.0, 1.0)), (0.5, (1.0, 0.5, 0.0)), (1.0, (0.0, 0.0, 0.0))])
    values = curve(np.array([0.0, 0.25, 0.5, 1.0]))
    np.testing.assert_allclose(values, [[1, 1, 1], [1, 0.75, 0.5], [1, 0.5, 0], [0, 0, 0]])
    with pytest.raises(ValueError, match="increasing positions within"):
        Curve(stops=[(0.5, 1.0), (0.2, 0.0)])


@pytest.mark.parametrize("dim", [2, 3])
def test_curl_noise_flow_is_divergence_free(dim):
    noise = CurlNoise(amplitude=0.7, wavelength=0.4, coefficient=1.0, dim=dim, seed=3)
    rng = np.random.default_rng(0)
    points = rng.uniform(-1, 1, (200, dim))
    h = 1e-5
    divergence = np.zeros(200)
    for k in range(dim):
        step = np.zeros(dim)
        step[k] = h
        divergence += (noise.velocity(0.3, points + step)[:, k]
                       - noise.velocity(0.3, points - step)[:, k]) / (2 * h)
    scale = 0.7 * 2 * np.pi / 0.4  # |∇u| ~ amplitude × wavenumber
    assert np.max(np.abs(divergence)) < 1e-8 * scale
    speed = np.linalg.norm(noise.velocity(0.0, rng.uniform(-5, 5, (20000, dim))), axis=1)
    assert np.sqrt(np.mean(speed**2)) == pytest.approx(0.7, rel=0.1)


def test_curl_noise_pointwise_kernel_matches_its_array_form():
    from motes.ode import ExplicitRK, RungeKutta4
    from motes.ode.integrate import FunctionSystem

    noise = CurlNoise(amplitude=0.5, wavelength=0.3, coefficient=0.01, seed=1)
    particles = _particles()
    rng = np.random.default_rng(2)
    particles.add(rng.normal(size=(3000, 3)), rng.normal(size=(3000, 3)), mass=0.002)
    system = ParticleSystem(particles=particles, forces=[noise, Gravity(acceleration=(0, 0, -1))])
    y = system.state().copy()
    fused, _ = RungeKutta4().step(system, 0.7, y, 0.01)
    fused = fused.copy()
    generic, _ = ExplicitRK(RungeKutta4.tableau).step(FunctionSystem(system, y), 0.7, y, 0.01)
    np.testing.assert_allclose(fused, generic, rtol=1e-12, atol=1e-14)


def test_dying_shells_burst_into_sparks_that_inherit_velocity_and_colour():
    from motes.particles.life import Burst

    particles = _particles()
    burst = Burst(count=50, speed=2.0, lifetime=1.0, inherit=1.0, brightness=2.0, seed=3)
    life = Life(burst=burst)
    velocity = np.array([[1.0, 0.0, 3.0], [0.0, -2.0, 0.0]])
    particles.add(np.array([[0.0, 0.0, 5.0], [1.0, 1.0, 1.0]]), velocity, mass=0.1,
                  age=[0.95, 0.2], lifetime=[1.0, 1.0], tint=[[0.5, 0.2, 0.1], [0.1, 0.1, 0.1]],
                  generation=0.0)
    life.apply(particles, StepContext(t=0.1, dt=0.1))  # the first dies, the second lives
    sparks = particles.field("generation") == 1
    assert sparks.sum() == 50 and particles.n == 51
    # Mean spark velocity = parent velocity (isotropic kicks average out), colour × 2.
    np.testing.assert_allclose(particles.velocity[sparks].mean(axis=0), velocity[0], atol=0.6)
    np.testing.assert_allclose(np.linalg.norm(particles.velocity[sparks] - velocity[0], axis=1),
                               2.0, rtol=1e-12)
    np.testing.assert_allclose(particles.field("tint")[sparks], [[1.0, 0.4, 0.2]] * 50)
    np.testing.assert_allclose(particles.position[sparks], [[0.0, 0.0, 5.0]] * 50)
    # Sparks do not burst again when they die; the other shell lives on.
    particles.field("age")[sparks] = 2.0
    life.apply(particles, StepContext(t=0.2, dt=0.1))
    assert particles.n == 1 and particles.field("generation")[0] == 0


def _two_triangles(tmp_path):
    """A unit right triangle and one three times larger, written as OBJ and PLY."""
    obj = tmp_path / "pair.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv 5 0 0\nv 2 2 0\n"
                   "f 1 2 3\nf 4/1 5/2 6/3\n")
    ply = tmp_path / "pair.ply"
    header = (b"ply\nformat binary_little_endian 1.0\nelement vertex 6\nproperty float x\n"
              b"property float y\nproperty float z\nelement face 2\n"
              b"property list uchar int vertex_indices\nend_header\n")
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0], [5, 0, 0], [2, 2, 0]],
                        dtype="<f4")
    faces = b"".join(bytes([3]) + np.array(f, "<i4").tobytes() for f in ([0, 1, 2], [3, 4, 5]))
    ply.write_bytes(header + vertices.tobytes() + faces)
    return obj, ply


def test_obj_and_ply_meshes_load_the_same_triangles(tmp_path):
    from motes.geometry.mesh import load_mesh

    obj, ply = _two_triangles(tmp_path)
    text = tmp_path / "pair_ascii.ply"
    text.write_text("ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 2\n"
                    "property list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n2 0 0\n5 0 0\n2 2 0\n3 0 1 2\n3 3 4 5\n")
    a, b, c = load_mesh(obj), load_mesh(ply), load_mesh(text)
    for other in (b, c):
        np.testing.assert_allclose(a.vertices, other.vertices)
        np.testing.assert_array_equal(a.triangles, other.triangles)
    np.testing.assert_allclose(a.areas(), [0.5, 3.0])


def test_mesh_surface_samples_are_uniform_by_area(tmp_path):
    from motes.geometry.mesh import load_mesh

    mesh = load_mesh(_two_triangles(tmp_path)[0])
    points, normals = mesh.sample(200000, np.random.default_rng(5))
    on_large = points[:, 0] >= 2.0 - 1e-12
    # P(large) = 3 / 3.5; binomial standard error ~ 0.0008.
    assert on_large.mean() == pytest.approx(3.0 / 3.5, abs=0.004)
    # Uniform inside a triangle: the centroid of the samples is the triangle's centroid, and
    # the fraction in the half nearer the right angle (x + y < 1/√2 for the unit one) is 1/2.
    small = points[~on_large]
    np.testing.assert_allclose(small.mean(axis=0), [1 / 3, 1 / 3, 0], atol=0.004)
    assert np.mean(small[:, 0] + small[:, 1] < 1 / np.sqrt(2)) == pytest.approx(0.5, abs=0.01)
    np.testing.assert_allclose(normals, [[0, 0, 1]] * len(normals))


def test_mesh_emitter_ejects_along_the_normals(tmp_path):
    from motes.geometry.mesh import load_mesh

    mesh = load_mesh(_two_triangles(tmp_path)[0])
    particles = _particles()
    emitter = Emitter(rate=1e5, shape="mesh", mesh=mesh, along_normal=True, cone=10,
                      center=(0, 0, 1), speed=1.0, seed=2)
    emitter.emit(particles, 0.0, 0.1)
    velocity = particles.velocity
    assert np.all(velocity[:, 2] >= np.cos(np.radians(10)) - 1e-12)
    np.testing.assert_allclose(particles.position[:, 2] - velocity[:, 2]
                               * particles.field("age"), 1.0, atol=1e-12)


def test_genesis_rings_place_children_on_the_sphere_staggered_by_distance():
    from motes.scene import load_scene
    from motes.scene.particles.emitters import ring_emitters

    rings = load_scene("genesis").scene.rings[0]
    children = ring_emitters(rings)
    assert len(children) == rings.rings * rings.per_ring
    centers = np.array([c.center for c in children])
    np.testing.assert_allclose(np.linalg.norm(centers - rings.center, axis=1), rings.radius,
                               rtol=1e-12)
    # Ejection along the outward normal, and each child starts when the wave arrives:
    # arc length from the pole / wave speed.
    np.testing.assert_allclose(np.array([c.direction for c in children]),
                               centers / rings.radius, atol=1e-12)
    polar = np.arccos(np.clip(centers[:, 2] / rings.radius, -1, 1))
    starts = np.array([c.start for c in children])
    np.testing.assert_allclose(starts, rings.child.start + rings.radius * polar / rings.speed,
                               rtol=1e-9)
    durations = np.array([c.stop - c.start for c in children])
    np.testing.assert_allclose(durations, rings.child.stop - rings.child.start)


def test_particles_die_on_touching_a_collider_when_asked():
    from motes.contact.colliders import Plane

    floor = Plane(point=(0, 0, 0), normal=(0, 0, 1), restitution=0.5)
    emitter = Emitter(rate=5000, center=(0, 0, 1.0), direction=(0, 0, -1), speed=3.0,
                      lifetime=5.0, seed=1)
    system = ParticleSystem(particles=_particles(), forces=[Gravity(acceleration=(0, 0, -9.8))],
                            colliders=[floor], emitters=[emitter],
                            life=Life(kill_on_contact=[floor]))
    lowest = []
    Simulation(system=system, method="symplectic_euler", dt=0.002, fps=50,
               observers=[lambda s: lowest.append(s.system.particles.position[:, 2].min()
                                                  if s.system.particles.n else 1.0)]).run(
        frames=50)
    # Without the rule particles would pile up on the floor (z = 0); with it they vanish.
    assert min(lowest) > 1e-9
    assert system.life is not None and system.life.deaths > 1000


def test_particles_emit_particles_at_their_positions():
    particles = _particles()
    particles.add([[0.0, 0.0, 10.0], [5.0, 0.0, 0.0]], [[0.0, 0.0, 20.0], [0.0, 0.0, 0.0]],
                  generation=[0.0, 2.0], lifetime=10.0)
    trail = Emitter(rate=400.0, shape="particles", center=(0, 0, 0), speed=0.0, inherit=0.5,
                    seed=3)
    born = sum(trail.emit(particles, 0.0, 0.01) for _ in range(100))
    # One source (generation 0) at 400 per second for 1 s; the generation-2 particle is not one.
    assert born == pytest.approx(400, abs=2)
    children = particles.field("generation")[2:]
    assert np.all(children == 2)
    offset = particles.position[2:] - particles.velocity[2:] * particles.field("age")[2:, None]
    np.testing.assert_allclose(offset, [[0.0, 0.0, 10.0]] * born, atol=1e-12)
    np.testing.assert_allclose(particles.velocity[2:], [[0.0, 0.0, 10.0]] * born)


def test_emitters_move_along_their_path_and_particles_inherit_its_velocity():
    particles = _particles()
    emitter = Emitter(rate=1e5, center=(0, 0, 0), path=[(0.0, (0, 0, 0)), (2.0, (4, 0, 0))],
                      speed=0.0, inherit=1.0, seed=1)
    center, velocity = emitter.place(1.0)
    np.testing.assert_allclose(center, [2.0, 0.0, 0.0])
    np.testing.assert_allclose(velocity, [2.0, 0.0, 0.0])
    emitter.emit(particles, 0.99, 0.01)
    np.testing.assert_allclose(particles.velocity, [[2.0, 0.0, 0.0]] * particles.n)
    birth = particles.position - particles.velocity * particles.field("age")[:, None]
    np.testing.assert_allclose(birth, [[2.0, 0.0, 0.0]] * particles.n, atol=1e-12)
    held, still = emitter.place(5.0)
    np.testing.assert_allclose(held, [4.0, 0.0, 0.0])
    np.testing.assert_allclose(still, 0.0)
    with pytest.raises(ValueError, match="keyframes"):
        Emitter(rate=1.0, center=(0, 0, 0), path=[(1.0, (0, 0, 0)), (0.5, (1, 0, 0))])
