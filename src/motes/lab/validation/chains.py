"""A chain of rods hanging between two pins against the statics of a hanging chain.

A chain of N rigid links of length ℓ with equal masses m at its N − 1 free joints, hung
from two pins at one height a span D apart, rests where every joint balances: the links'
horizontal tension H is the same along the chain, and each joint's weight changes the
vertical tension by m g, so link k (k = 0 … N − 1, from the left pin) slopes at

    tan θ_k = c (k − (N − 1)/2),   c = m g / H,

with c fixed by the span, ``ℓ Σ_k cos θ_k = D``, and the sag (the lowest joint's depth
below the pins, N even) ``ℓ Σ_{k < N/2} |sin θ_k|`` (the discrete catenary: Routh,
*A Treatise on Analytical Statics*, 1891, §§ 443–444; its limit N → ∞ is the catenary
``y = a cosh(x/a)`` with ``N ℓ = 2 a sinh(D / 2a)``). motes runs the chain as Witkin's
constrained dynamics (rods and pins as hard constraints, ``[[constraints]]``), damped by
linear drag until it is at rest, and its sag must match to 0.1 % — the constraint solve's
drift feedback and the drag's last motion, set before measuring; the fit of the discrete
statics is exact, so this is the only error.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

__all__ = ["HangingChain", "catenary_sag", "chain_sag"]

G = 9.81


def chain_sag(links: int, length: float, span: float) -> float:
    """The sag of the discrete catenary, m: ``links`` (even) rods of ``length`` m between
    pins ``span`` m apart at one height, equal masses at the joints."""
    from scipy.optimize import brentq

    if links % 2 or not 0 < span < links * length:
        raise ValueError("need an even number of links and 0 < span < links × length")
    k = np.arange(links) - (links - 1) / 2

    def excess(c: float) -> float:
        return float(length * np.sum(1.0 / np.sqrt(1.0 + (c * k) ** 2)) - span)

    c = brentq(excess, 1e-12, 1e6, xtol=1e-15, rtol=1e-15)
    slope = c * k[: links // 2]
    return float(length * np.sum(np.abs(slope) / np.sqrt(1.0 + slope**2)))


def catenary_sag(chain: float, span: float) -> float:
    """The sag of the continuous catenary of length ``chain`` m between pins ``span`` m
    apart at one height, m."""
    from scipy.optimize import brentq

    a = brentq(lambda a: 2 * a * math.sinh(span / (2 * a)) - chain, span / 1400, 1e6 * span)
    return a * (math.cosh(span / (2 * a)) - 1.0)


def _scene(links: int, length: float, span: float, mass: float, drag: float) -> str:
    """Scene TOML: the chain laid as a V between the pins (both halves straight)."""
    half = links // 2
    depth = math.sqrt((half * length) ** 2 - (span / 2) ** 2)
    x = np.concatenate([np.linspace(0, span / 2, half + 1),
                        np.linspace(span / 2, span, half + 1)[1:]])
    y = -depth * (1 - np.abs(x - span / 2) / (span / 2))
    points = ", ".join(f"[{float(a)!r}, {float(b)!r}]" for a, b in zip(x, y, strict=True))
    pairs = ", ".join(f"[{k}, {k + 1}]" for k in range(links))
    return f"""
name = "hanging-chain"
dim = 2
[simulation]
method = "rk4"
dt = 1e-3
fps = 10
frames = 1
[[particles]]
kind = "points"
position = [{points}]
mass = {mass!r}
[[forces]]
type = "gravity"
acceleration = [0.0, {-G!r}]
[[forces]]
type = "drag"
coefficient = {drag!r}
[[constraints]]
type = "distance"
pairs = [{pairs}]
lengths = [{", ".join([repr(length)] * links)}]
[[constraints]]
type = "pin"
particle = 0
[[constraints]]
type = "pin"
particle = {links}
"""


class HangingChain(ValidationCase):
    name = "hanging-chain"
    title = "A chain of rods hung from two pins rests at the discrete catenary's sag"
    reference = "joint balance: tan θ_k = (mg/H)(k − (N−1)/2), ℓ Σ cos θ_k = D"
    source = "Routh, Analytical Statics (1891), §§443–444; the catenary as N → ∞"
    band: ClassVar[float] = 1e-3
    """Relative band on the sag (drift feedback and the drag's last motion)."""
    chain: ClassVar[float] = 2.0
    span: ClassVar[float] = 1.6

    def run(self, quick: bool) -> Outcome:
        from motes.scene.build import build_scene
        from motes.scene.load import parse_scene

        counts = (20,) if quick else (10, 20, 40)
        found, references = [], []
        for links in counts:
            length = self.chain / links
            mass = 0.1 / links  # a 100 g chain; the sag does not depend on it
            # Drag damps the slowest swing (ω ≈ √(g/sag) ≈ 4 rad/s) about critically.
            text = _scene(links, length, self.span, mass, drag=8.0 * mass)
            world = build_scene(parse_scene(text, self.name).scene).world
            for _ in range(30):  # 3 s
                world.advance_frame()
            y = world.primary.particles.position[:, 1]  # type: ignore[attr-defined]
            found.append(float(-y.min()))
            references.append(chain_sag(links, length, self.span))
        errors = [f / r - 1.0 for f, r in zip(found, references, strict=True)]
        worst = max(abs(e) for e in errors)
        continuous = catenary_sag(self.chain, self.span)
        return Outcome(
            measured=worst, expected=0.0, tolerance=f"|sag / reference − 1| ≤ {self.band:g}",
            passed=worst <= self.band,
            summary=", ".join(f"N = {n}: {f * 1000:.2f} mm ({e:+.1e})" for n, f, e in zip(
                counts, found, errors, strict=True)) + f"; catenary {continuous * 1000:.2f} mm",
            figure=Figure("links N", "sag (m)", [
                Series.of("motes", counts, found, "points"),
                Series.of("discrete catenary", counts, references, "dashed"),
                Series.of("catenary (N → ∞)", [counts[0], counts[-1]], [continuous] * 2,
                          "dashed")]))
