"""SPH dam breaks against SPlisHSPlasH (DamBreakModel, 3-D) and PySPH (dam_break_2d), 1–2 cores.

SPlisHSPlasH (``pysplishsplash``) runs its own ``DamBreakModel.json`` with Akinci boundary
particles (``boundaryHandlingMethod = 0``, as motes) and no export, headless
(``useGui=False``; on this machine the module needs ``LD_PRELOAD`` of the system
``libGLdispatch.so.0`` to import); motes runs the built-in ``dam-break-3d``, the same
geometry, particle count (6,859), method, tolerances and CFL rule. WCSPH runs both with
``B = 50,000 Pa``, γ = 7 and steps of at most 1 ms.

PySPH runs its ``dam_break_2d`` example (WCSPH, Wendland quintic, PEC integrator, c0 =
10 √(2 g H), Δt = 0.125 h / c0) and motes ``dam-break-2d`` set to PySPH's geometry
(a 1 × 2 m column in a 4 × 4 m tank, dx = 0.03 m) with WCSPH at the same c0 and
motes' own step rule (Δt = 0.4 dx / c0). PySPH's one-off Cython build is done before
timing; it reports its own "Run took" time.

Every run is a fresh process with the thread count fixed (``OMP_NUM_THREADS``,
``NUMBA_NUM_THREADS``); the figure is the median wall time of the stepping loop over
``--repeats`` runs, and the table gives wall seconds per simulated second and
particle-steps per second, with motes / anchor ratios. Usage::

    python benchmarks/bench_sph.py [--repeats 3] [--duration 0.5]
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
from pathlib import Path

GL_DISPATCH = "/usr/lib/x86_64-linux-gnu/libGLdispatch.so.0"

SPLISHSPLASH_RUN = """
import json, sys, time
import pysplishsplash as sph
base = sph.Exec.SimulatorBase()
base.init(useGui=False, outputDir=sys.argv[2], sceneFile=sys.argv[1])
steps = [0]
base.setTimeStepCB(lambda: steps.__setitem__(0, steps[0] + 1))  # called once a step
start = time.perf_counter()
base.run()
print("WALL", time.perf_counter() - start, "STEPS", steps[0], flush=True)
import os
os._exit(0)  # the module crashes in its own teardown
"""

MOTES_RUN = """
import sys, time
from motes.scene.build import build_scene
from motes.scene.load import load_scene
name, duration, overrides = sys.argv[1], float(sys.argv[2]), tuple(sys.argv[3:])
# Load every kernel from Numba's cache on a tiny run first: timing is of the stepping.
warm = build_scene(load_scene("dam-break-2d", ("fluid.spacing=0.0292",
    "simulation.frames=1")).scene)
warm.world.advance_frame()
for solver in ("wcsph", "dfsph"):
    w = build_scene(load_scene("dam-break-2d", ("fluid.spacing=0.0292", "simulation.frames=1",
        f"fluid.solver={solver}")).scene)
    w.world.advance_frame()
built = build_scene(load_scene(name, overrides).scene)
simulation = built.world
frames = round(duration * simulation.fps)
start = time.perf_counter()
for _ in range(frames):
    simulation.advance_frame()
wall = time.perf_counter() - start
print("WALL", wall, "STEPS", simulation.steps, "N", simulation.primary.particles.n,
      "T", simulation.t, flush=True)
