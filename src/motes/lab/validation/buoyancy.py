"""Archimedes in ``float-2d``: a slab that floats, one that hovers, one that sinks.

* A 2:1 slab of density ratio s floats at draft s·H (Archimedes; REFERENCES §7.3: the 2:1
  slab is upright-stable where a cube at s = 0.5 is not): judged in a 2 m tank at H = 10
  spacings, shown in 1 and 4 m tanks and at H = 5 and 20.
* A body of the water's own density, let go under water, stays where it is: its weight
  and its buoyancy cancel (Archimedes). The check is its drift from where it was let go
  (the issue's), with the ring of water round it beside it: the pool is at rest since
  the samples carry hydrostatic pressure (before, it turned over for seconds, and the
  body went with it).
* A slab twice as dense as water sinks and comes to rest on the floor (Archimedes: its
  weight exceeds its buoyancy; at rest the floor carries the difference). At rest means
  still: its height steady and it neither sinks nor rises (the issue's "without jitter").
"""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

if TYPE_CHECKING:
    from numpy.typing import NDArray

__all__ = ["ArchimedesSlab", "HeavySlabRests", "NeutralBuoyancy", "slab_drafts"]

SLAB_HEIGHT, SLAB_WIDTH = 0.1, 0.2


def slab_drafts(ratio: float, *, spacing: float = 0.01, depth: float = 0.5, tank: float = 1.0,
                frames: int = 120) -> tuple[NDArray[np.float64], ...]:
    """``float-2d``'s slab of density ratio ``ratio`` let go at rest at its draft, in the
    middle of a pool ``tank`` wide.

    It is let go with its bottom ``ratio · H`` under the still water: where it then settles
    is its own equilibrium (a wrong buoyancy moves it there within a heave period, ~0.4 s),
    and it bobs by ±1–5 % about it, where dropped onto the water from above it bobs by
    ±25 % for seconds (ν = 10⁻⁶ m²/s), which left a few seconds' mean ±5 % to chance.

    The draft d is the slab's submerged area over its width w, and the water level comes
    from mass conservation, not from the free surface (whose top row sits a third of a
    spacing below where the lattice put it): the fluid's area A = N·spacing² (DFSPH keeps
    the kernel's density at ρ0 to 1e-4, and a lattice reads ρ0 at its own spacing; the
    particles' SPH volumes m/ρ0 add up to 0.086 % less, which is the kernel's error, not
    room the water takes) and the submerged area fill the tank's width W to a level h. A
    rectangle of height H tilted by θ with its centre at y_c has its bottom's mid-point at
    ``y_b = y_c − H cos θ / 2`` and under the level h the area ``w d`` with
    ``d = (h − y_b)/cos θ``; with ``A + w d = W h``, ``d = (A − W y_b)/(W cos θ − w)``.
    The tank's side walls bias that level: the water's outer columns sit 0.13 spacing
    nearer to them than half a spacing (measured in the resting pool), so the water is
    spread wider than W and stands lower, by an amount ∝ depth/W. In a 0.5 m pool at 1 cm
    spacing the s = 0.25 slab (a draft of 2.5 spacings) reads +6.3 % in a 1 m tank, +2.1 %
    in 2 m and −0.4 % in 4 m (docs/rigid.md).

    Parameters
    ----------
    ratio : float
        The slab's density over the water's.
    spacing : float
        The particle spacing, m (the slab is 0.1 m tall: H = 0.1/spacing spacings).
    depth : float
        The pool's depth, m (``float-2d``'s is 0.5).
    tank : float
        The tank's width W, m (``float-2d``'s is 1).
    frames : int
        Frames of 1/30 s to run.

    Returns
    -------
    times, drafts, tilts : ndarray, shape (frames,)
        Each frame's time (s), draft (m) and tilt θ (rad).
    """
    from motes.scene.build import build_scene
    from motes.scene.load import load_scene

    centre = depth - ratio * SLAB_HEIGHT + SLAB_HEIGHT / 2
    built = build_scene(load_scene("float-2d", (
        f"bodies[0].density={1000 * ratio}", f"bodies[0].position=[{tank / 2},{centre}]",
        f"fluid.spacing={spacing}", f"container.upper=[{tank},1.0]",
        f"blocks[0].upper=[{tank},{depth}]")).scene)
    world, slab = built.world, built.world.models["bodies"]
    area = world.primary.particles.n * spacing**2  # type: ignore[attr-defined]
    times, drafts, tilts = np.empty(frames), np.empty(frames), np.empty(frames)
    for frame in range(frames):
        world.advance_frame()
        tilts[frame] = float(slab.orientation[0])  # type: ignore[attr-defined]
        cos = float(np.cos(tilts[frame]))
        bottom = float(slab.position[0, 1]) - SLAB_HEIGHT * cos / 2  # type: ignore[attr-defined]
        times[frame] = world.t
        drafts[frame] = (area - tank * bottom) / (tank * cos - SLAB_WIDTH)
    return times, drafts, tilts


