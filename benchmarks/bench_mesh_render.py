"""Render a water surface of ~10⁶ triangles at 1920×1080: motes against matplotlib.

The surface is a closed slab of water whose top is a wavy height field (a 500 × 500 grid:
498,002 triangles on top, as many below, 999,996 in all), in a tank with a tiled floor. motes draws
it as water (Fresnel sky, refraction, absorption by thickness) in its depth buffer; the
anchor is what a Python user without motes reaches for, matplotlib's ``plot_trisurf``
(Agg, one flat-lit colour, no transparency) of the same triangles on a canvas of the same
size. Usage::

    python benchmarks/bench_mesh_render.py [--grid 500] [--repeats 3] [--anchor-repeats 1]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np
from numpy.typing import NDArray

from motes.render.camera import frame_bounds
from motes.render.frames import FrameStyle, render_frame
from motes.render.meshes import MeshLayer, WaterLook
from motes.render.tank import tank_layer

WIDTH, HEIGHT = 1920, 1080
BOUNDS = np.array([[0.0, 0.0, 0.0], [2.0, 1.0, 1.0]])


def slab(grid: int) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """A closed slab over the tank's floor: a wavy top, flat bottom, four sides."""
    u = np.linspace(0.01, 1.99, grid)
    v = np.linspace(0.01, 0.99, grid)
    x, y = np.meshgrid(u, v, indexing="ij")
    top = 0.35 + 0.03 * np.sin(9 * x) * np.cos(7 * y) + 0.01 * np.sin(31 * x + 17 * y)
    vertices = np.concatenate([np.stack([x, y, top], -1).reshape(-1, 3),
                               np.stack([x, y, np.full_like(x, 0.01)], -1).reshape(-1, 3)])
    i, j = np.meshgrid(np.arange(grid - 1), np.arange(grid - 1), indexing="ij")
    a = (i * grid + j).ravel()
    quads = [np.column_stack([a, a + grid, a + grid + 1, a + 1])]  # top, counter-clockwise
    quads.append(quads[0][:, ::-1] + grid * grid)  # bottom, facing down
    # The border of the grid, counter-clockwise seen from above, joined down to the bottom.
    n = grid - 1
    ring = np.concatenate([np.arange(n) * grid, n * grid + np.arange(n),
                           (grid - 1 - np.arange(n)) * grid + n, n - np.arange(n)])
    after = np.roll(ring, -1)
    bottom = grid * grid
    quads.append(np.column_stack([ring, ring + bottom, after + bottom, after]))
    triangles = np.concatenate([np.concatenate([q[:, [0, 1, 2]], q[:, [0, 2, 3]]])
                                for q in quads])
    return vertices, triangles.astype(np.int64)


def run_matplotlib(vertices: NDArray[np.float64], triangles: NDArray[np.int64]) -> float:
    import matplotlib as mpl

    mpl.use("Agg")
    import matplotlib.pyplot as plt

    start = time.perf_counter()
    fig = plt.figure(figsize=(WIDTH / 100, HEIGHT / 100), dpi=100)
    ax = fig.add_axes((0, 0, 1, 1), projection="3d")
    ax.plot_trisurf(vertices[:, 0], vertices[:, 1], vertices[:, 2], triangles=triangles,
                    color=(0.2, 0.45, 0.6), linewidth=0, antialiased=False, shade=True)
    ax.view_init(elev=22, azim=-60)
    ax.set_axis_off()
    fig.canvas.draw()
    np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
    plt.close(fig)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--anchor-repeats", type=int, default=1)
    args = parser.parse_args()
    vertices, triangles = slab(args.grid)
    camera = frame_bounds(BOUNDS, 3, WIDTH, HEIGHT)
    layers = [tank_layer(BOUNDS, camera.position),
              MeshLayer(vertices, triangles, material="water")]
    none = (np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0))
    look = WaterLook.for_size(2.0)
    render_frame(*none, camera, FrameStyle(), meshes=layers, water=look)  # compile
    motes = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        render_frame(*none, camera, FrameStyle(), meshes=layers, water=look)
        motes.append(time.perf_counter() - start)
    anchor = [run_matplotlib(vertices, triangles) for _ in range(args.anchor_repeats)]
    print(f"{len(triangles):,} water triangles at {WIDTH}x{HEIGHT}, {os.cpu_count()} cores")
    print(f"{'renderer':<28}{'median s/frame':>16}")
    print(f"{'motes (water, tank)':<28}{statistics.median(motes):>16.3f}")
    print(f"{'matplotlib plot_trisurf':<28}{statistics.median(anchor):>16.3f}"
          f"   ({statistics.median(anchor) / statistics.median(motes):.1f}x motes' time)")


if __name__ == "__main__":
    main()
