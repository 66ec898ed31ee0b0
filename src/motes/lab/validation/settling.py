"""A disc settling at low Reynolds number between two walls: Faxén's drag.

A cylinder of radius a moving at U along the midplane of a channel of walls a distance
2l apart, in a fluid of viscosity μ at Re ≪ 1, feels the drag per unit length (Faxén 1946,
as given by Happel & Brenner, *Low Reynolds Number Hydrodynamics* (1965))::

    F = 4 π μ U / K,   K = ln(l/a) − 0.9157 + 1.7244 (a/l)² − 1.7302 (a/l)⁴.

Settling under its weight less its buoyancy, (ρ_s − ρ_f) g π a², it reaches
``U = (ρ_s − ρ_f) g a² K / (4 μ)``. motes' disc is a rigid body coupled both ways to DFSPH
with Monaghan's (2005) viscosity among the particles and Akinci et al.'s (2012) no-slip
friction on the disc and the walls (ν_b = ν).

The gauge: the fluid feels a tenth of g and the disc a weight that keeps its net force
(ρ_s − ρ_f) g π a². In an incompressible fluid a uniform body force is balanced by a
hydrostatic pressure exactly (and the disc's buoyancy is that pressure's push), so the
motion is the same; only the pressure's level changes. It matters to SPH: under a
pressure p the symmetric pressure force pulls every particle back towards the lattice it
sits in with a stiffness that grows with p, and in creeping flow, whose viscous stresses
(μ U / a ≈ 20 Pa here) are far below the full hydrostatic pressure at the disc
(ρ g · 0.12 m ≈ 1.2 kPa), the lattice then holds like a solid: under full g the disc
sank at 37 mm/s and stalled to 4 mm/s within a second (WCSPH: 2.6 mm/s). With a tenth of
g (120 Pa) it slips through at Faxén's speed. This is a limit of SPH's particles, not
of the coupling, and docs/rigid.md keeps the full-g numbers.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase, relative_error

__all__ = ["TerminalVelocity", "faxen_velocity"]

GRAVITY = 9.81


def faxen_velocity(radius: float, half_width: float, excess_density: float,
                   viscosity: float) -> float:
    """Faxén's settling speed of a cylinder midway between plates, m/s.

    Parameters
    ----------
    radius : float
        a, m.
    half_width : float
        l, from the cylinder's axis to each wall, m.
    excess_density : float
        ρ_s − ρ_f, kg/m³.
    viscosity : float
        Dynamic viscosity μ, Pa s.
    """
    ratio = radius / half_width
    k = np.log(1.0 / ratio) - 0.9157 + 1.7244 * ratio**2 - 1.7302 * ratio**4
    return float(excess_density * GRAVITY * radius**2 * k / (4.0 * viscosity))


def _speed(times: np.ndarray, depths: np.ndarray, start: float, end: float) -> float:
    """The least-squares slope of depth against time over ``start ≤ t ≤ end``, m/s."""
    window = (times >= start - 1e-9) & (times <= end + 1e-9)
    return float(np.polyfit(times[window], depths[window], 1)[0])


class TerminalVelocity(ValidationCase):
    """A disc 1.5 × the water's density settling midway in a channel 10 radii wide."""

    name = "terminal-velocity"
    title = "A disc settling between walls at Re ≈ 0.04 sinks at Faxén's speed"
    reference = "U = (ρ_s − ρ_f) g a² K / (4 μ), K = ln(l/a) − 0.9157 + 1.7244 (a/l)² − …"
    source = ("Faxén (1946), in Happel & Brenner, Low Reynolds Number Hydrodynamics (1965); "
              "Stokes drag with the walls' correction")
    band: ClassVar[float] = 0.15
    """|U/U_Faxén − 1| of the mean settling speed (the issue's 15 %)."""
    radius: ClassVar[float] = 0.02
    width: ClassVar[float] = 0.2
    ratio: ClassVar[float] = 1.5
    viscosity: ClassVar[float] = 0.02
    """ν of the fluid and of its friction on the disc and the walls, m²/s."""
    fluid_gravity: ClassVar[float] = 0.1
    """The share of g the fluid feels (the module's gauge)."""
    release: ClassVar[float] = 0.3
    """When the disc is let go (the pool settles onto its pressure first), s."""
    settle: ClassVar[float] = 0.5
    """How long after release the mean starts: 25 viscous times a²/ν, past the start-up."""

    def run(self, quick: bool) -> Outcome:
        # Quick: DFSPH, 3 spacings to the radius, over 2 s (50 s here; at 4 spacings 80 s,
        # +8.8 %). Full: DFSPH at 4 and 5 spacings (4 and 3 s) and WCSPH at 4 (3 s); each
        # must be within the band.
        runs = [("dfsph", self.radius / 3, 2.0)] if quick else [
            ("dfsph", 0.005, 4.0), ("dfsph", 0.004, 3.0), ("wcsph", 0.005, 3.0)]
        expected = faxen_velocity(self.radius, self.width / 2, 1000.0 * (self.ratio - 1),
                                  1000.0 * self.viscosity)
        series, rows, speeds = [], [], []
        for solver, spacing, duration in runs:
            times, depths = self._settle(solver, spacing, duration)
            speed = _speed(times, depths, self.release + self.settle, duration)
            speeds.append(speed)
            # Second by second, for the drift a mean would hide.
            seconds = [_speed(times, depths, a, a + 1) for a in range(1, round(duration))]
            label = f"{solver.upper()}, a = {self.radius / spacing:g} spacings"
            rows.append((label, f"{speed * 1000:.2f} mm/s ({relative_error(speed, expected):+.1%}"
                         "); second by second from 1 s: " + ", ".join(
                             f"{v * 1000:.1f}" for v in seconds) + " mm/s"))
            series.append(Series.of(label, times, depths * 1000))
        headline = speeds[1] if len(speeds) > 1 else speeds[0]  # DFSPH, finest
        # Faxén's slope through the headline run where its mean starts.
        start = self.release + self.settle
        shown = series[min(1, len(series) - 1)]
        anchor = float(np.interp(start, shown.x, shown.y))
        t = np.array([start, max(r[2] for r in runs)])
        series.append(Series.of("Faxén's speed", t, anchor + (t - start) * expected * 1000,
                                "dashed"))
        error = relative_error(headline, expected)
        worst = max(abs(relative_error(v, expected)) for v in speeds)
        reynolds = 2 * self.radius * expected / self.viscosity
        return Outcome(
            measured=headline, expected=expected, tolerance=f"±{self.band:.0%} (every run)",
            passed=worst <= self.band,
            summary=(f"mean settling speed {headline * 1000:.2f} mm/s against Faxén's "
                     f"{expected * 1000:.2f} mm/s ({error:+.1%}; worst run "
                     f"{worst:.1%}), Re = {reynolds:.3f}"),
            figure=Figure("t (s)", "sunk (mm)", series), rows=rows)

    def _settle(self, solver: str, spacing: float, duration: float,
                ) -> tuple[np.ndarray, np.ndarray]:
        """Times (s) and how far the disc has sunk since it was let go (m), every frame."""
        from motes.scene.build import build_scene
        from motes.scene.load import scene

        depth, start = 0.5, 0.38  # water 0.5 m deep; the disc 0.12 m under its surface
        fps = 50
        loaded = scene(
            "fluid", name="terminal-velocity", dim=2,
            gravity=[0.0, -GRAVITY * self.fluid_gravity],
            fluid={"solver": solver, "spacing": spacing, "viscosity": self.viscosity,
                   "boundary_viscosity": self.viscosity},
            container={"lower": [0.0, 0.0], "upper": [self.width, depth + 0.05]},
            blocks=[{"lower": [0.0, 0.0], "upper": [self.width, depth]}],
            bodies=[{"name": "disc", "shape": "sphere", "radius": self.radius,
                     "density": 1000.0 * self.ratio, "position": [self.width / 2, start],
                     "release": self.release}],
            simulation={"fps": fps, "frames": round(duration * fps), "max_step": 1e-3})
        built = build_scene(loaded.scene)
        world, disc = built.world, built.world.models["bodies"]
        # The gauge: the disc's weight less the buoyancy of a tenth of g is its weight
        # less the buoyancy of the whole of g.
        net = GRAVITY * ((self.ratio - 1) + self.fluid_gravity) / self.ratio
        disc.gravity = np.array([0.0, -net])  # type: ignore[attr-defined]
        times, depths = [], []
        for _ in range(round(duration * fps)):
            world.advance_frame()
            times.append(world.t)
            depths.append(start - float(disc.position[0, 1]))  # type: ignore[attr-defined]
        return np.array(times), np.array(depths)
