"""Sweeps on Dask: per-task overhead, and the speed-up of 2 workers over serial runs.

Overhead: ``--tiny`` Vicsek runs of 10 particles × 5 steps, whose simulation takes
milliseconds, on a 2-worker LocalCluster (started beforehand, so cluster start-up is reported
separately): (sweep wall time × workers) / runs − mean in-task run time = what the
scheduling, the folder handling, the result file and the contact-sheet still cost per run.
Speed-up: ``--runs`` Vicsek runs of ``--count`` particles (at the paper's density) × ``--steps``
steps, done one after
another in this process with ``motes.app.runner.run_scene``, then as a sweep on 2 workers (each
with one Numba thread, as the serial loop after ``numba.set_num_threads(1)``).

Usage: ``python benchmarks/bench_sweep.py``
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

import dask
import numba

from motes.app.runner import run_scene
from motes.scene.load import load_scene
from motes.sweeps import plan_runs, sweep
from motes.sweeps.run import worker_environment


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tiny", type=int, default=24)
    parser.add_argument("--runs", type=int, default=8)
    parser.add_argument("--count", type=int, default=5000)
    parser.add_argument("--steps", type=int, default=1000)
    args = parser.parse_args()
    from distributed import Client, LocalCluster

    root = Path(tempfile.mkdtemp(prefix="motes-bench-sweep-"))
    try:
        start = time.perf_counter()
        with dask.config.set(worker_environment()):
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=40)
        client = Client(cluster)
        startup = time.perf_counter() - start
        tiny = ("count=10", "steps=5", "output_every=5")
        noises = [0.1 * k for k in range(args.tiny)]
        sweep("vicsek", {"noise": noises[:2]}, out=root / "warm", overrides=tiny,
              client=client)  # import and compile on both workers first
        start = time.perf_counter()
        rows = sweep("vicsek", {"noise": noises}, out=root / "tiny", overrides=tiny,
                     client=client)
        tiny_wall = time.perf_counter() - start
        in_task = statistics.mean(float(r["wall_s"]) for r in rows)
        overhead = tiny_wall * 2 / len(rows) - in_task
        # The paper's density (ρ = N / L² ≈ 6.1) at a larger N.
        box = (args.count / 6.12) ** 0.5
        big = (f"count={args.count}", f"box={box:.4f}", f"steps={args.steps}",
               "output_every=20")
        values = [0.5 * k for k in range(args.runs)]
        sweep("vicsek", {"noise": values}, out=root / "parallel-warm",
              overrides=(*big[:2], "steps=20", "output_every=20"), client=client)
        start = time.perf_counter()
        sweep("vicsek", {"noise": values}, out=root / "parallel", overrides=big, client=client)
        parallel = time.perf_counter() - start
        client.close()
        cluster.close()
        numba.set_num_threads(1)
        base = load_scene("vicsek", big).scene.seed
        start = time.perf_counter()
        for spec in plan_runs([("noise", values)], base_seed=base):
            run_scene(load_scene("vicsek", (*big, *spec.overrides)), root / "serial" / spec.run_id)
        serial = time.perf_counter() - start
    finally:
        shutil.rmtree(root, ignore_errors=True)
    print(f"LocalCluster start-up (2 workers):      {startup:.2f} s")
    print(f"{len(rows)} tiny runs: sweep wall {tiny_wall:.2f} s, mean run inside its task "
          f"{in_task * 1e3:.0f} ms")
    print(f"per-task overhead (2 workers):          {overhead * 1e3:.0f} ms")
    print(f"{args.runs} runs of {args.count} particles x {args.steps} steps: serial "
          f"{serial:.2f} s, 2-worker sweep {parallel:.2f} s, speed-up {serial / parallel:.2f}x")


if __name__ == "__main__":
    main()
