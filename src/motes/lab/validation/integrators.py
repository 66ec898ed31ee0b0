"""Integrator cases: convergence orders, Euler's stability limits, Kepler's invariants.

The references are theorems, not measurements: a one-step method of order p has a global
error O(hᵖ) (Hairer, Nørsett & Wanner, *Solving ODEs I*, 1993, Thm. II.3.6); explicit
Euler on x' = −kx multiplies x by 1 − hk each step, so it oscillates for h > 1/k and
diverges for h > 2/k (the lecture's slides on stability); and energy and angular momentum
are invariants of the Kepler flow — a symplectic method keeps the energy error bounded and,
being a composition of exact flows of the kinetic and potential parts, conserves angular
momentum to round-off (Hairer, Lubich & Wanner, *Geometric Numerical Integration*, 2006,
§I.2 and §IV.1).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

__all__ = ["EulerOrder", "EulerStability", "KeplerInvariants", "MidpointOrder", "RK4Order"]


class _Order(ValidationCase):
    """Fitted order of one method on the harmonic oscillator against its theoretical order."""

    method: ClassVar[str]
    order: ClassVar[int]
    reference = "global error O(hᵖ) of an order-p method"
    source = "Hairer, Nørsett & Wanner, Solving ODEs I (1993), Thm. II.3.6"
    band: ClassVar[float] = 0.1
    """Half-width of the pass band on the fitted log–log slope (the four step sizes sit in
    the asymptotic range, where the slope is p to a few hundredths)."""

    def run(self, quick: bool) -> Outcome:
        from motes.lab.convergence import run_convergence

        result = run_convergence("oscillator", methods=[self.method]).methods[self.method]
        h, error = np.array(result.h), np.array(result.error)
        line = error[-1] * (h / h[-1]) ** self.order
        return Outcome(
            measured=result.order, expected=float(self.order), tolerance=f"±{self.band}",
            passed=abs(result.order - self.order) <= self.band,
            summary=f"x'' = −x to t = 10, h = {h[0]:.4g} … {h[-1]:.4g}",
            figure=Figure("step h", "error at t = 10", [
                Series.of(f"motes {self.method}", h, error, "points"),
                Series.of(f"slope {self.order}", h, line, "dashed")], log_x=True, log_y=True))


class EulerOrder(_Order):
    name = "euler-order"
    title = "Explicit Euler converges at first order"
    method, order = "euler", 1


class MidpointOrder(_Order):
    name = "midpoint-order"
    title = "The midpoint method converges at second order"
    method, order = "midpoint", 2


class RK4Order(_Order):
    name = "rk4-order"
    title = "Classical Runge–Kutta converges at fourth order"
    method, order = "rk4", 4


class EulerStability(ValidationCase):
    """Where explicit Euler starts to oscillate and to diverge on x' = −kx."""

    name = "euler-stability"
    title = "Explicit Euler on x' = −kx oscillates above h = 1/k, diverges above 2/k"
    reference = "amplification 1 − hk: zero at h = 1/k, −1 at h = 2/k"
    source = "the lecture (stability of explicit Euler); HNW Solving ODEs II, §IV.2"
    k: ClassVar[float] = 10.0
    band: ClassVar[float] = 1e-3
    """Relative band on each threshold (the study locates them by scan and bisection)."""

    def run(self, quick: bool) -> Outcome:
        from motes.lab.stability import run_stability

        euler = run_stability(self.k, methods=["euler"]).methods["euler"]
        oscillates = (euler.oscillates_above or np.inf) * self.k
        diverges = (euler.diverges_above or np.inf) * self.k
        ok = abs(oscillates - 1.0) <= self.band and abs(diverges / 2.0 - 1.0) <= self.band
        runs = euler.runs
        return Outcome(
            measured=diverges, expected=2.0, tolerance=f"±{self.band:.0e} relative (both)",
            passed=bool(ok), summary=f"k = {self.k}: oscillates above {oscillates:.5f}/k, "
                                     f"diverges above {diverges:.5f}/k",
            rows=[("oscillation threshold h·k", f"{oscillates:.6f} (reference 1)"),
                  ("divergence threshold h·k", f"{diverges:.6f} (reference 2)")],
            figure=Figure("h · k", "amplification x₁/x₀ of one step", [
                Series.of("motes euler", [r["h"] * self.k for r in runs],
                          [r["amplification"] for r in runs], "points"),
                Series.of("1 − hk", [0.0, 3.0], [1.0, -2.0], "dashed"),
                Series.of("−1 (divergence)", [0.0, 3.0], [-1.0, -1.0], "line")]))


class KeplerInvariants(ValidationCase):
    """Velocity Verlet on the e = 0.5 Kepler orbit: bounded energy error, exact L."""

    name = "kepler-invariants"
    title = "Verlet keeps Kepler's energy bounded and angular momentum to round-off"
    reference = "E and L are invariants of the Kepler flow"
    source = "Hairer, Lubich & Wanner, Geometric Numerical Integration (2006), §I.2"
    steps_per_orbit: ClassVar[int] = 100
    momentum_band: ClassVar[float] = 1e-12
    """Relative drift of L allowed (round-off over 10⁵ steps is ~1e-14)."""

    def run(self, quick: bool) -> Outcome:
        from motes.lab.problems import KeplerOrbit
        from motes.ode import integrate

        orbits = 100 if quick else 1000
        kepler = KeplerOrbit(eccentricity=0.5)
        period = 2.0 * np.pi
        result = integrate(kepler.rhs, kepler.initial_state(), (0.0, orbits * period),
                           dt=period / self.steps_per_orbit, method="verlet")
        energy = kepler.energy(result.y)
        momentum = kepler.angular_momentum(result.y)
        per_orbit = (np.abs(energy - energy[0]) / abs(energy[0]))[1:].reshape(
            orbits, self.steps_per_orbit).max(axis=1)
        drift = float(np.abs(momentum / momentum[0] - 1.0).max())
        tail = per_orbit[int(0.9 * orbits):].max()
        bounded = tail <= 1.1 * per_orbit[0]
        return Outcome(
            measured=drift, expected=0.0, tolerance=f"|ΔL/L| ≤ {self.momentum_band:.0e}, "
                                                    "energy error not growing",
            passed=bool(drift <= self.momentum_band and bounded),
            summary=f"{orbits} orbits, {self.steps_per_orbit} steps each",
            rows=[("max |ΔE/E| in the first orbit", f"{per_orbit[0]:.3e}"),
                  ("max |ΔE/E| in the last tenth", f"{tail:.3e}"),
                  ("max |ΔL/L|", f"{drift:.2e}")],
            figure=Figure("orbit", "max |ΔE/E| in the orbit", [
                Series.of("motes verlet", np.arange(1, orbits + 1), per_orbit),
                Series.of("first orbit's error", [1, orbits], [per_orbit[0]] * 2, "dashed")],
                log_y=True))
