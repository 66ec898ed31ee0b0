"""Render 10⁶ particles at 1920×1080: motes' three blend modes against a matplotlib scatter.

The anchor is what a user without motes reaches for: ``matplotlib`` ``scatter`` of the
projected points onto an Agg canvas of the same size. Usage::

    python benchmarks/bench_render.py [--particles 1000000] [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from motes.render.camera import frame_bounds
from motes.render.frames import FrameStyle, render_frame

WIDTH, HEIGHT = 1920, 1080


def scene(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    return rng.uniform(0, 1, (n, 3)), rng.uniform(0.2, 1.0, (n, 3)), np.full(n, 0.003)


def run_matplotlib(position: np.ndarray, colors: np.ndarray) -> float:
    import matplotlib as mpl

    mpl.use("Agg")
    import matplotlib.pyplot as plt

    start = time.perf_counter()
    fig = plt.figure(figsize=(WIDTH / 100, HEIGHT / 100), dpi=100)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.scatter(position[:, 0], position[:, 2], s=1.0, c=colors, edgecolors="none")
    ax.set_axis_off()
    fig.canvas.draw()
    np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
    plt.close(fig)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--particles", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    position, colors, radius = scene(args.particles)
    camera = frame_bounds(np.array([[0, 0, 0], [1, 1, 1.0]]), 3, WIDTH, HEIGHT)
    times: dict[str, list[float]] = {}
    for mode in ("shaded", "additive", "alpha"):
        style = FrameStyle(mode=mode, intensity=0.1)
        render_frame(position[:1000], colors[:1000], radius[:1000], camera, style)  # compile
    for _ in range(args.repeats):
        for mode in ("shaded", "additive", "alpha"):
            style = FrameStyle(mode=mode, intensity=0.1)
            start = time.perf_counter()
            render_frame(position, colors, radius, camera, style)
            times.setdefault(f"motes {mode}", []).append(time.perf_counter() - start)
        times.setdefault("matplotlib scatter", []).append(run_matplotlib(position, colors))
    print(f"{args.particles} particles at {WIDTH}x{HEIGHT}, median of {args.repeats}, "
          f"{os.cpu_count()} cores")
    anchor = statistics.median(times["matplotlib scatter"])
    print(f"{'renderer':<22}{'median s/frame':>16}{'vs matplotlib':>16}")
    for name, values in times.items():
        median = statistics.median(values)
        print(f"{name:<22}{median:>16.3f}{anchor / median:>15.1f}x")


if __name__ == "__main__":
    main()