"""


def _splishsplash_scene(method: str, duration: float, folder: Path) -> Path:
    data = Path(sys.prefix) / "bin" / "data"
    scene = json.loads((data / "Scenes" / "DamBreakModel.json").read_text())
    scene["RigidBodies"][0]["geometryFile"] = str(data / "models" / "UnitBox.obj")
    config = scene["Configuration"]
    config.update(boundaryHandlingMethod=0, stopAt=duration, enablePartioExport=False,
                  enableVTKExport=False)
    if method == "wcsph":
        config.update(simulationMethod=0, cflMaxTimeStepSize=0.001, timeStepSize=0.001,
                      WCSPH={"stiffness": 50000.0, "exponent": 7.0})
    path = folder / f"DamBreakModel_{method}.json"
    path.write_text(json.dumps(scene))
    return path


def splishsplash(method: str, threads: int, duration: float, folder: Path
                 ) -> tuple[float, int, int]:
    """(wall s, steps, particles) of one SPlisHSPlasH run."""
    scene = _splishsplash_scene(method, duration, folder)
    env = {**os.environ, "OMP_NUM_THREADS": str(threads), "LD_PRELOAD": GL_DISPATCH}
    out = subprocess.run([sys.executable, "-c", SPLISHSPLASH_RUN, str(scene), str(folder)],
                         capture_output=True, text=True, env=env, check=True).stdout
    match = re.search(r"WALL (\S+) STEPS (\d+)", out)
    assert match is not None, out
    particles = int(re.search(r"Number of fluid particles: (\d+)", out).group(1))  # type: ignore[union-attr]
    return float(match.group(1)), int(match.group(2)), particles


def motes(scene: str, overrides: list[str], threads: int, duration: float
          ) -> tuple[float, int, int]:
    """(wall s, steps, particles) of one motes run."""
    env = {**os.environ, "NUMBA_NUM_THREADS": str(threads)}
    out = subprocess.run([sys.executable, "-c", MOTES_RUN, scene, str(duration), *overrides],
                         capture_output=True, text=True, env=env, check=True).stdout
    match = re.search(r"WALL (\S+) STEPS (\d+) N (\d+)", out)
    assert match is not None, out
    return float(match.group(1)), int(match.group(2)), int(match.group(3))


PYSPH_COLUMN = 2.0
PYSPH_SOUND = 10.0 * (2 * 9.81 * PYSPH_COLUMN) ** 0.5


def pysph(threads: int, duration: float, folder: Path) -> tuple[float, int, int]:
    """(wall s, steps, particles) of PySPH's dam_break_2d (WCSPH) for ``duration`` s."""
    env = {**os.environ, "OMP_NUM_THREADS": str(threads)}
    command = [sys.executable, "-m", "pysph.examples.dam_break_2d", "--tf", str(duration),
               "--disable-output", "-d", str(folder / "pysph"), "--pfreq", "1000000"]
    if threads > 1:
        command.append("--openmp")
    out = subprocess.run(command, capture_output=True, text=True, env=env, check=True,
                         cwd=folder).stdout
    wall = float(re.search(r"Run took: (\S+) secs", out).group(1))  # type: ignore[union-attr]
    particles = int(re.search(r"fluid: (\d+)", out).group(1))  # type: ignore[union-attr]
    # One step per time-step computation in PySPH's profile.
    profile = (folder / "pysph" / "profile_info.csv").read_text()
    steps = int(re.search(r"Solver\._get_timestep,(\d+),", profile).group(1))  # type: ignore[union-attr]
    return wall, steps, particles


MOTES_PYSPH = ["fluid.solver=wcsph", "fluid.spacing=0.03", f"fluid.sound_speed={PYSPH_SOUND}",
               "fluid.viscosity=0.0", "container.upper=[4.0, 4.0]", "blocks[0].upper=[1.0, 2.0]",
               "simulation.fps=100", "simulation.max_step=0.005"]
MOTES_WCSPH_3D = ["fluid.solver=wcsph", "fluid.sound_speed=18.708286933869708",
                  "simulation.first_step=0.001",  # SPlisHSPlasH's timeStepSize
                  "simulation.max_step=0.001"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--duration", type=float, default=0.5,
                        help="Simulated seconds per run.")
    parser.add_argument("--skip-pysph", action="store_true")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        cases = [("DFSPH 3-D", "SPlisHSPlasH",
                  lambda t: splishsplash("dfsph", t, args.duration, folder),
                  lambda t: motes("dam-break-3d", [], t, args.duration)),
                 ("WCSPH 3-D", "SPlisHSPlasH",
                  lambda t: splishsplash("wcsph", t, args.duration, folder),
                  lambda t: motes("dam-break-3d", MOTES_WCSPH_3D, t, args.duration))]
        if not args.skip_pysph:
            pysph(1, 0.01, folder)  # the one-off Cython build, not timed
            cases.append(("WCSPH 2-D", "PySPH", lambda t: pysph(t, args.duration, folder),
                          lambda t: motes("dam-break-2d", MOTES_PYSPH, t, args.duration)))
        for label, anchor, run_anchor, run_motes in cases:
            for threads in (1, 2):
                anchor_runs = [run_anchor(threads) for _ in range(args.repeats)]
                motes_runs = [run_motes(threads) for _ in range(args.repeats)]
                a_wall = statistics.median(r[0] for r in anchor_runs)
                m_wall = statistics.median(r[0] for r in motes_runs)
                a_steps, a_n = anchor_runs[0][1], anchor_runs[0][2]
                m_steps, m_n = motes_runs[0][1], motes_runs[0][2]
                rows.append({
                    "case": label, "anchor": anchor, "threads": threads,
                    "anchor_particles": a_n, "motes_particles": m_n,
                    "anchor_steps": a_steps, "motes_steps": m_steps,
                    "anchor_wall_per_s": a_wall / args.duration,
                    "motes_wall_per_s": m_wall / args.duration,
                    "anchor_particle_steps_per_s": a_n * a_steps / a_wall,
                    "motes_particle_steps_per_s": m_n * m_steps / m_wall,
                    "wall_ratio": m_wall / a_wall})
                row = rows[-1]
                print(f"{label} vs {anchor}, {threads} core(s): wall/sim-s "
                      f"{row['anchor_wall_per_s']:.2f} vs motes {row['motes_wall_per_s']:.2f} "
                      f"(motes/anchor {row['wall_ratio']:.2f}); particles {a_n} vs {m_n}, "
                      f"steps {a_steps} vs {m_steps}", flush=True)
    print(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
