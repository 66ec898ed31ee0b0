"""The 2-D dam break against Martin & Moyce's measured surge front, and its refinement study.

Martin, J. C. & Moyce, W. J. (1952), "An experimental study of the collapse of liquid
columns on a rigid horizontal plane", Phil. Trans. R. Soc. Lond. A 244, 312–324, Fig. 3:
the front Z = x/a of a column of width a and height 2a (n² = 2) against T = t √(2g/a).
The points below were read off the figure (as tabulated in PySPH's
``examples/db_exp_data.py``), for their two column widths a = 2.25 in and 1.125 in.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.lab.study import Inline, StudyTable

__all__ = ["KOSHIZUKA_OKA_MPS", "MARTIN_MOYCE", "DamBreakStudy", "FrontCurve", "front_curve",
           "martin_moyce", "plot_study", "refinement_study", "run_dam_break", "study_json"]

MARTIN_MOYCE: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {
    "a = 2.25 in": ((0.832, 1.219, 1.997, 2.547, 3.345, 4.034),
                    (1.217, 1.474, 2.292, 2.995, 4.134, 4.944)),
    "a = 1.125 in": ((0.849, 1.212, 1.602, 2.283, 2.950, 3.598),
                     (1.245, 1.443, 1.884, 2.689, 3.728, 4.528)),
}
"""(T, Z) read from Martin & Moyce 1952, Fig. 3 (n² = 2)."""

KOSHIZUKA_OKA_MPS: tuple[tuple[float, ...], tuple[float, ...]] = (
    (0.000, 0.227, 0.416, 0.591, 0.778, 0.958, 1.095, 1.226, 1.381, 1.536, 1.684, 1.858,
     2.043, 2.278, 2.451, 2.604, 2.752, 2.943),
    (1.002, 1.019, 1.091, 1.205, 1.351, 1.512, 1.637, 1.771, 1.931, 2.100, 2.268, 2.480,
     2.707, 3.004, 3.251, 3.481, 3.700, 3.997))
"""(T, Z) of the MPS simulation of the same column (width L = 0.146 m, height 2L) in
Koshizuka, S. & Oka, Y. (1996), "Moving-particle semi-implicit method for fragmentation
of incompressible fluid", Nucl. Sci. Eng. 123, 421–434 (its surge-front figure), as
tabulated in PySPH's ``examples/db_exp_data.py``: another particle method's front, which
unlike the experiment has no gate to open."""

WIDTH = 0.146
"""The column width a of the built-in ``dam-break-2d`` scene, m."""


def martin_moyce(until: float = math.inf) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Both data sets merged and sorted by T, up to ``until``: (T, Z)."""
    points = sorted((t, z) for ts, zs in MARTIN_MOYCE.values()
                    for t, z in zip(ts, zs, strict=True) if t <= until)
    data = np.array(points, dtype=np.float64).reshape(-1, 2)
    return data[:, 0], data[:, 1]


@dataclass
class FrontCurve:
    """The simulated front of one run: T, Z per frame, and what it cost."""

    spacing: float
    solver: str
    particles: int
    T: NDArray[np.float64]
    Z: NDArray[np.float64]
    steps: int
    seconds: float
    caught: int = 0
    """Contacts the tank's safety-net box resolved: particles the boundary samples let
    reach a wall (it should be none)."""

    def at(self, T: NDArray[np.float64]) -> NDArray[np.float64]:
        """Z interpolated at the given T."""
        return np.interp(T, self.T, self.Z)

    def deviation(self, until: float = 3.0) -> NDArray[np.float64]:
        """``Z_sim / Z_measured − 1`` at every measured point with T ≤ ``until``."""
        T, Z = martin_moyce(until)
        return self.at(T) / Z - 1.0

    def deviation_from_mps(self, until: float = 3.0) -> NDArray[np.float64]:
        """``Z_sim / Z_MPS − 1`` at every point of Koshizuka & Oka's MPS curve, T ≤ ``until``."""
        times, fronts = (np.array(v) for v in KOSHIZUKA_OKA_MPS)
        keep = times <= until
        return self.at(times[keep]) / fronts[keep] - 1.0