class ArchimedesSlab(ValidationCase):
    """``float-2d``'s 0.2 × 0.1 m slab let go at rest at its draft (:func:`slab_drafts`);
    the draft's mean over the second half of 4 s.

    Judged: every ratio in a 0.5 m pool 2 m wide, at H = 10 spacings. The scene's own
    1 m tank halves the room the water has and doubles the side walls' bias on the level
    (:func:`slab_drafts`); the full run shows it, in 1, 2 and 4 m tanks. The full run also
    refines H = 5, 10, 20 in a 0.25 m pool 2 m wide (at 5 mm spacing the 100 rows of the
    0.5 m pool are beyond DFSPH's start-up, docs/rigid.md; the 50 of this one are not) and
    judges that the worst error over the ratios falls at each refinement (the issue's
    "closer at 20").
    """

    name = "archimedes-slab"
    title = "A floating 2:1 slab settles at the Archimedes draft s·H"
    reference = "draft = density ratio × height"
    source = "Archimedes (On Floating Bodies, I.5); REFERENCES §7.3 (2:1 slab upright-stable)"
    band: ClassVar[float] = 0.05
    """Relative band on the mean draft of every ratio at H = 10 spacings in the 2 m tank
    (the issue's 5 %); the other runs are shown, not judged."""
    ratios: ClassVar[tuple[float, ...]] = (0.25, 0.5, 0.75)
    judged: ClassVar[tuple[float, float, float]] = (0.5, 0.01, 2.0)
    """(pool depth, spacing, tank width) of the judged runs, m."""
    shown: ClassVar[tuple[tuple[float, float, float, tuple[float, ...]], ...]] = (
        (0.5, 0.01, 1.0, (0.25, 0.5, 0.75)), (0.5, 0.01, 4.0, (0.25,)),
        (0.25, 0.02, 2.0, (0.25, 0.5, 0.75)), (0.25, 0.01, 2.0, (0.25, 0.5, 0.75)),
        (0.25, 0.005, 2.0, (0.25, 0.5, 0.75)))
    """(depth, spacing, tank, ratios) of the full run's other runs; the 0.25 m pool's are the
    refinement."""

    def run(self, quick: bool) -> Outcome:
        frames = 90 if quick else 120
        runs = [(*self.judged, (0.5,) if quick else self.ratios)]
        if not quick:
            runs += list(self.shown)
        errors: dict[tuple[float, float, float, float], float] = {}
        series = []
        for depth, spacing, tank, ratios in runs:
            for ratio in ratios:
                times, drafts, _ = slab_drafts(ratio, spacing=spacing, depth=depth,
                                               tank=tank, frames=frames)
                errors[depth, spacing, tank, ratio] = float(
                    drafts[frames // 2:].mean() / (ratio * SLAB_HEIGHT) - 1.0)
                if quick:
                    series.append(Series.of(f"motes, s = {ratio}", times,
                                            drafts / SLAB_HEIGHT))
                    series.append(Series.of(f"s = {ratio}", [0, times[-1]], [ratio, ratio],
                                            "dashed"))
        judged = {key[3]: e for key, e in errors.items() if key[:3] == self.judged}
        worst = max(abs(e) for e in judged.values())
        refined = [max(abs(errors[0.25, s, w, r]) for r in self.ratios)
                   for d, s, w, _ in self.shown if d == 0.25] if not quick else []
        rows = [(f"s = {r}, pool {d} m deep, {w:g} m wide, H = {round(SLAB_HEIGHT / s)} "
                 "spacings", f"{e:+.1%}") for (d, s, w, r), e in errors.items()]
        if not quick:
            spacings = [s for d, s, w, _ in self.shown if d == 0.25]
            heights = [SLAB_HEIGHT / s for s in spacings]
            rows.append(("worst over the ratios, 0.25 m pool, H = "
                         + " → ".join(str(round(h)) for h in heights),
                         " → ".join(f"{e:.1%}" for e in refined)))
            series = [
                *(Series.of(f"s = {r}, 0.25 m pool, 2 m tank", heights,
                            [100 * errors[0.25, s, 2.0, r] for s in spacings])
                  for r in self.ratios),
                *(Series.of(f"0.5 m pool, {w:g} m tank", [10.0] * len(rs),
                            [100 * errors[0.5, 0.01, w, r] for r in rs], "points")
                  for w, rs in ((2.0, self.ratios), (1.0, self.ratios), (4.0, (0.25,)))),
                *(Series.of(label, [heights[0], heights[-1]], [v, v], "dashed")
                  for label, v in (("band +5 %", 5.0), ("band −5 %", -5.0)))]
        return Outcome(
            measured=worst, expected=0.0,
            tolerance=f"|d/(sH) − 1| ≤ {self.band:.0%} at H = 10 (2 m tank)"
                      + ("" if quick else "; the worst error falls with H = 5, 10, 20"),
            passed=worst <= self.band and all(b < a for a, b in itertools.pairwise(refined)),
            summary=", ".join(f"s = {r}: {e:+.1%}" for r, e in judged.items()),
            figure=Figure("t (s)", "draft / H", series) if quick else Figure(
                "H (spacings)", "mean draft / (s H) − 1 (%)", series, log_x=True),
            rows=rows)


class NeutralBuoyancy(ValidationCase):
    """``float-2d``'s slab at the water's density, held at mid-depth while the pool settles,
    then let go."""

    name = "neutral-buoyancy"
    title = "A body of the water's density, let go under water, stays where it is"
    reference = "drift = 0"
    source = "Archimedes (On Floating Bodies, I.7); the issue's 5 % of the body's height"
    band: ClassVar[float] = 0.05
    """Largest drift from where it is let go, in body heights, over the 3 s after (the
    issue's bound)."""

    def run(self, quick: bool) -> Outcome:
        from motes.scene.build import build_scene
        from motes.scene.load import load_scene

        # Let go at 3 s and watched for 3 s (quick: 1.5 and 1.5), the body 10 spacings
        # tall (at 5 its buoyancy is 1/H too large: it rises 28 % of its height past the
        # water in 3 s).
        release, frames = (1.5, 90) if quick else (3.0, 180)
        built = build_scene(load_scene("float-2d", (
            "bodies[0].density=1000", "bodies[0].position=[0.5,0.25]",
            f"bodies[0].release={release}")).scene)
        world, body = built.world, built.world.models["bodies"]
        fluid = world.primary.particles  # type: ignore[attr-defined]
        times, drift, water = [], [], []
        start = ring = None
        for _ in range(frames):
            world.advance_frame()
            if world.t < release - 1e-9:
                continue
            where = fluid.position[:fluid.n]
            if ring is None:
                start = body.position[0].copy()  # type: ignore[attr-defined]
                offset = np.abs(where - start)
                # The water within 3 cm of the body's faces.
                near = np.all(offset < [SLAB_WIDTH / 2 + 0.03, SLAB_HEIGHT / 2 + 0.03], axis=1)
                ring = fluid.id[:fluid.n][near].copy()
                level = float(where[near, 1].mean())
            around = np.isin(fluid.id[:fluid.n], ring)
            times.append(world.t - release)
            water.append(float(where[around, 1].mean()) - level)
            drift.append(float(body.position[0, 1] - start[1]))  # type: ignore[attr-defined,index]
        relative = np.array(drift) - np.array(water)
        worst = float(np.abs(drift).max()) / SLAB_HEIGHT
        return Outcome(
            measured=worst, expected=0.0, tolerance=f"≤ {self.band:.0%} of its height",
            passed=worst <= self.band,
            summary=(f"largest drift {worst:.1%} of its height "
                     f"({max(drift, key=abs) * 1000:+.1f} mm); the water round it moved "
                     f"{max(water, key=abs) * 1000:+.1f} mm, the body against it at most "
                     f"{np.abs(relative).max() * 1000:.1f} mm"),
            figure=Figure("t after release (s)", "rise (mm)", [
                Series.of("body", times, np.array(drift) * 1000),
                Series.of("the water round it", times, np.array(water) * 1000),
                Series.of("body − water", times, relative * 1000, "dashed")]))


class HeavySlabRests(ValidationCase):
    """``float-2d``'s slab at twice the water's density: it sinks and rests."""

    name = "heavy-slab-rests"
    title = "A slab twice as dense as water sinks and rests on the floor, still"
    reference = "at rest on the floor"
    source = "Archimedes (On Floating Bodies, I.7): denser than the water it sinks"
    band: ClassVar[float] = 0.01
    """Largest vertical speed over its last half second, m/s (with its height steady to a
    tenth of a spacing and its bottom within a spacing of the floor)."""

    def run(self, quick: bool) -> Outcome:
        from motes.scene.build import build_scene
        from motes.scene.load import load_scene

        spacing = 0.02 if quick else 0.01  # the slab 5 or 10 spacings tall
        built = build_scene(load_scene("float-2d", ("bodies[0].density=2000",
                                                    f"fluid.spacing={spacing}")).scene)
        world, body = built.world, built.world.models["bodies"]
        times, heights, speeds = [], [], []
        for _ in range(60):  # 2 s; it reaches the floor at about 0.8 s
            world.advance_frame()
            times.append(world.t)
            heights.append(float(body.position[0, 1]) - SLAB_HEIGHT / 2)  # type: ignore[attr-defined]
            speeds.append(abs(float(body.velocity[0, 1])))  # type: ignore[attr-defined]
        late = slice(45, None)
        bottom, speed = np.array(heights[late]), max(speeds[late])
        still = float(np.ptp(bottom)) < 0.1 * spacing and 0.0 <= bottom.min() < spacing
        return Outcome(
            measured=speed, expected=0.0, tolerance=f"≤ {self.band:g} m/s",
            passed=speed <= self.band and still,
            summary=(f"over 1.5–2 s its bottom at {bottom.mean() * 1000:.1f} mm, steady to "
                     f"{np.ptp(bottom) * 1000:.2f} mm; vertical speed ≤ {speed * 1000:.1f} mm/s"),
            figure=Figure("t (s)", "bottom above the floor (m)", [
                Series.of("motes", times, heights),
                Series.of("floor", [0, times[-1]], [0.0, 0.0], "dashed")]))
