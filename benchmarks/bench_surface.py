"""Mesh dam-break-3d at SPlisHSPlasH's 59,319 particles: motes' anisotropic and isotropic
surfaces against pysplashsurf's own pipeline on the same particles and cores.

Frames: the block at rest (frame 0) and the splash after 0.6 s (simulated here first, DFSPH,
spacing 0.0245 m). The anchor is pysplashsurf's ``reconstruction_pipeline`` in its fastest
configuration here (multi-threaded, subdomain grid), with motes' settings (h = 2r, cells of
0.75 r, iso 0.6, 5 weighted smoothing iterations). motes' isotropic path is the same
pipeline run single-threaded (deterministic output) plus canonical ordering and velocity
interpolation. Usage::

    python benchmarks/bench_surface.py [--repeats 3] [--seconds 0.6]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from motes.scene.build import build_scene
from motes.scene.load import load_scene
from motes.surface import SurfaceSettings, reconstruct

SPACING = 0.0245  # 59,319 particles, the count of SPlisHSPlasH's 3-D dam break


def frames(seconds: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    built = build_scene(load_scene("dam-break-3d", (f"fluid.spacing={SPACING}",
                                                    "simulation.fps=10")).scene)
    world = built.world
    particles = world.primary.particles  # type: ignore[attr-defined]
    out = {"block (frame 0)": (particles.position.copy(), particles.velocity.copy())}
    started = time.perf_counter()
    while world.t < seconds - 1e-9:
        world.advance_frame()
    print(f"simulated {world.t:.2f} s of {particles.n} particles in "
          f"{time.perf_counter() - started:.0f} s")
    out[f"splash ({world.t:.1f} s)"] = (particles.position.copy(), particles.velocity.copy())
    return out


def pysplashsurf_pipeline(position: np.ndarray) -> tuple[int, float]:
    import pysplashsurf

    result = pysplashsurf.reconstruction_pipeline(
        position, particle_radius=SPACING / 2, rest_density=1000.0, smoothing_length=2.0,
        cube_size=0.75, iso_surface_threshold=0.6, multi_threading=True, mesh_cleanup=True,
        mesh_smoothing_weights=True, mesh_smoothing_iters=5)
    mesh = result[0].mesh if isinstance(result, tuple) else result.mesh
    return len(mesh.triangles), 0.0


def timed(function, repeats: int):  # type: ignore[no-untyped-def]
    times, value = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        value = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=0.6)
    args = parser.parse_args()
    data = frames(args.seconds)
    reconstruct(data["block (frame 0)"][0][:2000], SPACING, SurfaceSettings())  # compile
    print("| frame | method | median s | triangles | components | volume / (N s³) |")
    print("|---|---|---|---|---|---|")
    for name, (position, velocity) in data.items():
        anchor, (count, _) = timed(lambda p=position: pysplashsurf_pipeline(p), args.repeats)
        print(f"| {name} | pysplashsurf pipeline, 2 threads | {anchor:.3f} | {count} | | |")
        for kernel in ("isotropic", "anisotropic"):
            seconds, mesh = timed(lambda p=position, v=velocity, k=kernel: reconstruct(
                p, SPACING, SurfaceSettings(kernel=k), velocity=v), args.repeats)
            print(f"| {name} | motes {kernel} | {seconds:.3f} ({seconds / anchor:.2f}×) | "
                  f"{len(mesh.triangles)} | {mesh.components()} | "
                  f"{mesh.volume() / (len(position) * SPACING**3):.4f} |")


if __name__ == "__main__":
    main()
