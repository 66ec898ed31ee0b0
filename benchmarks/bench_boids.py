"""Boids in 3-D: steps per second from 10³ to 10⁶ boids, against a NumPy + cKDTree anchor.

A periodic cube holds the boids at ``--density`` per m³ (with r = 1 m each boid starts with
about ``4/3 π ρ`` flockmates in range); Reynolds' three rules with a 270° field of view, speed
limits and symplectic Euler at dt = 0.02 s. After ``--warm`` steps (compilation, first lists)
``--steps`` steps are timed; the median is reported. The anchor evaluates the same three rules
with ``scipy.spatial.cKDTree.query_pairs`` and NumPy scatter-adds (how one would write boids
without motes), timed on the same positions. Writes a scaling plot with ``--plot``.

Usage: ``python benchmarks/bench_boids.py [--sizes 1000 10000 100000 1000000] [--plot F]``
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from motes.boids import Flock
from motes.neighbors.grid import Domain, NeighborSearch
from motes.particles.projections import SpatialSort, SpeedLimit
from motes.particles.system import ParticleSystem
from motes.state import Particles
from motes.world.simulation import Simulation

RADIUS, MAX_SPEED, MAX_ACCEL, DT = 1.0, 2.0, 4.0, 0.02


def make_system(n: int, density: float, seed: int = 0) -> ParticleSystem:
    side = (n / density) ** (1 / 3)
    rng = np.random.default_rng(seed)
    particles = Particles(3, capacity=n)
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    particles.add(rng.uniform(0.0, side, (n, 3)), 1.0 * direction, 1.0)
    flock = Flock(radius=RADIUS, field_of_view=270.0, max_speed=MAX_SPEED, max_accel=MAX_ACCEL,
                  separation=0.6, alignment=0.4, cohesion=0.3, arbitration="sum")
    domain = Domain(lower=[0.0] * 3, upper=[side] * 3, periodic=[True] * 3)
    return ParticleSystem(particles=particles, forces=[flock],
                          neighbors=NeighborSearch(domain=domain, skin=0.15),
                          projections=[SpatialSort(every=20, cell=RADIUS),
                                       SpeedLimit(minimum=0.5, maximum=MAX_SPEED)])


def anchor_accelerations(position: NDArray[np.float64], velocity: NDArray[np.float64],
                         side: float) -> NDArray[np.float64]:
    """The same rules (weighted sum, no obstacles) with cKDTree pairs and NumPy."""
    n = position.shape[0]
    pairs = cKDTree(position, boxsize=side).query_pairs(RADIUS, output_type="ndarray")
    i = np.concatenate([pairs[:, 0], pairs[:, 1]])
    j = np.concatenate([pairs[:, 1], pairs[:, 0]])
    d = position[j] - position[i]
    d -= side * np.round(d / side)
    r = np.linalg.norm(d, axis=1)
    speed = np.linalg.norm(velocity, axis=1)
    heading = velocity / np.maximum(speed, 1e-12)[:, None]
    seen = np.einsum("ij,ij->i", d, heading[i]) >= np.cos(np.radians(135.0)) * r
    i, j, d, r = i[seen], j[seen], d[seen], r[seen]
    close = r < 0.5 * RADIUS
    push = np.zeros((n, 3))
    np.add.at(push, i[close], -((0.25 / r[close] ** 2 - 1.0) / r[close])[:, None] * d[close])
    count = np.bincount(i, minlength=n).astype(float)
    mean_v = np.zeros((n, 3))
    np.add.at(mean_v, i, velocity[j])
    offset = np.zeros((n, 3))
    np.add.at(offset, i, d)
    has = count > 0
    mean_v[has] = mean_v[has] / count[has, None] - velocity[has]
    offset[has] /= count[has, None] * RADIUS

    def clip(a: NDArray[np.float64]) -> NDArray[np.float64]:
        norm = np.linalg.norm(a, axis=1, keepdims=True)
        return np.asarray(a * np.minimum(1.0, 1.0 / np.maximum(norm, 1e-300)))

    total = MAX_ACCEL * (0.6 * clip(push) + 0.4 * clip(mean_v / MAX_SPEED) * has[:, None]
                         + 0.3 * clip(offset) * has[:, None])
    return clip(total / MAX_ACCEL) * MAX_ACCEL


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10_000, 100_000,
                                                                 1_000_000])
    parser.add_argument("--density", type=float, default=2.0)
    parser.add_argument("--warm", type=int, default=5)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--anchor-max", type=int, default=100_000)
    parser.add_argument("--plot", default=None)
    args = parser.parse_args()
    rows = []
    print(f"{'boids':>9} {'motes ms/step':>14} {'steps/s':>8} {'anchor ms':>10} {'ratio':>6} "
          f"{'flockmates':>10}")
    for n in args.sizes:
        system = make_system(n, args.density)
        simulation = Simulation(system=system, method="symplectic_euler", dt=DT, fps=1 / DT)
        for _ in range(args.warm):
            simulation.advance_frame()
        steps = args.steps if n <= 100_000 else max(3, args.steps // 4)
        times = []
        for _ in range(steps):
            start = time.perf_counter()
            simulation.advance_frame()
            times.append(time.perf_counter() - start)
        motes_step = statistics.median(times)
        lists = system.neighbors._lists if system.neighbors is not None else None
        mates = len(lists.indices) / n if lists is not None else float("nan")
        anchor = float("nan")
        if n <= args.anchor_max:
            side = (n / args.density) ** (1 / 3)
            anchor_times = []
            for _ in range(3):
                start = time.perf_counter()
                anchor_accelerations(system.particles.position, system.particles.velocity, side)
                anchor_times.append(time.perf_counter() - start)
            anchor = statistics.median(anchor_times)
        rows.append((n, motes_step, anchor))
        print(f"{n:>9} {motes_step * 1e3:>14.2f} {1 / motes_step:>8.1f} {anchor * 1e3:>10.1f} "
              f"{anchor / motes_step:>6.1f} {mates:>10.1f}")
    if args.plot:
        import matplotlib as mpl

        mpl.use("Agg")
        import matplotlib.pyplot as plt

        sizes = np.array([r[0] for r in rows], dtype=float)
        per_boid = np.array([r[1] for r in rows]) / sizes * 1e9
        fig, ax = plt.subplots(figsize=(5, 3.2), dpi=120)
        ax.loglog(sizes, per_boid, "o-", label="motes")
        anchor_rows = [(r[0], r[2]) for r in rows if np.isfinite(r[2])]
        if anchor_rows:
            ax.loglog([a for a, _ in anchor_rows], [b / a * 1e9 for a, b in anchor_rows], "s--",
                      label="NumPy + cKDTree (rules only)")
        ax.set_xlabel("boids")
        ax.set_ylabel("ns per boid per step")
        ax.set_title("Boids, 3-D, 2 cores: cost per boid (flat = O(N))")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot)


if __name__ == "__main__":
    main()
