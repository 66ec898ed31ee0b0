"""motes against an earlier motes: the loops of bench_particles, bench_lj, bench_sph and
bench_boids timed for two source trees side by side, in alternating fresh processes on
the same cores, as ratios (new / old). For refactorings that must not slow anything down.

    git worktree add /tmp/motes-before <commit>
    python benchmarks/compare_revisions.py /tmp/motes-before/src src [--repeats 5]

Each case runs its Numba kernels once (compiling into the tree's own cache) before the
timed part; the figures are the medians over fresh processes (and the median of the ratios
of runs taken one after the other) of the timed loop alone (the
short loops: the fastest of a few in each process, as they are noisy on shared cores).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

COMMON = """
import sys, time
import numpy as np
from motes.scene.build import build_scene
from motes.scene.load import load_scene
def world_of(built):  # before the world of models the field was called simulation
    return getattr(built, "world", None) or built.simulation
"""

CASES = {
    "particles 10^6 rk4 x 10 (min of 5)": """
import motes
rng = np.random.default_rng(0)
n = 1_000_000
particles = motes.Particles(3, capacity=n)
particles.add(rng.uniform(0, 1, (n, 3)), rng.normal(0, 1, (n, 3)), mass=0.1)
system = motes.ParticleSystem(particles=particles,
    forces=[motes.Gravity(acceleration=(0, 0, -9.81)), motes.LinearDrag(coefficient=0.05)],
    colliders=[motes.Plane(point=(0, 0, 0), normal=(0, 0, 1), restitution=0.5)])
sim = motes.Simulation(system=system, method="rk4", dt=1e-3, fps=1.0 / (10e-3))
sim.run(frames=1)
times = []
for _ in range(5):
    start = time.perf_counter()
    sim.run(frames=1)
    times.append(time.perf_counter() - start)
print("LOOP", min(times))
""",
    "lj-melt 32000 x 100 steps": """
built = build_scene(load_scene("lj-melt", ("steps=6", "thermo_every=2", "lattice.cells=4")).scene)
world_of(built).run(frames=built.frames)
built = build_scene(load_scene("lj-melt").scene)
world = world_of(built)
start = time.perf_counter()
world.run(frames=built.frames)
print("LOOP", time.perf_counter() - start)
""",
    "dam-break-3d dfsph 0.5 s": """
warm = build_scene(load_scene("dam-break-2d",
                              ("fluid.spacing=0.0292", "simulation.frames=1")).scene)
world_of(warm).advance_frame()
built = build_scene(load_scene("dam-break-3d").scene)
world = world_of(built)
start = time.perf_counter()
world.run(frames=round(0.5 * world.fps))
print("LOOP", time.perf_counter() - start)
""",
    "dunk (coupled) 0.1 s": """
warm = build_scene(load_scene("dunk", ("simulation.frames=1", "simulation.fps=1000")).scene)
world_of(warm).advance_frame()
built = build_scene(load_scene("dunk").scene)
world = world_of(built)
start = time.perf_counter()
world.run(frames=round(0.1 * world.fps))
print("LOOP", time.perf_counter() - start)
""",
    "boids 10^5 x 20 steps (min of 3)": """
import motes
from motes.boids import Flock
from motes.neighbors.grid import Domain, NeighborSearch
try:
    from motes.particles.projections import SpatialSort, SpeedLimit
except ImportError:  # before the packages of the world redesign
    from motes.projections import SpatialSort, SpeedLimit
n, side = 100_000, (100_000 / 2.0) ** (1 / 3)
rng = np.random.default_rng(0)
particles = motes.Particles(3, capacity=n)
direction = rng.normal(size=(n, 3))
direction /= np.linalg.norm(direction, axis=1, keepdims=True)
particles.add(rng.uniform(0.0, side, (n, 3)), direction, 1.0)
flock = Flock(radius=1.0, field_of_view=270.0, max_speed=2.0, max_accel=4.0,
              separation=0.6, alignment=0.4, cohesion=0.3, arbitration="sum")
domain = Domain(lower=[0.0] * 3, upper=[side] * 3, periodic=[True] * 3)
system = motes.ParticleSystem(particles=particles, forces=[flock],
    neighbors=NeighborSearch(domain=domain, skin=0.15),
    projections=[SpatialSort(every=20, cell=1.0), SpeedLimit(minimum=0.5, maximum=2.0)])
sim = motes.Simulation(system=system, method="symplectic_euler", dt=0.02, fps=50.0)
sim.run(frames=5)
times = []
for _ in range(3):
    start = time.perf_counter()
    sim.run(frames=20)
    times.append(time.perf_counter() - start)
print("LOOP", min(times))
""",
}


def _time(source: str, case: str, threads: int) -> float:
    env = dict(os.environ, PYTHONPATH=str(Path(source).resolve()),
               NUMBA_NUM_THREADS=str(threads), OMP_NUM_THREADS=str(threads))
    result = subprocess.run([sys.executable, "-c", COMMON + CASES[case]], env=env,
                            capture_output=True, text=True, check=True)
    return float(result.stdout.split("LOOP")[-1].split()[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--cases", nargs="*", default=list(CASES))
    args = parser.parse_args()
    print(f"{'case':<36} {'old s':>8} {'new s':>8} {'new/old':>8} {'pairs':>8}")
    for case in args.cases:
        old, new = [], []
        _time(args.old, case, args.threads), _time(args.new, case, args.threads)  # caches
        for _ in range(args.repeats):
            old.append(_time(args.old, case, args.threads))
            new.append(_time(args.new, case, args.threads))
        a, b = statistics.median(old), statistics.median(new)
        # The median of the ratios of runs taken one after the other: less exposed to the
        # machine's slow drifts than the ratio of medians.
        pairs = statistics.median(n / o for o, n in zip(old, new, strict=True))
        print(f"{case:<36} {a:>8.3f} {b:>8.3f} {b / a:>8.3f} {pairs:>8.3f}", flush=True)


if __name__ == "__main__":
    main()
