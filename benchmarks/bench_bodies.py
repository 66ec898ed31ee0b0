"""Dynamic rigid bodies in a dam break against SPlisHSPlasH's DamBreakWithObjects, 2 cores.

SPlisHSPlasH (``pysplishsplash``) runs its own ``DamBreakWithObjects.json`` — a 1.5 m cube
of water (particle radius 0.025 m: 29³ = 24,389 particles) in a 3.1 × 8 × 1.6 m tank, with a
ball (r = 0.2 m, 200 kg/m³), a cylinder (r = 0.1 m, h = 0.5 m, 700 kg/m³) and a torus
(R = 0.2 m, r = 0.1 m, 100 kg/m³) dropped in, DFSPH — twice: as shipped (volume-map
boundaries, Bender et al. 2019, its fastest and recommended set-up for dynamic bodies)
and with Akinci boundary samples (``boundaryHandlingMethod = 0``, as motes). motes runs
the same scene written as a ``model = "fluid"`` scene with ``[[bodies]]`` (SPlisHSPlasH's
y up becomes motes' z up: its (x, y, z) is motes' (x, −z, y), a proper rotation, so
its bodies' rotations carry over), the same particle count, DFSPH tolerances (mean
density error 0.05 %, divergence 0.1 %) and largest step (5 ms).

Every run is a fresh process with the thread count fixed; the table gives the whole
process's wall time (what a user waits for) and the stepping loop's, per simulated
second, with motes / anchor ratios. Usage::

    python benchmarks/bench_bodies.py [--duration 1.0] [--threads 2]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from bench_sph import GL_DISPATCH, SPLISHSPLASH_RUN  # the same headless SPlisHSPlasH run
from motes.rigid.rotation import euler_quaternion, multiply, rotation_quaternion

DATA = Path(sys.prefix) / "bin" / "data"

MOTES_RUN = """
import sys, time
from motes.scene.build import build_scene
from motes.scene.load import load_scene
built = build_scene(load_scene(sys.argv[1]).scene)
world = built.world
start = time.perf_counter()
for _ in range(built.frames):
    world.advance_frame()
print("LOOP", time.perf_counter() - start, "STEPS", world.steps, "N",
      world.primary.particles.n, flush=True)
"""


def _splishsplash_scene(duration: float, boundary: int, folder: Path) -> Path:
    scene = json.loads((DATA / "Scenes" / "DamBreakWithObjects.json").read_text())
    for body in scene["RigidBodies"]:
        body["geometryFile"] = str(DATA / "models" / Path(body["geometryFile"]).name)
    scene["Configuration"].update(boundaryHandlingMethod=boundary, stopAt=duration,
                                  enablePartioExport=False, enableVTKExport=False,
                                  enableRigidBodyExport=False)
    path = folder / f"DamBreakWithObjects_{boundary}.json"
    path.write_text(json.dumps(scene))
    return path


def _turn(axis: list[float], angle: float) -> np.ndarray:
    """SPlisHSPlasH's axis–angle rotation as a motes quaternion ((x, y, z) → (x, −z, y))."""
    a = np.array([axis[0], -axis[2], axis[1]], dtype=np.float64)
    return rotation_quaternion(angle * a / np.linalg.norm(a))


def _quaternion(q: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.12g}" for v in q) + "]"


