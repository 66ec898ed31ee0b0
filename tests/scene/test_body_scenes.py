"""``[[bodies]]`` in fluid scenes: what a run writes per body, resuming, fluid cut away
from bodies at the start, every shape builds, bad bodies are refused with their key, and a
body lands on a sphere obstacle."""

from __future__ import annotations

import csv
from pathlib import Path

import h5py
import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.rigid import RigidBodies
from motes.scene.build import build_scene
from motes.scene.load import load_scene

FAST = ("simulation.fps=200", "simulation.frames=3")
TORUS = Path(__file__).parents[2] / "src/motes/scene/builtin/meshes/torus.obj"


def test_float_2d_writes_each_bodys_pose_velocity_samples_and_columns(tmp_path):
    run_scene(load_scene("float-2d", FAST), tmp_path)
    with h5py.File(tmp_path / "frames/000003.h5") as file:
        slab = file["frame/models/slab"]
        pose, velocity = slab["pose"][()], slab["velocity"][()]
        samples = slab["position"][()]
    assert pose.shape == (3,) and velocity.shape == (3,)
    assert pose[1] < 0.555 and velocity[1] < 0  # falling onto the water
    assert samples.shape[1] == 2 and len(samples) > 20
    # Its samples are the outer cells of its lattice: their centres half a spacing in.
    np.testing.assert_allclose(np.abs(samples - pose[:2]).max(axis=0), [0.095, 0.045],
                               atol=1e-6)
    with open(tmp_path / "diagnostics.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert float(rows[0]["slab_mass"]) == pytest.approx(0.2 * 0.1 * 500, rel=1e-12)
    assert float(rows[0]["slab_height"]) == pytest.approx(0.555, rel=1e-12)


def test_a_resumed_float_2d_continues_bit_for_bit(resumes_bit_for_bit):
    resumes_bit_for_bit("float-2d", FAST[:1])


def test_fluid_overlapping_a_body_is_cut_away_at_the_start():
    built = build_scene(load_scene("float-2d", ("bodies[0].position=[0.5, 0.4]",)).scene)
    position = built.world.primary.particles.position
    # The slab's faces lie on the fluid's lattice lines: the fluid starts half a spacing
    # off them (a spacing from the slab's outer samples), as against the tank's walls.
    inside = np.all(np.abs(position - [0.5, 0.4]) < [0.1 + 0.005 - 1e-9, 0.05 + 0.005 - 1e-9],
                    axis=1)
    assert not inside.any()
    assert len(position) == 100 * 50 - 20 * 10  # exactly the slab's cells were cut


def _scene_3d(tmp_path: Path) -> Path:
    path = tmp_path / "shapes.toml"
    path.write_text(f"""
model = "fluid"
dim = 3
[fluid]
spacing = 0.02
[container]
lower = [0.0, 0.0, 0.0]
upper = [0.6, 0.4, 0.5]
[[blocks]]
lower = [0.0, 0.0, 0.0]
upper = [0.6, 0.4, 0.12]
[[bodies]]
name = "crate"
shape = "box"
size = [0.1, 0.08, 0.06]
density = 600
position = [0.1, 0.2, 0.2]
orientation = [0, 0, 30]
[[bodies]]
name = "ball"
shape = "sphere"
radius = 0.05
mass = 0.2
position = [0.25, 0.2, 0.2]
[[bodies]]
name = "can"
shape = "cylinder"
radius = 0.04
height = 0.1
density = 400
position = [0.4, 0.2, 0.2]
orientation = [0.9238795, 0.3826834, 0, 0]
[[bodies]]
name = "ring"
shape = "mesh"
mesh = "{TORUS}"
scale = 0.5
density = 900
position = [0.52, 0.2, 0.25]
[[bodies]]
name = "post"
shape = "box"
size = [0.04, 0.04, 0.3]
density = 1000
position = [0.3, 0.05, 0.15]
dynamic = false
[simulation]
fps = 200
frames = 2
""")
    return path


def test_every_shape_builds_in_3d_and_steps(tmp_path):
    built = build_scene(load_scene(str(_scene_3d(tmp_path))).scene)
    bodies = built.world.models["bodies"]
    assert isinstance(bodies, RigidBodies)
    assert bodies.names == ["crate", "ball", "can", "ring", "post"]
    np.testing.assert_allclose(bodies.mass_of[:3], [0.1 * 0.08 * 0.06 * 600, 0.2,
                                                    np.pi * 0.04**2 * 0.1 * 400], rtol=1e-12)
    # Euler [0, 0, 30]: a 30° turn about z.
    np.testing.assert_allclose(bodies.orientation[0], [np.cos(np.pi / 12), 0, 0,
                                                       np.sin(np.pi / 12)], atol=1e-12)
    built.world.run(frames=2)
    assert np.all(bodies.velocity[:4, 2] < 0)  # the free ones fall
    np.testing.assert_array_equal(bodies.position[4], [0.3, 0.05, 0.15])  # the post stays


@pytest.mark.parametrize(("override", "message"), [
    ("bodies[0].size=[0.2]", "bodies\\[0\\]: size must have 2 components"),
    ("bodies[0].radius=0.1", "a box body takes no radius"),
    ("bodies[0].shape=\"sphere\"", "a sphere body needs radius"),
    ("bodies[0].mass=3.0", "density or its mass, one of them"),
    ("bodies[0].motion=[[0.0, [0.0, 0.0]], [1.0, [0.0, 0.1]]]", "set dynamic = false"),
    ("bodies[0].name=\"porous\"", "taken by a model"),
    ("bodies[0].name=\"a b\"", "String should match pattern"),
    ("bodies[0].orientation=[1.0, 0.0, 0.0]", "orientation must be an angle in 2-D"),
])
def test_bad_bodies_say_what_is_wrong(override, message):
    with pytest.raises(ValueError, match=message):
        load_scene("float-2d", (override,))


def test_a_body_lands_on_a_sphere_obstacle_and_stays_on_it():
    """A ``[[spheres]]`` obstacle is a fixed body, so a dynamic disc dropped on it lands on
    it, not through it: let go 0.12 m above its top, the disc's centre goes no lower than
    the sum of the radii (1e-4 m allowed; measured exactly there, the speculative contact
    closing the gap) and is at rest after 2 s (the pool is far below)."""
    built = build_scene(load_scene("float-2d", (
        "fluid.spacing=0.02", "blocks[0].upper=[1.0, 0.2]",
        "spheres=[{center = [0.5, 0.65], radius = 0.05}]",
        "bodies=[{name = 'disc', shape = 'sphere', radius = 0.03, density = 500, "
        "position = [0.5, 0.85]}]")).scene)
    bodies = next(m for m in built.world.models.values() if isinstance(m, RigidBodies))
    disc = bodies.names.index("disc")
    lowest = np.inf
    for _ in range(60):  # 2 s at float-2d's 30 frames a second
        built.world.advance_frame()
        lowest = min(lowest, float(bodies.position[disc, 1]))
    assert lowest >= 0.65 + 0.05 + 0.03 - 1e-4, lowest
    assert abs(bodies.velocity[disc, 1]) < 0.01


def test_a_moving_mesh_is_a_body_carried_on_its_keys():
    """A ``[[meshes]]`` entry with ``motion`` is a body that is not dynamic, ``mesh_0``: its
    centre goes where its keys put it, its samples with it, at the keys' velocity."""
    mesh = (f"meshes=[{{path = '{TORUS}', scale = 2.0, offset = [1.0, 0.0, 1.5], "
            "motion = [[0.0, [0.0, 0.0, 0.0]], [0.1, [0.0, 0.0, -0.2]]]}]")
    built = build_scene(load_scene("dam-break-3d", ("fluid.spacing=0.1", mesh)).scene)
    bodies = next(m for m in built.world.models.values() if isinstance(m, RigidBodies))
    k = bodies.names.index("mesh_0")
    start = bodies.position[k].copy()
    built.world.advance_frame()  # 1/30 s
    t = built.world.t
    np.testing.assert_allclose(bodies.position[k] - start, [0.0, 0.0, -2.0 * t], atol=1e-12)
    np.testing.assert_allclose(bodies.velocity[k], [0.0, 0.0, -2.0], atol=1e-12)
    assert not bodies.bodies[k].dynamic
