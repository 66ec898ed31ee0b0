"""`fire` at 10⁶ live particles: particles born and particle-steps advanced per second.

Lifetimes are shortened (0.3 ± 0.1 s) and the rate raised to 10⁶ / 0.3 per second so the
steady state (births = deaths ≈ 3.3 × 10⁶ per second) arrives within 0.45 s of simulated
time; then ``--steps`` steps are timed. Usage: ``python benchmarks/bench_fire.py``.
"""

from __future__ import annotations

import argparse
import statistics
import time

from motes.ode.driver import advance
from motes.scene import load_scene
from motes.scene.build import build_scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--live", type=float, default=1e6)
    parser.add_argument("--steps", type=int, default=20)
    args = parser.parse_args()
    lifetime = 0.3
    rate = args.live / lifetime
    built = build_scene(load_scene("fire", (
        f"emitters[0].rate={rate}", "emitters[0].rate_variation=0",
        f"emitters[0].lifetime={lifetime}", "emitters[0].lifetime_variation=0.1")).scene)
    simulation = built.world
    system = simulation.system
    particles = system.particles
    simulation.run(duration=0.45)  # fill up to the steady state
    assert system.life is not None
    times, born = [], []
    dt = simulation.particle_model.dt or 0.005
    t = simulation.t
    for _ in range(args.steps):
        before_ids = particles.next_id
        start = time.perf_counter()
        # One step: forces and integration, then ageing, deaths and births.
        advance(system, simulation.stepper, t, t + dt, dt, post_step=system.post_step)
        t += dt
        times.append(time.perf_counter() - start)
        born.append(particles.next_id - before_ids)
    step = statistics.median(times)
    print(f"live particles {particles.n}, step {step * 1e3:.0f} ms (median of {args.steps})")
    print(f"born per second of wall time: {statistics.median(born) / step:.3e}")
    print(f"particle-steps per second:    {particles.n / step:.3e}")


if __name__ == "__main__":
    main()
