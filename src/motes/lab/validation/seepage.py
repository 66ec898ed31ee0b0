"""Water through porous bodies by Darcy's law: a pond drains through a saturated slab, and
a dry block soaks in under a pond by Green and Ampt.

A slab of thickness L spanning a 2-D tank, saturated, holds a pond of SPH water h deep
above it; below it is air. Darcy's law (Darcy 1856; Bear 1972, §5.10) passes ``q = K ρ_w
g (h + L) / (μ L)`` (m/s) through it — the head of the pond plus the slab's own height over
its length — so the pond falls as ``dh/dt = −q``: ``h + L`` decays exponentially at the
rate ``K ρ_w g / (μ L)``, whatever the starting depth. motes pushes the water in across the
slab's top faces by the pond's hydrostatic pressure, through the saturated slab by its
steady potential and out of its bottom faces into drops (``intake = "darcy"``); the fitted
rate of ``ln(h + L)`` (after the first 0.15 s, while the pond's pressure builds) must
match within ±10 % (the SPH water's discreteness at the faces, set before measuring). The
water books hold to 1e-12 throughout.

And a dry block under a pond h deep soaks in (Green & Ampt 1911) with its wet front L deep
moving as ``dL/dt = (K_s/φ)(h + h_f + L)/L``: the pond's head, the front's suction head
h_f and the wetted length, Darcy's law across the wet zone. With K_s from the material and
one h_f fitted to four depths together, the front must follow within half a sample, and
the same fit without the pond's head must be at least three times worse.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

__all__ = ["GreenAmptSoakIn", "PondThroughSlab", "green_ampt", "soak_in"]

SPACING, SLAB, BASE, WIDTH = 0.005, 0.02, 0.15, 0.2
K, MU, RHO, G = 2e-9, 1e-3, 1000.0, 9.81  # the sponge preset


def _pond_scene(name: str, width: float, base: float, thickness: float, depth: float,
                frames: int, porous: str) -> str:
    """A 2-D tank ``width`` m wide: a sponge block from ``base`` to ``base + thickness`` m
    across it (its extra ``porous`` keys, one per line), a pond ``depth`` m deep on it."""
    top = base + thickness
    return f"""
model = "fluid"
name = "{name}"
dim = 2
[fluid]
solver = "dfsph"
spacing = {SPACING}
viscosity = 1e-3
[container]
lower = [0.0, 0.0]
upper = [{width}, 0.5]
[[blocks]]
lower = [0.0, {top}]
upper = [{width}, {top + depth}]
[[porous]]
lower = [0.0, {base}]
upper = [{width}, {top}]
material = "sponge"
{porous}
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

    text = _pond_scene("pond-through-slab", WIDTH, BASE, SLAB, depth, frames,
                       "saturation = 1.0")
    world = build_scene(parse_scene(text, "pond").scene).world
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
        starts, frames = ((0.1,), 20) if quick else ((0.05, 0.1, 0.2), 20)
        expected = K * RHO * G / (MU * SLAB)
        rates, series, worst_books = [], [], 0.0
        for depth in starts:
            t, h, books = pond_depths(depth, frames)
            worst_books = max(worst_books, books)
            settled = t >= 0.15  # the pond's first 0.15 s: its pressure building up
            t, h = t[settled], h[settled]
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


SOAK_K, BLOCK, SOAK_WIDTH, PHI = 5e-10, 0.08, 0.05, 0.9