def _motes_scene(duration: float, folder: Path) -> Path:
    """DamBreakWithObjects in motes' terms: tank x ∈ [0, 3.1], y ∈ [0, 1.6], z ∈ [0, 8]."""
    shift = np.array([1.55, 0.8, 0.0])  # SPlisHSPlasH's tank is centred on x and z

    def at(x: float, y: float, z: float) -> str:
        p = np.array([x, -z, y]) + shift
        return "[" + ", ".join(f"{v:.12g}" for v in p) + "]"

    cylinder = _turn([1, 1, 1], 0.5)  # its axis along SPlisHSPlasH's y: motes' z already
    # The torus file's axis is its y: first turned onto motes' z, then SPlisHSPlasH's turn.
    torus = multiply(_turn([0, 0, 1], 1.0), euler_quaternion([90.0, 0.0, 0.0]))
    text = f"""
model = "fluid"
name = "dam-break-with-objects"
dim = 3
[fluid]
solver = "dfsph"
spacing = 0.05
viscosity = 0.01
density_tolerance = 5e-4
divergence_tolerance = 1e-3
[container]
lower = [0.0, 0.0, 0.0]
upper = [3.1, 1.6, 8.0]
[[blocks]]  # SPlisHSPlasH fills its 1.5 m block with 29 particles a side: so does this
lower = [0.075, 0.075, 0.0]
upper = [1.525, 1.525, 1.45]
[[bodies]]
name = "ball"
shape = "sphere"
radius = 0.2
density = 200
position = {at(0.1, 2.0, 0.0)}
restitution = 0.6
friction = 0.2
[[bodies]]
name = "cylinder"
shape = "cylinder"
radius = 0.1
height = 0.5
density = 700
position = {at(-0.2, 3.0, 0.0)}
orientation = {_quaternion(cylinder)}
restitution = 0.6
friction = 0.2
[[bodies]]
name = "torus"
shape = "mesh"
mesh = "{DATA / 'models' / 'torus.obj'}"
scale = 0.2
density = 100
position = {at(0.4, 1.0, 0.0)}
orientation = {_quaternion(torus)}
restitution = 0.6
friction = 0.2
[simulation]
fps = 50
frames = {round(duration * 50)}
max_step = 0.005
"""
    path = folder / "dam-break-with-objects.toml"
    path.write_text(text)
    return path


def _timed(command: list[str], env: dict[str, str]) -> tuple[float, str]:
    start = time.perf_counter()
    out = subprocess.run(command, capture_output=True, text=True, env=env, check=True).stdout
    return time.perf_counter() - start, out


def splishsplash(duration: float, boundary: int, threads: int, folder: Path) -> dict[str, float]:
    scene = _splishsplash_scene(duration, boundary, folder)
    env = {**os.environ, "OMP_NUM_THREADS": str(threads), "LD_PRELOAD": GL_DISPATCH}
    whole, out = _timed([sys.executable, "-c", SPLISHSPLASH_RUN, str(scene), str(folder)], env)
    total = float(re.search(r"Time sum: SimStep: (\S+) ms", out).group(1))  # type: ignore[union-attr]
    mean = float(re.search(r"Average time: SimStep: (\S+) ms", out).group(1))  # type: ignore[union-attr]
    return {"whole": whole, "loop": float(re.search(r"WALL (\S+)", out).group(1)),  # type: ignore[union-attr]
            "steps": round(total / mean),
            "particles": int(re.search(r"Number of fluid particles: (\d+)", out).group(1))}  # type: ignore[union-attr]


def motes(duration: float, threads: int, folder: Path) -> dict[str, float]:
    scene = _motes_scene(duration, folder)
    env = {**os.environ, "NUMBA_NUM_THREADS": str(threads)}
    whole, out = _timed([sys.executable, "-c", MOTES_RUN, str(scene)], env)
    match = re.search(r"LOOP (\S+) STEPS (\d+) N (\d+)", out)
    assert match is not None, out
    return {"whole": whole, "loop": float(match.group(1)), "steps": int(match.group(2)),
            "particles": int(match.group(3))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=1.0, help="Simulated seconds.")
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        motes(0.02, args.threads, folder)  # Numba's cache filled before timing
        runs = {"SPlisHSPlasH (volume maps)": splishsplash(args.duration, 2, args.threads, folder),
                "SPlisHSPlasH (Akinci samples)": splishsplash(args.duration, 0, args.threads,
                                                              folder),
                "motes": motes(args.duration, args.threads, folder)}
    mine = runs["motes"]
    for name, run in runs.items():
        print(f"{name}: {run['particles']} particles, {run['steps']} steps, whole "
              f"{run['whole'] / args.duration:.2f} s per simulated s (loop "
              f"{run['loop'] / args.duration:.2f}); motes/this whole "
              f"{mine['whole'] / run['whole']:.2f}, loop {mine['loop'] / run['loop']:.2f}",
              flush=True)
    print(json.dumps({k: {**v, "duration": args.duration} for k, v in runs.items()}, indent=1))
    assert math.isfinite(mine["loop"])


if __name__ == "__main__":
    main()
