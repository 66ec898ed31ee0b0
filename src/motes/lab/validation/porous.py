"""Porous-body cases: sorptivity, a ponded Darcy slab, capillary rise.

* **Sorptivity**: a dry horizontal sponge column fed from a water table at one end takes
  up ``I = s √t`` with the sorptivity ``s`` of the similarity solution of Richards'
  equation (:mod:`motes.lab.validation.imbibition`, solved with SciPy, not with motes'
  lattice) — the prefactor, not only the √t slope (Lucas 1918, Washburn 1921, Philip 1957).
* **Ponded slab**: a saturated sand slab of thickness L under water H deep, draining
  freely at its base, passes Darcy's flux ``q = K ρ g (H + L) / (μ L)`` (Darcy 1856; Bear,
  *Dynamics of Fluids in Porous Media*, 1972, §5.10). The slab runs from the held top
  row's centre (where the pond's pressure ρ g H acts) to the bottom face.
* **Capillary rise** (a discretisation check): an upright column above a water table
  stalls where suction balances gravity, at ``z = p_e/(2 ρ g)`` for S = 0.5 on the linear
  retention curve (Jurin's balance with the model's own retention curve — it checks the
  lattice reaches the equilibrium the continuum model has, not a measurement).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

if TYPE_CHECKING:
    from motes.porous import PorousBody

__all__ = ["CapillaryRise", "PondedSlab", "Sorptivity"]

SPACING, G = 0.005, 9.81


def _column(count: int, material_name: str, *, upright: bool, table: str = "first",
            head: float = 0.0) -> PorousBody:
    from motes.porous import MATERIALS, PorousBody

    position = np.zeros((count, 2))
    position[:, 1 if upright else 0] = np.arange(count) * SPACING
    reservoir = np.zeros(count, dtype=bool)
    reservoir[0 if table == "first" else -1] = True
    return PorousBody(position=position, spacing=SPACING, material=MATERIALS[material_name],
                      gravity=np.array([0.0, -G if upright else 0.0]), reservoir=reservoir,
                      reservoir_head=head, side_seepage=False)


class Sorptivity(ValidationCase):
    name = "sorptivity"
    title = "Horizontal imbibition takes up water as s √t with the similarity sorptivity"
    reference = "sorptivity s = φ √D₀ ∫ f dξ of −(ξ/2) f' = (fⁿ f')' (SciPy shooting)"
    source = "Philip, Soil Sci. 83 (1957) 345; Lucas (1918), Washburn (1921)"
    band: ClassVar[float] = 0.05
    """Relative band on the fitted slope of I against √t (5 mm samples, ≥ 20 across the
    wetted length after 1 s; the upwinded k_r smears the front by about a sample)."""

    def run(self, quick: bool) -> Outcome:
        from motes.lab.validation.imbibition import similarity_solution

        body = _column(300, "sponge", upright=False)
        m = body.material
        diffusivity = m.permeability * m.entry_suction / (m.water_viscosity * m.porosity)
        solution = similarity_solution(m.relative_permeability_exponent)
        expected = solution.sorptivity(m.porosity, diffusivity)
        seconds = 5.0 if quick else 20.0
        times, uptake = [], []
        dt = 0.01
        for step in range(1, round(seconds / dt) + 1):
            body.transport(dt)
            if step % 10 == 0 and step * dt >= 1.0:
                times.append(step * dt)
                # Water per unit cross-section, m: supplied kg/m over ρ_w d (2-D).
                uptake.append(body.supplied / (m.water_density * SPACING))
        t, taken = np.array(times), np.array(uptake)
        # I = s √t + b: the slope is the sorptivity; the offset b is the lattice's (the held
        # sample's face is half a spacing from its centre, where the continuum's S = 1 is).
        measured, offset = (float(v) for v in np.polyfit(np.sqrt(t), taken, 1))
        slope = float(np.polyfit(np.log(t), np.log(taken), 1)[0])
        front = solution.front * math.sqrt(diffusivity * t[-1])
        return Outcome(
            measured=measured, expected=expected, tolerance=f"±{self.band:.0%}",
            passed=abs(measured / expected - 1) <= self.band,
            summary=f"sponge column, {seconds:g} s: s = {measured * 1e3:.3f} mm/√s against "
                    f"{expected * 1e3:.3f}; log–log slope {slope:.3f}",
            rows=[("log–log slope of I(t)", f"{slope:.4f} (√t: 0.5)"),
                  ("offset b of I = s √t + b", f"{offset * 1e3:+.2f} mm = "
                                               f"{offset / SPACING:+.2f} spacings"),
                  ("front ξ_f (D₀ = 1)", f"{solution.front:.5f}"),
                  ("front position at the end", f"{front * 100:.1f} cm of "
                                                f"{300 * SPACING * 100:.0f} cm")],
            figure=Figure("√t (√s)", "water taken up per area I (mm)", [
                Series.of("motes", np.sqrt(t), taken * 1e3),
                Series.of("similarity solution s √t", np.sqrt(t), expected * np.sqrt(t) * 1e3,
                          "dashed")]))


class PondedSlab(ValidationCase):
    name = "ponded-darcy"
    title = "A ponded saturated slab drains at Darcy's flux K ρ g (H + L)/(μ L)"
    reference = "Darcy flux through a slab under a pond, free drainage below"
    source = "Darcy (1856); Bear, Dynamics of Fluids in Porous Media (1972), §5.10"
    band: ClassVar[float] = 0.02
    """Relative band on the flux once steady (the two-point flux is exact for a uniform
    saturated column; what is left is the unsteady remainder after 4 relaxation times,
    e^(−π²) ≈ 5e-5 of the slowest mode)."""
    count: ClassVar[int] = 8

    def run(self, quick: bool) -> Outcome:
        from motes.porous import MATERIALS

        m = MATERIALS["sponge"]
        length = (self.count - 0.5) * SPACING  # held row's centre to the bottom face
        # Pore pressure above the pores' own water is stored as buffered water (its head),
        # so the pressure diffuses in with D_p = ρ g K d / μ: run 4 of its times L²/D_p.
        relax = length**2 / (m.water_density * G * m.permeability * SPACING / m.water_viscosity)
        # Quick: H = 4 L only (tests/porous runs H = L).
        ponds = (4 * length,) if quick else (0.0, 0.5 * length, length, 2 * length,
                                             4 * length)
        rows, measured_q, expected_q = [], [], []
        for pond in ponds:
            body = _column(self.count, "sponge", upright=True, table="last",
                           head=m.water_density * G * pond)
            body.water[:] = body.capacity  # saturated from the start
            body.transport(4 * relax)
            before = body.drip.sum()
            body.transport(relax)
            # kg/s through one sample's face, per unit depth → m/s of water.
            q = (body.drip.sum() - before) / relax / (m.water_density * SPACING)
            darcy = m.permeability * m.water_density * G * (pond + length) / (
                m.water_viscosity * length)
            measured_q.append(q)
            expected_q.append(darcy)
            rows.append((f"H = {pond * 100:.2f} cm", f"q = {q:.4e} m/s, Darcy {darcy:.4e} "
                                                     f"({q / darcy - 1:+.2%})"))
        errors = [abs(a / b - 1) for a, b in zip(measured_q, expected_q, strict=True)]
        rows.append(("pressure relaxation time L²/D_p", f"{relax:.1f} s"))
        return Outcome(
            measured=max(errors), expected=0.0, tolerance=f"|q/q_Darcy − 1| ≤ {self.band:.0%}",
            passed=max(errors) <= self.band,
            summary=f"saturated sponge slab L = {length * 100:.2f} cm, ponds H/L = "
                    f"{', '.join(f'{p / length:g}' for p in ponds)}",
            rows=rows,
            figure=Figure("H / L", "flux q (mm/s)", [
                Series.of("motes", np.array(ponds) / length, np.array(measured_q) * 1e3,
                          "points"),
                Series.of("K ρ g (H + L)/(μ L)", np.array(ponds) / length,
                          np.array(expected_q) * 1e3, "dashed")]))


class CapillaryRise(ValidationCase):
    name = "capillary-rise"
    title = "Capillary rise stalls where suction balances gravity (discretisation check)"
    reference = "height p_e/(2 ρ g) of S = 0.5 on the linear retention curve"
    source = "Jurin's balance with the model's retention curve (Bear 1972, §9.3)"
    band: ClassVar[float] = 1.0
    """In samples: the wetted length is counted in whole samples."""

    def run(self, quick: bool) -> Outcome:
        body = _column(40, "sponge", upright=True)
        above = np.arange(body.n) > 0  # all but the water table
        seconds = 30.0
        body.transport(seconds / 2)
        half = np.count_nonzero((body.saturation >= 0.5) & above) * SPACING
        body.transport(seconds / 2)
        final = np.count_nonzero((body.saturation >= 0.5) & above) * SPACING
        predicted = body.material.rise_height() / 2
        heights = np.arange(body.n) * SPACING
        stalled = final - half <= SPACING
        return Outcome(
            measured=final, expected=predicted, tolerance=f"±{self.band:g} sample, stalled",
            passed=bool(stalled and abs(final - predicted) <= self.band * SPACING),
            summary=f"sponge column, {seconds:g} s: S ≥ 0.5 up to {final * 100:.1f} cm "
                    f"(at {seconds / 2:g} s: {half * 100:.1f} cm)",
            figure=Figure("height above the table (cm)", "saturation", [
                Series.of("motes", heights * 100, body.saturation),
                Series.of("equilibrium 1 − z/z_c", heights * 100,
                          np.clip(1 - heights / body.material.rise_height(), 0, 1), "dashed")]))