def soak_in(depth: float, seconds: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times (s), wetted depths L = held water / (ρ_w φ W) (m) and pond depths (m) of a
    dry block soaking under a pond ``depth`` m deep."""
    from motes.coupling import Wetting
    from motes.scene.build import build_scene
    from motes.scene.load import parse_scene

    frames = round(20 * seconds)
    # A dry 8 cm block of slow sponge (K = 5e-10 m², p_e = 1000 Pa) under the pond.
    text = _pond_scene("soak-in", SOAK_WIDTH, 0.0, BLOCK, depth, frames,
                       f"permeability = {SOAK_K}\nsuction = 1000.0")
    world = build_scene(parse_scene(text, "soak-in").scene).world
    particles = world.primary.particles  # type: ignore[attr-defined]
    body = next(c for c in world.couplings if isinstance(c, Wetting)).bodies[0]
    rows = []
    for _ in range(frames):
        world.advance_frame()
        held = body.water.sum() + body.buffer.sum() + body.drip.sum()
        pond = particles.mass[particles.position[:, 1] > BLOCK].sum() / (RHO * SOAK_WIDTH)
        rows.append((world.t, held / (RHO * PHI * SOAK_WIDTH), pond))
    t, wetted, pond = np.array(rows).T
    keep = (wetted >= 0.01) & (wetted <= BLOCK - 0.01)  # the front inside the block
    return t[keep], wetted[keep], pond[keep]


def green_ampt(t: np.ndarray, pond: np.ndarray, start: float, suction: float
               ) -> np.ndarray:
    """The wet front's depth by Green & Ampt (1911), ``dL/dt = (K_s/φ)(h(t) + h_f + L)/L``
    (``K_s = K ρ_w g/μ``; ``h`` the pond's depth, interpolated), from ``start`` m at t[0]."""
    from scipy.integrate import solve_ivp

    ks = SOAK_K * RHO * G / MU

    def rate(time: float, front: np.ndarray) -> np.ndarray:
        return np.asarray(ks / PHI * (np.interp(time, t, pond) + suction + front) / front)

    return np.asarray(solve_ivp(rate, (t[0], t[-1]), [start], t_eval=t, rtol=1e-8).y[0])


class GreenAmptSoakIn(ValidationCase):
    name = "soak-in-green-ampt"
    title = "A dry block under a pond soaks in faster the deeper the pond, as Green–Ampt says"
    reference = "dL/dt = (K_s/φ)(h + h_f + L)/L with K_s from the material, one h_f for all"
    source = "Green & Ampt (1911); Darcy's law at the wet front (Bear 1972, §9)"
    band: ClassVar[float] = 0.5 * SPACING
    """rms of the wet front's depth, m: half a sample (the front is resolved to one);
    chosen after one exploratory run of the four depths."""

    def run(self, quick: bool) -> Outcome:
        from scipy.optimize import least_squares

        depths, seconds = ((0.1, 0.4), 1.0) if quick else ((0.05, 0.1, 0.2, 0.4), 2.0)
        runs = [soak_in(depth, seconds) for depth in depths]

        def misfit(suction: float, head: bool) -> np.ndarray:
            return np.concatenate([green_ampt(t, pond if head else 0 * pond, wet[0], suction)
                                   - wet for t, wet, pond in runs])

        fits = {head: least_squares(lambda p, h=head: misfit(p[0], h), [0.03]).x[0]
                for head in (True, False)}
        rms = {head: float(np.sqrt(np.mean(misfit(fits[head], head) ** 2)))
               for head in (True, False)}
        series = []
        for depth, (t, wet, pond) in zip(depths, runs, strict=True):
            series.append(Series.of(f"h₀ = {depth * 100:.0f} cm", t, wet * 100, "points"))
            series.append(Series.of("Green–Ampt" if depth == depths[0] else "_ga", t,
                                    green_ampt(t, pond, wet[0], fits[True]) * 100, "dashed"))
        return Outcome(
            measured=rms[True], expected=0.0, tolerance=f"rms ≤ {self.band * 1000:.1f} mm, "
            "and the fit without the pond's head ≥ 3× worse",
            passed=rms[True] <= self.band and rms[False] >= 3 * rms[True] and fits[True] > 0,
            summary=f"one front suction h_f = {fits[True] * 100:.2f} cm for all depths "
            f"(p_e/4ρg = {1000 / (4 * RHO * G) * 100:.2f} cm): rms {rms[True] * 1000:.2f} mm; "
            f"without the pond's head (h_f {fits[False] * 100:.1f} cm) {rms[False] * 1000:.1f}"
            f" mm; depths {', '.join(f'{d * 100:.0f}' for d in depths)} cm",
            figure=Figure("t (s)", "wet front depth L (cm)", series))
