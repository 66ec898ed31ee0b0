"""The lecture's rotation field, whose integral curves are circles, and each method on it.

``f(x, y) = (−y, x)``. Euler's step leaves every circle outward, so it spirals; midpoint
spirals slowly; RK4 keeps to the circle; symplectic methods stay bounded. The field is
the harmonic oscillator in disguise: with ``q = x`` and ``p = −y``, ``q̇ = p`` and
``ṗ = −q``, which is how the second-order methods are run on it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.lab.methods import fixed_step_stepper, lab_methods
from motes.lab.study import Inline, StudyTable
from motes.ode.integrate import integrate

__all__ = ["FieldStudy", "rotation_field", "run_field"]


def rotation_field(t: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
    """``f(x, y) = (−y, x)``."""
    return np.array([-y[1], y[0]])


def _oscillator_form(t: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([y[1], -y[0]])


@dataclass(kw_only=True)
class FieldStudy(Inline):
    """Trajectories of each method from (1, 0)."""

    dt: float
    t_end: float
    trajectories: dict[str, NDArray[np.float64]]

    def final_radius(self) -> dict[str, float]:
        """Distance from the origin at the end (exact: 1)."""
        return {name: float(np.hypot(*path[-1])) for name, path in self.trajectories.items()}

    def max_radius_error(self) -> dict[str, float]:
        """Largest ``|r − 1|`` along each trajectory."""
        return {
            name: float(np.max(np.abs(np.hypot(path[:, 0], path[:, 1]) - 1.0)))
            for name, path in self.trajectories.items()
        }

    has_plot: ClassVar[bool] = True

    def tables(self) -> list[StudyTable]:
        """Final radius and the worst radius error per method (exact: 1)."""
        final, worst = self.final_radius(), self.max_radius_error()
        turns = self.t_end / (2.0 * np.pi)
        return [StudyTable(
            title=f"Rotation field, h = {self.dt:g}, {turns:g} turns (exact radius 1)",
            columns=["method", "final radius", "max |r - 1|"],
            rows=[[name, f"{final[name]:.6f}", f"{worst[name]:.3e}"]
                  for name in self.trajectories])]

    def plot(self, path: Path) -> None:
        plot_field(self, path)

    def to_json(self) -> dict[str, Any]:
        return {
            "dt": self.dt, "t_end": self.t_end,
            "final_radius": self.final_radius(), "max_radius_error": self.max_radius_error(),
        }


def run_field(dt: float = 0.1, turns: float = 2.0, methods: list[str] | None = None) -> FieldStudy:
    """Integrate the rotation field from (1, 0) for ``turns`` revolutions with each method."""
    t_end = 2.0 * np.pi * turns
    trajectories: dict[str, NDArray[np.float64]] = {}
    for name in methods or lab_methods():
        stepper, _ = fixed_step_stepper(name)
        if stepper.second_order:
            result = integrate(_oscillator_form, [1.0, 0.0], (0.0, t_end), dt=dt, method=stepper)
            path = np.column_stack([result.y[:, 0], -result.y[:, 1]])
        else:
            result = integrate(rotation_field, [1.0, 0.0], (0.0, t_end), dt=dt, method=stepper)
            path = result.y
        trajectories[name] = path
    return FieldStudy(dt=dt, t_end=t_end, trajectories=trajectories)


def plot_field(study: FieldStudy, path: Path) -> None:
    """The vector field as arrows with every method's trajectory on it."""
    from motes.render.plots import figure

    with figure(path, size=(6.4, 6.4)) as (_fig, ax):
        grid = np.linspace(-2.0, 2.0, 17)
        gx, gy = np.meshgrid(grid, grid)
        ax.quiver(gx, gy, -gy, gx, color="0.75", angles="xy")
        circle = np.linspace(0, 2 * np.pi, 200)
        ax.plot(np.cos(circle), np.sin(circle), "k--", lw=1, label="exact")
        for name, trajectory in study.trajectories.items():
            ax.plot(trajectory[:, 0], trajectory[:, 1], lw=1.2, label=name)
        ax.set_aspect("equal")
        ax.set_xlim(-2.0, 2.0)
        ax.set_ylim(-2.0, 2.0)
        ax.set_title(f"f(x, y) = (-y, x), h = {study.dt:g}, t = {study.t_end:.3g}")
        ax.legend(fontsize=7, loc="upper right")
