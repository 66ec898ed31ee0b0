"""Fluid blocks shaped by closed meshes: the lattice cells inside, like a box block's."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from motes.scene.build import build_scene
from motes.scene.load import SceneError, load_scene

SCENE = """model = "fluid"
dim = 3
[fluid]
spacing = 0.01
[container]
lower = [-0.2, -0.2, 0.0]
upper = [0.2, 0.2, 0.3]
[[blocks]]
{block}
"""


def _cube(path: Path, lower: list[float], upper: list[float]) -> Path:
    (x0, y0, z0), (x1, y1, z1) = lower, upper
    corners = [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]
    faces = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
    lines = [f"v {x} {y} {z}" for x, y, z in corners] + [f"f {a} {b} {c} {d}"
                                                         for a, b, c, d in faces]
    path.write_text("\n".join(lines) + "\n")
    return path


def _particles(tmp_path: Path, block: str) -> np.ndarray:
    scene_file = tmp_path / "scene.toml"
    scene_file.write_text(SCENE.format(block=block))
    built = build_scene(load_scene(str(scene_file)).scene)
    return built.world.primary.system.particles.position


def test_a_box_shaped_mesh_gives_the_box_blocks_particles(tmp_path):
    _cube(tmp_path / "cube.obj", [-0.05, -0.04, 0.0], [0.05, 0.04, 0.06])
    from_mesh = _particles(tmp_path, 'mesh = "cube.obj"')  # relative to the scene file
    from_box = _particles(tmp_path, "lower = [-0.05, -0.04, 0.0]\nupper = [0.05, 0.04, 0.06]")
    assert len(from_box) == 10 * 8 * 6
    order = np.lexsort(from_mesh.T), np.lexsort(from_box.T)
    np.testing.assert_allclose(from_mesh[order[0]], from_box[order[1]], atol=1e-12)


def test_a_torus_of_water_holds_the_torus_volume(tmp_path):
    # The built-in torus (R = 0.1 m, r = 0.045 m), lifted 0.1 m: its lattice cells are
    # its volume 2π²Rr² to within the cells cut by its surface.
    mesh = Path(__file__).parents[2] / "src/motes/scene/builtin/meshes/torus.obj"
    position = _particles(tmp_path, f'mesh = "{mesh}"\noffset = [0.0, 0.0, 0.1]')
    volume = 2 * math.pi**2 * 0.1 * 0.045**2
    assert len(position) * 0.01**3 == pytest.approx(volume, rel=0.03)
    radial = np.hypot(position[:, 0], position[:, 1])
    assert np.all(np.hypot(radial - 0.1, position[:, 2] - 0.1) < 0.045 + 1e-9)


def test_a_block_needs_a_box_or_a_mesh(tmp_path):
    scene_file = tmp_path / "scene.toml"
    scene_file.write_text(SCENE.format(block="lower = [0.0, 0.0, 0.0]"))
    with pytest.raises(SceneError, match=r"blocks\[0\]: give either lower and upper"):
        load_scene(str(scene_file))
