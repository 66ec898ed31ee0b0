"""What building a scene gives: a world and what the runner and renderer need."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from itertools import product

import numpy as np
from numpy.typing import NDArray

from motes.world import World

__all__ = ["BuiltScene", "box_edges"]


@dataclass
class BuiltScene:
    """A scene ready to run.

    Attributes
    ----------
    world : World
    bounds : ndarray, shape (2, 3)
        Lower and upper corner of the region worth framing (z = 0 for 2-D scenes).
    spheres : ndarray, shape (k, 4)
        Solid sphere colliders (centre, radius) for the renderer.
    segments : ndarray, shape (m, 2, 3)
        Edges of box colliders for the renderer.
    frames : int
        Frames the scene asks for.
    checkpoint_every : int
        Frames between checkpoints.
    observables : callable, optional
        ``observables(world) -> row`` for diagnostics.csv; the default
        (:meth:`World.diagnostics`) has frame, time, step, particles and the energies.
    conserved : str, optional
        A column of that row the model conserves (an NVE run's ``etotal``): a run whose
        value runs away from its start is stopped as blown up.
    """

    world: World
    bounds: NDArray[np.float64]
    spheres: NDArray[np.float64]
    segments: NDArray[np.float64]
    frames: int
    checkpoint_every: int
    observables: Callable[[World], dict[str, float | int]] | None = None
    conserved: str | None = None


def box_edges(bounds: NDArray[np.float64]) -> NDArray[np.float64]:
    """The 12 (or 4, when flat) edges of an axis-aligned box, shape (m, 2, 3)."""
    corners = np.array(list(product(*zip(bounds[0], bounds[1], strict=True))))
    corners = np.unique(corners, axis=0)
    edges = [[a, b] for i, a in enumerate(corners) for b in corners[i + 1:]
             if np.count_nonzero(a != b) == 1]
    return np.array(edges, dtype=np.float64).reshape(-1, 2, 3)
