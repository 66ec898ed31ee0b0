"""Bodies in water that neither float nor stay up: Archimedes' limits of ``float-2d``.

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

from typing import ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

__all__ = ["HeavySlabRests", "NeutralBuoyancy"]

SLAB_HEIGHT, SLAB_WIDTH = 0.1, 0.2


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
