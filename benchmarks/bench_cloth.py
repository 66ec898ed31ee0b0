"""A 100 × 100 stiff cloth: simulated seconds per wall second, backward Euler against RK4.

The cloth of ``motes lab stiffness`` (k_s = 10⁴ N/m structural, shear and bend springs,
0.5 g nodes, hanging from two corners), each method at its largest stable step from the
lab's table (1/60 s and 1/7680 s; the run checks it stays stable). ``--duration`` simulated
seconds per method, the median of ``--repeats`` runs. Usage:
``python benchmarks/bench_cloth.py [--counts 100] [--repeats 3] [--methods backward_euler]``
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from motes.lab.stiffness import hanging_cloth, is_stable, rest_lengths
from motes.world.simulation import Simulation


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", type=int, default=100)
    parser.add_argument("--duration", type=float, default=0.25)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--methods", nargs="+", default=["backward_euler", "rk4"])
    args = parser.parse_args()
    print(f"{'method':>15} {'dt':>9} {'steps':>6} {'wall s':>8} {'sim s / wall s':>15} stable")
    rates = {}
    steps = {"backward_euler": 1 / 60, "rk4": 1 / 7680}
    for method in args.methods:
        dt = steps[method]
        warm = Simulation(system=hanging_cloth(args.counts), method=method, dt=dt, fps=60)
        warm.run(frames=1)  # compile
        walls = []
        for _ in range(args.repeats):
            system = hanging_cloth(args.counts)
            rest = rest_lengths(system)
            simulation = Simulation(system=system, method=method, dt=dt, fps=60)
            frames = max(1, round(args.duration * 60))
            start = time.perf_counter()
            stable = True
            for _ in range(frames):
                simulation.advance_frame()
                stable = stable and is_stable(system, rest)
            walls.append(time.perf_counter() - start)
        wall = statistics.median(walls)
        rates[method] = simulation.t / wall
        print(f"{method:>15} {dt:>9.3g} {simulation.steps:>6} {wall:>8.2f} "
              f"{rates[method]:>15.4f} {stable}")
        del system
    if len(rates) < 2:
        return
    print(f"backward_euler / rk4: {rates['backward_euler'] / rates['rk4']:.2f}x "
          f"({np.round(1 / rates['backward_euler'], 1)} and {np.round(1 / rates['rk4'], 1)} "
          "wall s per simulated s)")


if __name__ == "__main__":
    main()
