"""Quick frames with matplotlib: particles as dots, springs as lines, into a GIF."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from motes.simulation import Simulation

__all__ = ["FrameRecorder", "write_gif"]


class FrameRecorder:
    """Observer that keeps a copy of the particle positions at every frame."""

    def __init__(self) -> None:
        self.positions: list[NDArray[np.float64]] = []
        self.times: list[float] = []

    def __call__(self, simulation: Simulation) -> None:
        self.positions.append(simulation.system.particles.position.copy())
        self.times.append(simulation.t)


def write_gif(
    path: Path,
    positions: list[NDArray[np.float64]],
    *,
    bounds: tuple[float, float, float, float],
    colors: NDArray[np.float64],
    pairs: NDArray[np.int64] | None = None,
    fps: float = 30.0,
    width: int = 640,
) -> None:
    """Render 2-D frames to an animated GIF, atomically.

    Parameters
    ----------
    path : Path
        Output ``.gif``.
    positions : list of ndarray, each (n, 2)
    bounds : (xmin, xmax, ymin, ymax)
        Drawn as the box outline.
    colors : ndarray, shape (n, 3)
        RGB in [0, 1].
    pairs : ndarray, shape (m, 2), optional
        Springs to draw.
    """
    import imageio.v3 as iio
    import matplotlib as mpl

    mpl.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    xmin, xmax, ymin, ymax = bounds
    aspect = (ymax - ymin) / (xmax - xmin)
    dpi = 100
    fig = plt.figure(figsize=(width / dpi, width * aspect / dpi), dpi=dpi, facecolor="#101418")
    ax = fig.add_axes((0, 0, 1, 1))
    images = []
    try:
        for frame in positions:
            ax.clear()
            ax.set_facecolor("#101418")
            ax.set_xlim(xmin - 0.02, xmax + 0.02)
            ax.set_ylim(ymin - 0.02, ymax + 0.02)
            ax.set_axis_off()
            ax.plot([xmin, xmax, xmax, xmin, xmin], [ymin, ymin, ymax, ymax, ymin],
                    color="#8899aa", lw=1.5)
            if pairs is not None and len(pairs):
                segments = np.stack([frame[pairs[:, 0]], frame[pairs[:, 1]]], axis=1)
                ax.add_collection(LineCollection(list(segments), colors=colors[pairs[:, 0]] * 0.7,
                                                 linewidths=0.8))
            ax.scatter(frame[:, 0], frame[:, 1], s=9, c=colors, edgecolors="none")
            fig.canvas.draw()
            rgba = np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
            images.append(rgba[..., :3].copy())
    finally:
        plt.close(fig)
    path = Path(path)
    partial = path.with_name(f".{path.name}.partial")
    iio.imwrite(partial, np.stack(images), extension=".gif", duration=1000.0 / fps, loop=0)
    os.replace(partial, path)
