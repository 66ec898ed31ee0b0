"""SPH cases: hydrostatic pressure, the dam break against MPS and experiment, Archimedes.

* A water column at rest presses on the floor with ρ g H (Pascal; any fluid-mechanics
  text). The bottom row carries the floor's load, so its pressure is the floor's.
* The 2-D dam break's surge front against Koshizuka & Oka's (1996) MPS solution of the same
  column (±5 %), and against Martin & Moyce's (1952) experiment, which every particle and
  grid method leads (its gate took time to open): that lead is a documented offset, so
  only its sign is checked, no point more than 5 % behind (docs/sph.md has the refinement
  table; the converged DFSPH front leads by up to +20.4 %).

Archimedes' floating slab is in :mod:`motes.lab.validation.buoyancy`.
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

if TYPE_CHECKING:
    from motes.lab.dam_break import FrontCurve

__all__ = ["DamBreakMPS", "DamBreakMartinMoyce", "Hydrostatic"]


class Hydrostatic(ValidationCase):
    """A 5 × 20 cm column at rest (DFSPH, 1 cm spacing): the bottom row's mean pressure."""

    name = "hydrostatic"
    title = "A column at rest presses on the floor with ρ g H"
    reference = "hydrostatic pressure ρ g H at the floor"
    source = "Pascal's law (e.g. Batchelor, An Introduction to Fluid Dynamics, §1.4)"
    band: ClassVar[float] = 0.05
    """Relative band on the late mean (the bottom row sits half a spacing above the floor
    and carries its load; the free surface's thin neighbourhoods shift the pressure by a
    fraction of a spacing's depth, 2.5 % of a 20-spacing column)."""
    spacing, width, height, rest, g = 0.01, 0.05, 0.2, 1000.0, 9.81

    def run(self, quick: bool) -> Outcome:
        from motes.forces import Gravity
        from motes.particles.system import ParticleSystem
        from motes.sph import DFSPH, SPHFluid, SPHStepper, container_samples, fluid_block
        from motes.state import Particles
        from motes.world.simulation import Simulation

        s, w, h = self.spacing, self.width, self.height
        walls = container_samples([0.0, 0.0], [w, 2 * h], s)
        probe = SPHFluid(spacing=s, dim=2)
        fluid = SPHFluid(spacing=s, dim=2, rest_density=self.rest, viscosity=5e-3,
                         boundary=walls, boundary_volume=np.full(len(walls), probe.lattice_volume),
                         gravity=(0.0, -self.g))
        block = fluid_block([0.0, 0.0], [w, h], s)
        particles = Particles(2, capacity=len(block))
        particles.add(block, None, fluid.particle_mass)
        system = ParticleSystem(particles=particles, forces=[Gravity(acceleration=(0.0, -self.g))])
        solver = DFSPH()
        simulation = Simulation(system=system, method=SPHStepper(fluid, solver, max_step=2e-3),
                                dt=1e-4, fps=20)
        pressures: list[float] = []
        solve = solver.density_solve

        def recorded(hood, velocity, dt):  # type: ignore[no-untyped-def]
            # Every step's solve, not only a frame's: DFSPH's single-step pressures scatter
            # round ρgH (a loosely converged Lagrange multiplier); their mean is the check.
            solve(hood, velocity, dt)
            bottom = particles.position[:, 1] < s
            pressures.append(float(solver.pressure[bottom].mean()))

        solver.density_solve = recorded  # type: ignore[method-assign]
        frames = 60 if quick else 200
        times, starts = [], []
        for _ in range(frames):
            simulation.advance_frame()
            times.append(simulation.t)
            starts.append(len(pressures))
        late = np.array(pressures[starts[frames // 2 - 1]:])
        expected = self.rest * self.g * h
        measured = float(late.mean())
        per_frame = [np.mean(pressures[a:b]) / expected
                     for a, b in zip([0, *starts[:-1]], starts, strict=True)]
        return Outcome(
            measured=measured, expected=expected, tolerance=f"±{self.band:.0%}",
            passed=abs(measured / expected - 1) <= self.band,
            summary=f"mean over {len(late)} steps from {frames / 40:g} s to "
                    f"{frames / 20:g} s: {measured / expected - 1:+.2%}",
            figure=Figure("t (s)", "bottom pressure / ρgH", [
                Series.of("motes dfsph (frame means)", times, per_frame),
                Series.of("ρ g H", [0, times[-1]], [1, 1], "dashed")]))


@functools.lru_cache(maxsize=8)
def _front(resolution: int, solver: str) -> FrontCurve:
    from motes.lab.dam_break import front_curve

    return front_curve(resolution=resolution, solver=solver, until=3.0)


def _resolutions(quick: bool) -> tuple[int, ...]:
    return (20,) if quick else (20, 40)


class DamBreakMPS(ValidationCase):
    name = "dam-break-mps"
    title = "Dam break: the surge front follows the MPS solution of the same column"
    reference = "Koshizuka & Oka's MPS surge front Z(T), T ≤ 3"
    source = "Koshizuka & Oka, Nucl. Sci. Eng. 123 (1996) 421–434"
    band: ClassVar[float] = 0.05
    """Relative band at every MPS point (the issue's ±5 %; two particle methods at
    comparable resolution)."""

    def run(self, quick: bool) -> Outcome:
        from motes.lab.dam_break import KOSHIZUKA_OKA_MPS

        curves = [_front(r, s) for r in _resolutions(quick) for s in ("dfsph", "wcsph")]
        worst = max(float(np.abs(c.deviation_from_mps()).max()) for c in curves)
        return Outcome(
            measured=worst, expected=0.0, tolerance=f"|Z/Z_MPS − 1| ≤ {self.band:.0%}",
            passed=worst <= self.band, summary="worst deviation over both solvers at "
                                               f"a/{'·'.join(map(str, _resolutions(quick)))}",
            rows=[(f"{c.solver} a/{round(0.146 / c.spacing)}",
                   f"worst {np.abs(c.deviation_from_mps()).max():.1%}, mean "
                   f"{c.deviation_from_mps().mean():+.1%}") for c in curves],
            figure=Figure("T = t √(2g/a)", "Z = front / a", [
                Series.of("Koshizuka & Oka MPS", *KOSHIZUKA_OKA_MPS, "points"),
                *(Series.of(f"motes {c.solver} a/{round(0.146 / c.spacing)}", c.T, c.Z)
                  for c in curves)]))


class DamBreakMartinMoyce(ValidationCase):
    name = "dam-break-martin-moyce"
    title = "Dam break against Martin & Moyce's experiment (a documented lead)"
    reference = "Martin & Moyce's measured surge front Z(T), T ≤ 3"
    source = "Martin & Moyce, Phil. Trans. R. Soc. A 244 (1952) 312–324, Fig. 3"
    lower: ClassVar[float] = -0.05
    """The lead over the experiment every simulation shows (its gate opened in finite
    time) is an offset, not a tolerance: no point more than 5 % behind; its size is
    reported (docs/sph.md)."""

    def run(self, quick: bool) -> Outcome:
        from motes.lab.dam_break import MARTIN_MOYCE

        curves = [_front(r, s) for r in _resolutions(quick) for s in ("dfsph", "wcsph")]
        deviations = np.concatenate([c.deviation() for c in curves])
        return Outcome(
            measured=float(deviations.mean()), expected=0.0,
            tolerance=f"every point ≥ {self.lower:+.0%} (a lead)",
            passed=bool(deviations.min() >= self.lower),
            summary=f"lead {deviations.min():+.1%} … {deviations.max():+.1%}",
            figure=Figure("T = t √(2g/a)", "Z = front / a", [
                *(Series.of(f"Martin & Moyce, {label}", T, Z, "points")
                  for label, (T, Z) in MARTIN_MOYCE.items()),
                *(Series.of(f"motes {c.solver} a/{round(0.146 / c.spacing)}", c.T, c.Z)
                  for c in curves)]))
