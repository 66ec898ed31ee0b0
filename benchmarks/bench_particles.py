"""10⁶ particles under gravity + drag + a ground plane with RK4: motes against the anchors.

Runs, in one process on the same cores:

* motes: ``Simulation`` with the ``rk4`` stepper (Numba kernels, threads from NUMBA_NUM_THREADS);
* a hand-written NumPy RK4 loop on the phase-space state, with the same plane response;
* scipy's ``solve_ivp`` (RK45 with ``max_step = dt``, restarted every step so the plane can
  act between steps, as motes does).

Reports particle-steps per second (median of repeats) and ratios, and, to say how near the
machine's limit motes runs, a STREAM-like copy and triad (McCalpin's kernels, Numba, all
threads, arrays the size of the state) beside the bandwidth of motes' step counted as the
least any in-place step moves: the state read and written once. Usage::

    python benchmarks/bench_particles.py [--particles 1000000] [--steps 10] [--repeats 3]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

import numpy as np

G = np.array([0.0, 0.0, -9.81])
DRAG = 0.05
MASS = 0.1
RESTITUTION = 0.5
DT = 1e-3


def initial_state(n: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    return rng.uniform(0.0, 1.0, (n, 3)), rng.normal(0.0, 1.0, (n, 3))


def run_motes(n: int, steps: int) -> float:
    import motes

    x, v = initial_state(n)
    particles = motes.Particles(3, capacity=n)
    particles.add(x, v, mass=MASS)
    system = motes.ParticleSystem(
        particles=particles,
        forces=[motes.Gravity(acceleration=G), motes.LinearDrag(coefficient=DRAG)],
        colliders=[motes.Plane(point=(0, 0, 0), normal=(0, 0, 1), restitution=RESTITUTION)],
    )
    simulation = motes.Simulation(system=system, method="rk4", dt=DT, fps=1.0 / (steps * DT))
    start = time.perf_counter()
    simulation.run(frames=1)
    elapsed = time.perf_counter() - start
    assert simulation.steps == steps
    return elapsed


def run_numpy(n: int, steps: int) -> float:
    x, v = initial_state(n)
    y = np.stack([x, v])  # phase space (2, n, 3)
    drag_over_mass = DRAG / MASS

    def derivative(state: np.ndarray) -> np.ndarray:
        velocity = state[1]
        return np.stack([velocity, G - drag_over_mass * velocity])

    start = time.perf_counter()
    for _ in range(steps):
        k1 = derivative(y)
        k2 = derivative(y + 0.5 * DT * k1)
        k3 = derivative(y + 0.5 * DT * k2)
        k4 = derivative(y + DT * k3)
        y = y + DT / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        below = y[0, :, 2] < 0.0
        y[0, below, 2] *= -RESTITUTION
        y[1, below, 2] *= -RESTITUTION
    return time.perf_counter() - start


def run_scipy(n: int, steps: int) -> float:
    from scipy.integrate import solve_ivp

    x, v = initial_state(n)
    y = np.concatenate([x.ravel(), v.ravel()])
    size = 3 * n
    drag_over_mass = DRAG / MASS
    gravity = np.tile(G, n)

    def rhs(t: float, state: np.ndarray) -> np.ndarray:
        velocity = state[size:]
        return np.concatenate([velocity, gravity - drag_over_mass * velocity])

    start = time.perf_counter()
    t = 0.0
    for _ in range(steps):
        solution = solve_ivp(rhs, (t, t + DT), y, method="RK45", first_step=DT, max_step=DT,
                             rtol=1e-6, atol=1e-9)
        y = solution.y[:, -1].copy()
        z, vz = y[2:size:3], y[size + 2 :: 3]
        below = z < 0.0
        z[below] *= -RESTITUTION
        vz[below] *= -RESTITUTION
        y[2:size:3], y[size + 2 :: 3] = z, vz
        t += DT
    return time.perf_counter() - start


def stream_bandwidth(size: int, repeats: int = 10) -> dict[str, float]:
    """Median GB/s of STREAM's copy (``c = a``: 16 bytes an entry) and triad (``a = b + s c``:
    24 bytes an entry) over float64 arrays of ``size`` entries."""
    import numba as nb

    @nb.njit(parallel=True)
    def copy(a, c):
        for i in nb.prange(a.shape[0]):
            c[i] = a[i]

    @nb.njit(parallel=True)
    def triad(a, b, c, scalar):
        for i in nb.prange(a.shape[0]):
            a[i] = b[i] + scalar * c[i]

    a, b, c = np.ones(size), np.full(size, 2.0), np.zeros(size)
    runs = {"copy": (lambda: copy(a, c), 16), "triad": (lambda: triad(a, b, c, 3.0), 24)}
    result = {}
    for name, (kernel, entry_bytes) in runs.items():
        kernel()  # compile
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            kernel()
            times.append(time.perf_counter() - start)
        result[name] = entry_bytes * size / statistics.median(times) / 1e9
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--particles", type=int, default=1_000_000)
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    n, steps = args.particles, args.steps

    run_motes(1000, 2)  # compile (or load the cache) outside the timing
    runners = {"motes rk4": run_motes, "numpy rk4 loop": run_numpy, "scipy solve_ivp": run_scipy}
    times: dict[str, list[float]] = {name: [] for name in runners}
    for _ in range(args.repeats):
        for name, runner in runners.items():  # interleaved, so noise hits all alike
            times[name].append(runner(n, steps))
    rate = {name: n * steps / statistics.median(values) for name, values in times.items()}
    stream = stream_bandwidth(6 * n)
    # The least an in-place step can move: the state (6n float64) read once and written once.
    motes_bandwidth = 2 * 8 * 6 * n * steps / statistics.median(times["motes rk4"]) / 1e9
    report = {
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
        "numba_threads": os.environ.get("NUMBA_NUM_THREADS", str(os.cpu_count())),
        "particles": n, "steps": steps, "repeats": args.repeats,
        "median_seconds": {name: statistics.median(v) for name, v in times.items()},
        "particle_steps_per_second": rate,
        "stream_gb_per_s": stream, "motes_state_gb_per_s": motes_bandwidth,
        "motes_over": {
            name: rate["motes rk4"] / r for name, r in rate.items() if name != "motes rk4"
        },
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"{n} particles, {steps} RK4 steps, median of {args.repeats}, {report['machine']}")
    print(f"{'runner':<18}{'median s':>10}{'particle-steps/s':>20}{'motes ×':>10}")
    for name in runners:
        ratio = rate["motes rk4"] / rate[name]
        print(f"{name:<18}{statistics.median(times[name]):>10.3f}{rate[name]:>20.3e}{ratio:>10.2f}")
    print(f"STREAM-like copy {stream['copy']:.1f} GB/s, triad {stream['triad']:.1f} GB/s; "
          f"motes' step moves its state at {motes_bandwidth:.1f} GB/s "
          f"({motes_bandwidth / stream['copy']:.0%} of copy)")


if __name__ == "__main__":
    main()
