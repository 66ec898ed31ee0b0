"""lj-melt against the current LAMMPS wheel, whole process, as a user runs them.

Both sides are timed as the processes a user waits for (wall clock from launch to exit),
with each one's own loop time beside it: motes as ``motes run lj-melt --render none``
(writing run.h5, diagnostics and the checkpoint, as a run does), LAMMPS as ``lmp -in
in.lj`` (bench/in.lj unmodified: 32,000 atoms, 100 steps, ``neigh_modify every 20 check
no``) in each 2-core configuration — 1 rank, the OPENMP package on 2 threads (``-sf omp
-pk omp 2``), 2 MPI ranks, and 2 ranks × 1 OpenMP thread — so the anchor is its fastest
one here. ``--steps 1`` times start-up alone (``thermo_every=1`` for motes, ``run 1`` for
LAMMPS). Configurations alternate within each repeat; medians.

``--policy`` picks the neighbour-list rebuild policy of both sides: ``in.lj`` (the
benchmark's own ``every 20 check no``; motes ``neighbor_every = 20``, ``neighbor_check =
false``) or ``safe`` (a rebuild whenever an atom has moved half the skin: LAMMPS
``neigh_modify every 1 check yes``, motes' default). Usage::

    python benchmarks/bench_lj_process.py [--repeats 3] [--steps 100] [--policy in.lj|safe]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from bench_lj import IN_LJ  # type: ignore[import-not-found]

LAMMPS = {
    "LAMMPS, 1 rank": ["{lmp}"],
    "LAMMPS OPENMP, 2 threads": ["{lmp}", "-sf", "omp", "-pk", "omp", "2"],
    "LAMMPS, 2 MPI ranks": ["mpirun", "-np", "2", "{lmp}"],
    "LAMMPS OPENMP, 2 ranks × 1 thread": ["mpirun", "-np", "2", "{lmp}", "-sf", "omp", "-pk",
                                          "omp", "1"],
}


def timed(command: list[str], folder: Path, env: dict[str, str]) -> tuple[float, str]:
    start = time.perf_counter()
    done = subprocess.run(command, cwd=folder, env=env, capture_output=True, text=True,
                          check=True)
    return time.perf_counter() - start, done.stdout + done.stderr


def loop_seconds(log: str) -> float:
    found = re.search(r"Loop time of ([0-9.eE+-]+)", log)
    return float(found.group(1)) if found else float("nan")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--policy", choices=["in.lj", "safe"], default="in.lj")
    args = parser.parse_args()
    lmp = shutil.which("lmp")
    assert lmp, "pip install lammps"
    env = dict(os.environ, OMP_NUM_THREADS="1")
    walls: dict[str, list[float]] = {}
    loops: dict[str, list[float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        script = IN_LJ.replace("run 100", f"run {args.steps}")
        policy = ["--set", "neighbor_every=20", "--set", "neighbor_check=false"]
        if args.policy == "safe":
            script = script.replace("every 20 check no", "every 1 check yes")
            policy = []
        (folder / "in.lj").write_text(script)
        motes = ["motes", "run", "lj-melt", "--render", "none", "--quiet", "--force",
                 "--threads", "2", "--output", str(folder / "out"),
                 "--set", f"steps={args.steps}", *policy]
        if args.steps < 50:
            motes += ["--set", f"thermo_every={args.steps}"]
        timed(motes, folder, env)  # warm Numba's cache and the page cache
        for _ in range(args.repeats):
            for name, template in LAMMPS.items():
                wall, log = timed([part.format(lmp=lmp) for part in template] + ["-in", "in.lj"],
                                  folder, env)
                walls.setdefault(name, []).append(wall)
                loops.setdefault(name, []).append(loop_seconds(log))
            wall, _ = timed(motes, folder, env)
            walls.setdefault("motes, 2 threads", []).append(wall)
    fastest = min((statistics.median(v), k) for k, v in walls.items() if k.startswith("LAMMPS"))
    print(f"{args.steps} steps, policy {args.policy}, medians of {args.repeats}; LAMMPS {lmp}")
    print("| run | whole process s | LAMMPS loop s | × the fastest LAMMPS (whole) |")
    print("|---|---:|---:|---:|")
    for name, values in walls.items():
        wall = statistics.median(values)
        loop = statistics.median(loops[name]) if name in loops else float("nan")
        print(f"| {name} | {wall:.3f} ({', '.join(f'{v:.3f}' for v in values)}) | "
              f"{loop:.3f} | {wall / fastest[0]:.2f} |")


if __name__ == "__main__":
    main()
