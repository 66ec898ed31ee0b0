"""A pond drains through a saturated porous slab at the rate Darcy's law gives.

A slab of thickness L spanning a 2-D tank, saturated, holds a pond of SPH water h deep
above it; below it is air. Darcy's law (Darcy 1856; Bear 1972, §5.10) passes ``q = K ρ_w
g (h + L) / (μ L)`` (m/s) through it — the head of the pond plus the slab's own height over
its length — so the pond falls as ``dh/dt = −q``: ``h + L`` decays exponentially at the
rate ``K ρ_w g / (μ L)``, whatever the starting depth. motes pushes the water in across the
slab's top faces by the pond's hydrostatic pressure, through the saturated slab by its
steady potential and out of its bottom faces into drops (``intake = "darcy"``); the fitted
rate of ``ln(h + L)`` must match within ±10 % (the SPH water's discreteness at the faces,
set before measuring). The water books hold to 1e-12 throughout.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

__all__ = ["PondThroughSlab"]

SPACING, SLAB, BASE, WIDTH = 0.005, 0.02, 0.15, 0.2
K, MU, RHO, G = 2e-9, 1e-3, 1000.0, 9.81  # the sponge preset


def _scene(depth: float, frames: int) -> str:
    return f"""
model = "fluid"
name = "pond-through-slab"
dim = 2
[fluid]
solver = "dfsph"
spacing = {SPACING}
viscosity = 1e-3
[container]
lower = [0.0, 0.0]
upper = [{WIDTH}, 0.5]
[[blocks]]
lower = [0.0, {BASE + SLAB}]
upper = [{WIDTH}, {BASE + SLAB + depth}]
[[porous]]
lower = [0.0, {BASE}]
upper = [{WIDTH}, {BASE + SLAB}]
material = "sponge"
saturation = 1.0
intake = "darcy"
[simulation]
fps = 20
frames = {frames}
max_step = 2e-3
"""


def pond_depths(depth: float, frames: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Times (s), pond depths (m) at each frame, and the largest relative change of the
    water books over the run."""
    from motes.coupling import Wetting
    from motes.scene.build import build_scene
    from motes.scene.load import parse_scene

    world = build_scene(parse_scene(_scene(depth, frames), "pond").scene).world
    particles = world.primary.particles  # type: ignore[attr-defined]
    wetting = next(c for c in world.couplings if isinstance(c, Wetting))
    start = wetting.water()["total_water"]
    times, depths, books = [], [], 0.0
    for _ in range(frames):
        world.advance_frame()
        above = particles.position[:, 1] > BASE + SLAB
        times.append(world.t)
        depths.append(float(particles.mass[above].sum()) / (RHO * WIDTH))
        books = max(books, abs(wetting.water()["total_water"] / start - 1.0))
    return np.array(times), np.array(depths), books


class PondThroughSlab(ValidationCase):
    name = "pond-through-slab"
    title = "A pond drains through a saturated porous slab at Darcy's rate"
    reference = "Darcy: dh/dt = −K ρ g (h + L)/(μ L), so ln(h + L) falls at K ρ g/(μ L)"
    source = "Darcy (1856); Bear, Dynamics of Fluids in Porous Media (1972), §5.10"
    band: ClassVar[float] = 0.10

    def run(self, quick: bool) -> Outcome:
        starts, frames = ((0.1,), 10) if quick else ((0.05, 0.1, 0.2), 20)
        expected = K * RHO * G / (MU * SLAB)
        rates, series, worst_books = [], [], 0.0
        for depth in starts:
            t, h, books = pond_depths(depth, frames)
            worst_books = max(worst_books, books)
            rates.append(-np.polyfit(t, np.log(h + SLAB), 1)[0])
            series.append(Series.of(f"h₀ = {depth * 100:.0f} cm", t, np.log(h + SLAB),
                                    "points"))
            line = np.log(h[0] + SLAB) - expected * (t[[0, -1]] - t[0])
            series.append(Series.of("Darcy" if depth == starts[0] else "_Darcy", t[[0, -1]], line,
                                    "dashed"))
        errors = [r / expected - 1.0 for r in rates]
        worst = max(errors, key=abs)
        return Outcome(
            measured=worst, expected=0.0, tolerance=f"±{self.band:.0%} of K ρ g/(μ L)",
            passed=abs(worst) <= self.band and worst_books <= 1e-12,
            summary=", ".join(f"h₀ = {d * 100:.0f} cm: {r:.3f}/s ({e:+.1%})"
                              for d, r, e in zip(starts, rates, errors, strict=True))
            + f"; Darcy {expected:.3f}/s; books to {worst_books:.1e}",
            figure=Figure("t (s)", "ln(h + L)", series))
