"""Spring networks from geometry: grids, meshes, chains; a mesh cloth scene."""

from __future__ import annotations

import numpy as np

from motes.cloth import chain_pairs, cloth_grid, mesh_springs
from motes.scene.build import build_scene
from motes.scene.load import parse_scene


def test_grid_springs_count_and_lengths():
    grid = cloth_grid((4, 3), 0.1, np.zeros(3))
    assert len(grid.structural) == 3 * 3 + 4 * 2
    assert len(grid.shear) == 2 * 3 * 2
    assert len(grid.bend) == 2 * 3 + 4 * 1

    def lengths(pairs):
        return np.linalg.norm(grid.position[pairs[:, 0]] - grid.position[pairs[:, 1]], axis=1)

    np.testing.assert_allclose(lengths(grid.structural), 0.1)
    np.testing.assert_allclose(lengths(grid.shear), 0.1 * np.sqrt(2))
    np.testing.assert_allclose(lengths(grid.bend), 0.2)
    assert grid.index(-1, -1) == 11


def test_mesh_springs_are_edges_and_bends_across_shared_edges():
    # A 3 × 3 vertex grid split into 8 triangles.
    triangles = []
    for i in range(2):
        for j in range(2):
            a, b, c, d = 3 * i + j, 3 * i + j + 1, 3 * (i + 1) + j, 3 * (i + 1) + j + 1
            triangles += [[a, b, d], [a, d, c]]
    edges, bends = mesh_springs(np.array(triangles))
    assert len(edges) == 12 + 4  # grid edges and one diagonal per cell
    assert len({tuple(e) for e in edges.tolist()}) == len(edges)
    interior = 16 - 8  # edges shared by two triangles
    assert len(bends) == interior
    assert chain_pairs(4).tolist() == [[0, 1], [1, 2], [2, 3]]


def test_mesh_cloth_scene_pins_and_falls(tmp_path):
    path = tmp_path / "sheet.obj"
    lines = [f"v {x} {y} 1.0" for x in (0.0, 0.1, 0.2) for y in (0.0, 0.1, 0.2)]
    lines += ["f 1 2 5", "f 1 5 4", "f 2 3 6", "f 2 6 5", "f 4 5 8", "f 4 8 7", "f 5 6 9",
              "f 5 9 8"]
    path.write_text("\n".join(lines) + "\n")
    text = f"""
dim = 3
[simulation]
method = "backward_euler"
dt = 0.01
frames = 5
[[particles]]
kind = "mesh_cloth"
mesh = "{path}"
mass = 0.001
stiffness = 1000.0
pins = [0, 6]
[[forces]]
type = "gravity"
acceleration = [0.0, 0.0, -9.81]
"""
    built = build_scene(parse_scene(text, "sheet.toml").scene)
    start = built.world.primary.system.particles.position.copy()
    built.world.run(frames=built.frames)
    position = built.world.primary.system.particles.position
    np.testing.assert_array_equal(position[[0, 6]], start[[0, 6]])
    assert position[8, 2] < 1.0
