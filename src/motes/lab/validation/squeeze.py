"""A saturated soft sponge squeezed between two plates gives up the volume it loses.

Water and the sponge's skeleton are both incompressible: pressed from volume V₀ to V, a
saturated sponge must release ``ρ_w (V₀ − V)`` of water, ``(1 − f)/φ`` of its pore water
at ``f = V / V₀`` (conservation of volume; the constant-porosity model's ``(1 − f)`` is
its limit φ → 1). motes presses a sponge's top face down by 40 % of its height over a
second with its bottom face held and gravity off (so nothing but the squeeze moves
water), holds it, and counts what seeped out; V is the convex hull of its nodes (not the
code's own cell volumes). Band ±10 % (the issue's), set before measuring.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

if TYPE_CHECKING:
    from motes.coupling import Squeezing
    from motes.particles import ParticleModel
    from motes.porous import PorousBody

__all__ = ["PressedSponge", "SqueezeRelease", "hull_volume", "pressed_sponge"]

SPACING = 0.01
STIFFNESS = 50.0
"""N/m per spring: E ≈ 5 kPa, a soft foam."""
STEP = 1.0 / 60.0


@dataclass
class PressedSponge:
    """A saturated sponge on a lattice of springs, its top face on a keyed plate.

    Attributes
    ----------
    body : PorousBody
        Its water (deforming, gravity off).
    nodes : ParticleModel
        Its nodes, stepped by backward Euler at 1/60 s.
    squeezing : Squeezing
        The coupling that carries its pores on the nodes.
    """

    body: PorousBody
    nodes: ParticleModel
    squeezing: Squeezing

    def run(self, until: float, t: float = 0.0) -> tuple[float, float]:
        """Step from ``t`` to ``until``, s; what seeps out falls away at once (there is no
        fluid to drip into). Returns the time and the water that left, kg (kg/m in 2-D)."""
        left = 0.0
        while t < until - 1e-9:
            self.squeezing.publish(t)
            self.nodes.step(t, STEP)
            self.body.transport(STEP)
            left += float(self.body.drip.sum())
            self.body.drip[:] = 0.0
            t += STEP
        self.squeezing.publish(t)
        return t, left


def pressed_sponge(dim: int, squeeze: float, pores: str = "skeleton") -> PressedSponge:
    """A 2-D (10 × 6 samples) or 3-D (6 × 6 × 5) saturated sponge whose top face is pressed
    down by ``squeeze`` of its height over 1 s, held until 1.6 s and let go by 2.6 s; its
    pores follow its volume by ``pores`` (:class:`motes.coupling.Squeezing`)."""
    from motes.coupling import Squeezing
    from motes.forces import DampedSprings
    from motes.geometry.keyframes import Keyframes
    from motes.particles import ParticleModel, ParticleSystem
    from motes.particles.pins import MovingPins
    from motes.porous import MATERIALS, PorousBody, PorousModel
    from motes.porous.lattice import lattice_springs
    from motes.sph import fluid_block
    from motes.state import FieldSpec, Particles

    upper = [0.1, 0.06] if dim == 2 else [0.06, 0.06, 0.05]
    position = fluid_block(np.zeros(dim), upper, SPACING)
    material = MATERIALS["sponge"]
    body = PorousBody(position=position, spacing=SPACING, material=material,
                      gravity=np.zeros(dim), initial_saturation=1.0, deforming=True,
                      squeeze_modulus=STIFFNESS / SPACING)
    height = position[:, -1]
    bottom, top = height == height.min(), height == height.max()
    particles = Particles(dim, capacity=body.n, fields={"pinned": FieldSpec(default=0.0)})
    particles.add(position, None, material.solid_density * body.volume + body.water,
                  pinned=(bottom | top).astype(float))
    springs = DampedSprings.from_positions(lattice_springs(position, SPACING), position,
                                           stiffness=STIFFNESS, damping=0.05)
    down = np.zeros(dim)
    down[-1] = -squeeze * (height.max() - height.min())
    rest, down_ = [0.0] * dim, [float(v) for v in down]
    keys = Keyframes([(0.0, rest), (1.0, down_), (1.6, down_), (2.6, rest)])
    held = np.flatnonzero(top)
    system = ParticleSystem(particles=particles, forces=[springs],
                            projections=[MovingPins(held, position[held].copy(), keys)])
    nodes = ParticleModel(system, "backward_euler", STEP, name="sponge")
    return PressedSponge(body, nodes, Squeezing(PorousModel([body]), 0, nodes, name="sponge",
                                                pores=pores))


def hull_volume(points: np.ndarray) -> float:
    """The convex hull's volume (area in 2-D) of ``points`` (n, dim)."""
    from scipy.spatial import ConvexHull

    return float(ConvexHull(points).volume)


class SqueezeRelease(ValidationCase):
    name = "squeeze-release"
    title = "A saturated soft sponge pressed to a fraction f of its volume releases ρ_w ΔV"
    reference = ("released = ρ_w (V₀ − V) = (1 − f)/φ of the pore water (skeleton kept), "
                 "(1 − f) (pores a fixed share)")
    source = "incompressible water and skeleton (REFERENCES §8; Lenaerts et al. 2008)"
    band: ClassVar[float] = 0.10
    squeeze: ClassVar[float] = 0.4

    def run(self, quick: bool) -> Outcome:
        runs = ([(2, "skeleton"), (2, "proportional")] if quick else
                [(d, p) for p in ("skeleton", "proportional") for d in (2, 3)])
        fractions, released, expected = [], [], []
        for dim, model in runs:
            sponge = pressed_sponge(dim, self.squeeze, model)
            pores = sponge.body.total_water()  # saturated: all of it in the pores
            start = hull_volume(sponge.nodes.particles.position)
            _, left = sponge.run(1.6)
            f = hull_volume(sponge.nodes.particles.position) / start
            fractions.append(f)
            released.append(left / pores)
            phi = sponge.body.material.porosity if model == "skeleton" else 1.0
            expected.append((1.0 - f) / phi)
        errors = [r / e - 1.0 for r, e in zip(released, expected, strict=True)]
        worst = max(errors, key=abs)
        return Outcome(
            measured=worst, expected=0.0,
            tolerance=f"±{self.band:.0%} of (1 − f)/φ (skeleton) or (1 − f) (proportional)",
            passed=abs(worst) <= self.band,
            summary=", ".join(f"{d}-D {m}: f = {f:.3f}, released {r:.4f} ({e:+.1%})"
                              for (d, m), f, r, e in zip(runs, fractions, released, errors,
                                                         strict=True)),
            figure=Figure("volume fraction f", "released / pore water", [
                Series.of("motes, skeleton", [f for (_, m), f in zip(runs, fractions,
                          strict=True) if m == "skeleton"],
                          [r for (_, m), r in zip(runs, released, strict=True)
                           if m == "skeleton"], "points"),
                Series.of("motes, proportional", [f for (_, m), f in zip(runs, fractions,
                          strict=True) if m == "proportional"],
                          [r for (_, m), r in zip(runs, released, strict=True)
                           if m == "proportional"], "points"),
                Series.of("(1 − f)/φ", [0.5, 1.0], [0.5 / 0.9, 0.0], "dashed"),
                Series.of("(1 − f), constant φ", [0.5, 1.0], [0.5, 0.0], "dashed")]))
