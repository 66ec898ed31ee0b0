"""Ten simulated minutes of the steady `fire` scene: live count and resident memory over time.

Usage: ``python benchmarks/soak_fire.py [--minutes 10] [--rate 5000]``. Prints one line per
simulated minute; memory must stay flat once births balance deaths.
"""

from __future__ import annotations

import argparse
import time

from motes.scene import load_scene
from motes.scene.build import build_scene


def resident_mib() -> float:
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=10.0)
    parser.add_argument("--rate", type=float, default=5000.0)
    args = parser.parse_args()
    built = build_scene(load_scene("fire", (f"emitters[0].rate={args.rate}",
                                            "emitters[0].rate_variation=0")).scene)
    simulation = built.world
    particles = simulation.system.particles
    start = time.perf_counter()
    print(f"{'minute':>6}{'live':>8}{'capacity':>10}{'RSS MiB':>10}{'wall s':>8}")
    for minute in range(1, int(args.minutes) + 1):
        simulation.run(duration=60.0)
        print(f"{minute:>6}{particles.n:>8}{particles.capacity:>10}{resident_mib():>10.1f}"
              f"{time.perf_counter() - start:>8.0f}", flush=True)


if __name__ == "__main__":
    main()