def front_curve(resolution: int = 20, solver: str = "dfsph", until: float = 3.0,
                overrides: Sequence[str] = ()) -> FrontCurve:
    """Run the built-in ``dam-break-2d`` with ``a / resolution`` spacing up to T = ``until``."""
    from motes.particles import ParticleModel
    from motes.scene.build import build_scene
    from motes.scene.load import load_scene

    gravity = 9.81
    fps = 100.0
    duration = until / math.sqrt(2 * gravity / WIDTH)
    frames = max(1, math.ceil(duration * fps))
    loaded = load_scene("dam-break-2d", (f"fluid.spacing={WIDTH / resolution}",
                                         f"fluid.solver={solver}", f"simulation.fps={fps}",
                                         f"simulation.frames={frames}", *overrides))
    built = build_scene(loaded.scene)
    simulation = built.world
    fluid = simulation.primary
    assert isinstance(fluid, ParticleModel)
    particles = fluid.particles
    scale = math.sqrt(2 * gravity / WIDTH)
    T, Z = [0.0], [float(particles.position[:, 0].max()) / WIDTH]
    start = time.perf_counter()
    for _ in range(frames):
        simulation.advance_frame()
        T.append(simulation.t * scale)
        Z.append(float(particles.position[:, 0].max()) / WIDTH)
    # A fluid scene's only collider is the tank's safety net (scene/fluid/build.py).
    caught = sum(fluid.system.collider_contacts())
    return FrontCurve(spacing=WIDTH / resolution, solver=solver, particles=particles.n,
                      T=np.array(T), Z=np.array(Z), steps=simulation.steps,
                      seconds=time.perf_counter() - start, caught=caught)


def refinement_study(resolutions: Sequence[int] = (20, 40, 80), solver: str = "dfsph",
                     until: float = 3.0) -> list[FrontCurve]:
    """One :func:`front_curve` per resolution (a / spacing)."""
    return [front_curve(r, solver, until) for r in resolutions]


@dataclass(frozen=True)
class DamBreakStudy(Inline):
    """Front curves under refinement against Martin & Moyce."""

    curves: list[FrontCurve]
    solver: str
    until: float
    has_plot: ClassVar[bool] = True

    def to_json(self) -> dict[str, Any]:
        return study_json(self.curves, self.until)

    def tables(self) -> list[StudyTable]:
        """Deviation from the measured front at each measured time, per resolution."""
        T, Z = martin_moyce(self.until)
        runs = self.to_json()["runs"]
        return [StudyTable(
            title=f"dam-break-2d ({self.solver}): Z_motes / Z_measured − 1, a = {WIDTH} m",
            columns=["a / spacing", "particles",
                     *(f"T={t:.2f}\nZ={z:.2f}" for t, z in zip(T, Z, strict=True)), "wall s"],
            rows=[[str(run["resolution"]), str(run["particles"]),
                   *(f"{d:+.1%}" for d in run["deviation"]), f"{run['seconds']:.1f}"]
                  for run in runs])]

    def plot(self, path: Path) -> None:
        plot_study(self.curves, path)


def run_dam_break(resolutions: Sequence[int] = (20, 40), solver: str = "dfsph",
                  until: float = 3.0) -> DamBreakStudy:
    """The refinement study as a lab study."""
    return DamBreakStudy(curves=refinement_study(resolutions, solver, until), solver=solver,
                         until=until)


def study_json(curves: Sequence[FrontCurve], until: float = 3.0) -> dict[str, Any]:
    """The study as plain data: per run its cost and deviations from the measurements."""
    T, Z = martin_moyce(until)
    return {"measured": {"T": T.tolist(), "Z": Z.tolist()},
            "runs": [{"solver": c.solver, "resolution": round(WIDTH / c.spacing),
                      "particles": c.particles, "steps": c.steps, "seconds": c.seconds,
                      "caught": c.caught, "Z_at_measured_T": c.at(T).tolist(),
                      "deviation": c.deviation(until).tolist()} for c in curves]}


def plot_study(curves: Sequence[FrontCurve], path: str | Path) -> None:
    """Z against T for every run over Martin & Moyce's points (PNG)."""
    from matplotlib.figure import Figure  # not pyplot: its backend is global

    figure = Figure(figsize=(6.4, 4.2), dpi=110)
    axes = figure.subplots()
    for label, (T, Z) in MARTIN_MOYCE.items():
        axes.plot(T, Z, "o", mfc="none", label=f"Martin & Moyce 1952, {label}")
    for curve in curves:
        axes.plot(curve.T, curve.Z, "-",
                  label=f"motes {curve.solver}, a/{round(WIDTH / curve.spacing)} "
                        f"({curve.particles} particles)")
    axes.set(xlabel="T = t √(2g/a)", ylabel="Z = front / a", xlim=(0, 3.2), ylim=(1, 4.2),
             title="2-D dam break: surge front")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path)
