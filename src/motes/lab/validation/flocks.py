"""Vicsek's transition: order at low noise, random headings at full noise.

Vicsek et al., "Novel type of phase transition in a system of self-driven particles",
Phys. Rev. Lett. 75, 1226 (1995): the polarisation ``v_a = |Σ vᵢ| / (N v)`` falls from 1
with the noise η, continuously, and at η = 2π (headings redrawn uniformly every step) it is
the mean length of the average of N random unit vectors, ``√π / (2√N)``.
"""

from __future__ import annotations

import itertools
from typing import ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

__all__ = ["VicsekTransition"]


def _mean_polarization(noise: float, steps: int, burn_in: int) -> float:
    from motes.boids import polarization
    from motes.scene.build import build_scene
    from motes.scene.load import load_scene

    built = build_scene(load_scene("vicsek", (f"noise={noise}", f"steps={steps}",
                                              "output_every=1")).scene)
    world, values = built.world, []
    for _ in range(steps):
        world.advance_frame()
        if world.steps > burn_in:
            values.append(polarization(world.primary.particles.velocity))  # type: ignore[attr-defined]
    return float(np.mean(values))


class VicsekTransition(ValidationCase):
    name = "vicsek-transition"
    title = "Vicsek's transition: ordered without noise, random headings at η = 2π"
    reference = "v_a = 1 at η = 0, √π/(2√N) at η = 2π, falling in between"
    source = "Vicsek et al., Phys. Rev. Lett. 75 (1995) 1226, Fig. 2"
    band: ClassVar[float] = 0.10
    """Relative band at η = 2π: 500 samples of v_a (σ ≈ 0.027 each) pin its mean to about
    ±0.0012, so 10 % is four standard errors."""

    def run(self, quick: bool) -> Outcome:
        count = 300  # the built-in scene's N (L = 7, ρ ≈ 6, v = 0.03, r = 1)
        noises = [0.0, 2.0, 4.0, 2 * np.pi] if quick else [0.0, 1.0, 2.0, 3.0, 4.0, 5.0,
                                                             2 * np.pi]
        values = [_mean_polarization(eta, 800, 300) for eta in noises]
        random_headings = np.sqrt(np.pi) / (2 * np.sqrt(count))
        falls = all(a > b for a, b in itertools.pairwise(values))
        full = values[-1] / random_headings - 1
        return Outcome(
            measured=values[-1], expected=float(random_headings),
            tolerance=f"±{self.band:.0%} at η = 2π; v_a(0) > 0.999; falling with η",
            passed=bool(abs(full) <= self.band and values[0] > 0.999 and falls),
            summary=f"N = {count}: v_a = " + ", ".join(
                f"{v:.3f} (η={eta:.2f})" for eta, v in zip(noises, values, strict=True)),
            figure=Figure("noise η", "polarisation v_a", [
                Series.of("motes", noises, values, "points"),
                Series.of("√π/(2√N)", [0, 2 * np.pi], [random_headings] * 2, "dashed")]))
