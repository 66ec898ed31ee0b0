"""SPH dam breaks at scale against SPlisHSPlasH: 59,319 and ~200,000 particles, 2 cores.

SPlisHSPlasH's own ``DamBreakModel.json`` (Akinci boundaries, no export, headless) with its
``particleRadius`` set for the count, against motes' ``dam-break-3d`` at the spacing that
gives the same count; both DFSPH unless ``--solver``, 2 threads, ``--duration`` simulated
seconds. Each run is a fresh process; the table gives its whole wall time (launch to
exit: import, set-up, boundary sampling, stepping) and its stepping loop beside it,
medians of ``--repeats``, the two codes alternating. motes' loop includes loading its
kernels from Numba's cache in the first steps (``bench_sph`` warms them up first; a user
does not). Usage::

    python benchmarks/bench_sph_scale.py [--repeats 3] [--duration 0.4] [--sizes 59k 200k]
        [--solver dfsph|wcsph]

``--solver wcsph`` runs both with bench_sph's WCSPH settings (B = 50 kPa, γ = 7, Δt ≤ 1 ms).
SPlisHSPlasH's WCSPH step follows the flow speed alone; motes' also keeps Δt ≤ λ_a ·
spacing / c_s, and ``--acoustic-courant 0.4 0.75`` runs motes once for each λ_a (one row
each, against the same SPlisHSPlasH runs; 1 ms is λ_a = 0.76 at 59,319 particles).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_sph import (  # type: ignore[import-not-found]
    GL_DISPATCH,
    MOTES_RUN,
    MOTES_WCSPH_3D,
    SPLISHSPLASH_RUN,
)

SIZES = {"59k": (0.0125, 0.0245), "200k": (0.00833, 0.0164)}
"""SPlisHSPlasH particle radius and motes spacing (m) giving the same count."""


def splishsplash(radius: float, duration: float, folder: Path, solver: str
                 ) -> tuple[float, float, int, int]:
    """(whole s, loop s, particles, steps) of one SPlisHSPlasH run."""
    data = Path(sys.prefix) / "bin" / "data"
    scene = json.loads((data / "Scenes" / "DamBreakModel.json").read_text())
    scene["RigidBodies"][0]["geometryFile"] = str(data / "models" / "UnitBox.obj")
    scene["Configuration"].update(boundaryHandlingMethod=0, stopAt=duration,
                                  enablePartioExport=False, enableVTKExport=False,
                                  particleRadius=radius)
    if solver == "wcsph":  # as bench_sph: B = 50 kPa, γ = 7, Δt ≤ 1 ms
        scene["Configuration"].update(simulationMethod=0, cflMaxTimeStepSize=0.001,
                                      timeStepSize=0.001,
                                      WCSPH={"stiffness": 50000.0, "exponent": 7.0})
    path = folder / "DamBreakModel.json"
    path.write_text(json.dumps(scene))
    env = {**os.environ, "OMP_NUM_THREADS": "2", "LD_PRELOAD": GL_DISPATCH}
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", SPLISHSPLASH_RUN, str(path), str(folder)],
                         capture_output=True, text=True, env=env, check=True).stdout
    whole = time.perf_counter() - start
    match = re.search(r"WALL (\S+) STEPS (\d+)", out)
    assert match is not None, out
    count = int(re.search(r"Number of fluid particles: (\d+)", out).group(1))  # type: ignore[union-attr]
    return whole, float(match.group(1)), count, int(match.group(2))


MOTES_SCALE_RUN = MOTES_RUN[:MOTES_RUN.index("# Load every kernel")] + MOTES_RUN[
    MOTES_RUN.index("built = build_scene"):]
"""``bench_sph``'s motes run without its 2-D warm-up runs: the whole process is what a user
of the Python API waits for (the first steps load the kernels from Numba's cache)."""


def motes(spacing: float, duration: float, solver: str, acoustic_courant: float | None = None
          ) -> tuple[float, float, int, int]:
    """(whole s, loop s, particles, steps) of one motes run."""
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    overrides = [f"fluid.spacing={spacing}", *(MOTES_WCSPH_3D if solver == "wcsph" else [])]
    if acoustic_courant is not None:
        overrides.append(f"fluid.acoustic_courant={acoustic_courant}")
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", MOTES_SCALE_RUN, "dam-break-3d", str(duration),
                          *overrides], capture_output=True, text=True, env=env,
                         check=True).stdout
    whole = time.perf_counter() - start
    match = re.search(r"WALL (\S+) STEPS (\d+) N (\d+)", out)
    assert match is not None, out
    return whole, float(match.group(1)), int(match.group(3)), int(match.group(2))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--duration", type=float, default=0.4)
    parser.add_argument("--sizes", nargs="+", default=list(SIZES))
    parser.add_argument("--solver", choices=["dfsph", "wcsph"], default="dfsph")
    parser.add_argument("--acoustic-courant", type=float, nargs="+", default=[None])
    args = parser.parse_args()
    print("| particles (SPlisHSPlasH / motes) | steps | SPlisHSPlasH whole s | loop s | "
          "motes whole s | loop s | motes / SPlisHSPlasH whole | loop | per step |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for size in args.sizes:
        radius, spacing = SIZES[size]
        anchor: list[tuple[float, float, int, int]] = []
        ours: dict[float | None, list[tuple[float, float, int, int]]] = {
            lam: [] for lam in args.acoustic_courant}
        with tempfile.TemporaryDirectory() as tmp:
            for _ in range(args.repeats):
                anchor.append(splishsplash(radius, args.duration, Path(tmp), args.solver))
                for lam, runs in ours.items():
                    runs.append(motes(spacing, args.duration, args.solver, lam))
        a_whole, a_loop = (statistics.median(r[i] for r in anchor) for i in (0, 1))
        for lam, runs in ours.items():
            m_whole, m_loop = (statistics.median(r[i] for r in runs) for i in (0, 1))
            a_steps, m_steps = anchor[0][3], runs[0][3]
            per_step = (m_loop / m_steps) / (a_loop / a_steps)
            label = "" if lam is None else f" (λ_a = {lam})"
            print(f"| {anchor[0][2]:,} / {runs[0][2]:,}{label} | {a_steps} / {m_steps} | "
                  f"{a_whole:.1f} ({', '.join(f'{r[0]:.1f}' for r in anchor)}) | {a_loop:.1f} | "
                  f"{m_whole:.1f} ({', '.join(f'{r[0]:.1f}' for r in runs)}) | {m_loop:.1f} | "
                  f"{m_whole / a_whole:.2f} | {m_loop / a_loop:.2f} | {per_step:.2f} |",
                  flush=True)

if __name__ == "__main__":
    main()
