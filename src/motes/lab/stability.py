"""Stability of each method on the test equation x' = −kx (the lecture's Euler slide).

For a linear problem one step multiplies the state by an amplification factor
``R(hk)``. The lab measures ``R`` by taking one step with the real stepper, and finds
the step sizes where it turns negative (the solution starts to oscillate) and where
``|R|`` exceeds one (it diverges). For forward Euler ``R = 1 − hk``: it oscillates above
h = 1/k and diverges above h = 2/k. Second-order (symplectic) methods cannot take a
first-order equation; they are studied on ``x'' = −k² x``, where every method
oscillates and the question is only when it diverges.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from motes.lab.methods import fixed_step_stepper, lab_methods
from motes.lab.study import Inline, StudyTable
from motes.ode.base import Stepper
from motes.ode.integrate import FunctionSystem

__all__ = ["MethodStability", "StabilityStudy", "run_stability"]

BEHAVIOURS = ("monotone", "oscillates", "diverges")

_GROWTH_TOLERANCE = 1e-12
"""|R| must exceed 1 by this much to count as growth (round-off on the unit circle)."""


@dataclass(kw_only=True)
class MethodStability:
    """Stability of one method.

    Attributes
    ----------
    equation : str
        The test equation used.
    oscillates_above, diverges_above : float or None
        Smallest step size with oscillation / divergence (None: none up to ``h_max``).
    runs : list of dict
        ``{"h", "behaviour", "amplification", "x"}`` for each studied step size.
    """

    equation: str
    oscillates_above: float | None
    diverges_above: float | None
    runs: list[dict[str, Any]] = field(default_factory=list)


@dataclass(kw_only=True)
class StabilityStudy(Inline):
    """Results of :func:`run_stability`."""

    k: float
    methods: dict[str, MethodStability]

    has_plot: ClassVar[bool] = True

    def to_json(self) -> dict[str, Any]:
        return {"k": self.k, "methods": {name: vars(m) for name, m in self.methods.items()}}

    def tables(self) -> list[StudyTable]:
        """The limits per method, and how the runs at each step behaved."""
        k = self.k

        def limit(value: float | None) -> str:
            return "never" if value is None else f"{value:.5g} = {value * k:.4g}/k"

        limits = StudyTable(
            title=f"Stability on x' = -kx, k = {k:g} (1/k = {1 / k:.4g}, 2/k = {2 / k:.4g})",
            columns=["method", "test equation", "oscillates above h", "diverges above h"],
            rows=[[name, m.equation, limit(m.oscillates_above), limit(m.diverges_above)]
                  for name, m in self.methods.items()])
        short = {"monotone": "mono", "oscillates": "osc", "diverges": "DIV"}
        steps = next(iter(self.methods.values())).runs
        runs = StudyTable(
            title="Behaviour of runs at h (mono: decays monotonically, osc: oscillates)",
            columns=["method", *(f"{run['h'] * k:.2g}/k" for run in steps)],
            rows=[[name, *(short[r["behaviour"]] for r in m.runs)]
                  for name, m in self.methods.items()])
        return [limits, runs]

    def plot(self, path: Path) -> None:
        plot_stability(self, path)


def _amplification(stepper: Stepper, k: float, h: float) -> float:
    """Spectral radius (signed for scalars) of one step on the linear test equation."""
    if stepper.second_order:
        # x'' = −k² x: columns of the 2×2 step matrix from unit initial states.
        system = FunctionSystem(lambda t, y: np.array([y[1], -(k**2) * y[0]]), np.zeros(2))
        columns = []
        for unit in np.eye(2):
            stepper.reset()
            y_new, _ = stepper.step(system, 0.0, unit.copy(), h)
            columns.append(y_new.copy())
        return float(np.max(np.abs(np.linalg.eigvals(np.array(columns).T))))
    system = FunctionSystem(lambda t, y: -k * y, np.zeros(1))
    stepper.reset()
    y_new, _ = stepper.step(system, 0.0, np.ones(1), h)
    return float(y_new[0])


def _classify(stepper: Stepper, k: float, h: float, steps: int) -> tuple[str, float]:
    """Run ``steps`` steps from x = 1 and name what the solution does.

    A first-order solution diverges when ``|x|`` ends above its start. A second-order one
    always oscillates; it diverges when its amplitude ``√(x² + (v/k)²)`` ends at more than
    twice the largest value of the first quarter of the run (bounded symplectic
    oscillations wobble in amplitude but do not grow).
    """
    if stepper.second_order:
        system = FunctionSystem(lambda t, y: np.array([y[1], -(k**2) * y[0]]), np.zeros(2))
        y = np.array([1.0, 0.0])
    else:
        system = FunctionSystem(lambda t, y: -k * y, np.zeros(1))
        y = np.ones(1)
    stepper.reset()
    states = [y.copy()]
    for i in range(steps):
        y_new, _ = stepper.step(system, i * h, y, h)
        y = y_new.copy()
        states.append(y)
    values = np.array(states)
    x = values[:, 0]
    if stepper.second_order:
        amplitude = np.hypot(values[:, 0], values[:, 1] / k)
        grows = amplitude[-1] > 2.0 * amplitude[: steps // 4 + 1].max()
    else:
        grows = abs(x[-1]) > abs(x[0])
    if grows:
        return "diverges", float(x[-1])
    if np.any(np.diff(np.sign(x)) != 0):
        return "oscillates", float(x[-1])
    return "monotone", float(x[-1])


def _first_crossing(function: Any, h_max: float, samples: int = 600) -> float | None:
    """Smallest h in (0, h_max] with function(h) True, located by scan then bisection."""
    grid = np.linspace(h_max / samples, h_max, samples)
    flags = [function(h) for h in grid]
    if not any(flags):
        return None
    index = flags.index(True)
    if index == 0:
        return float(grid[0])
    lo, hi = float(grid[index - 1]), float(grid[index])
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if function(mid) else (mid, hi)
    return hi


def run_stability(
    k: float = 10.0,
    methods: list[str] | None = None,
    multiples: tuple[float, ...] = (0.5, 0.9, 1.1, 1.5, 1.9, 2.1, 2.5, 3.0),
    steps: int = 60,
) -> StabilityStudy:
    """Study every method on x' = −kx at step sizes ``multiples / k``.

    Parameters
    ----------
    k : float
        Decay rate, 1/s, > 0.
    methods : list of str, optional
        Method names; all registered ones by default.
    multiples : tuple of float
        Step sizes to classify, in units of 1/k.
    steps : int
        Steps per classification run.
    """
    if not k > 0:
        raise ValueError(f"k must be > 0, got {k}")
    h_max = 6.0 / k
    results: dict[str, MethodStability] = {}
    for name in methods or lab_methods():
        stepper, _ = fixed_step_stepper(name)
        if stepper.second_order:
            equation = "x'' = -k^2 x"
            oscillates_above = None
        else:
            equation = "x' = -k x"
            oscillates_above = _first_crossing(
                lambda h, s=stepper: _amplification(s, k, h) < 0.0, h_max
            )
        diverges_above = _first_crossing(
            lambda h, s=stepper: abs(_amplification(s, k, h)) > 1.0 + _GROWTH_TOLERANCE, h_max
        )
        runs = []
        for multiple in multiples:
            h = multiple / k
            behaviour, x_final = _classify(stepper, k, h, steps)
            runs.append({
                "h": h, "behaviour": behaviour,
                "amplification": _amplification(stepper, k, h), "x": x_final,
            })
        results[name] = MethodStability(
            equation=equation, oscillates_above=oscillates_above,
            diverges_above=diverges_above, runs=runs,
        )
    return StabilityStudy(k=k, methods=results)


def plot_stability(
    study: StabilityStudy, path: Path, methods: tuple[str, ...] = ("euler",)
) -> None:
    """Trajectories of x' = −kx for the chosen methods at each studied step size."""
    from motes.render.plots import figure

    k = study.k
    with figure(path, size=(7.5, 4.8)) as (_fig, ax):
        for name in methods:
            stepper, _ = fixed_step_stepper(name)
            for run in study.methods[name].runs:
                h = run["h"]
                system = FunctionSystem(lambda t, y: -k * y, np.zeros(1))
                y, xs = np.ones(1), [1.0]
                for i in range(12):
                    y_new, _ = stepper.step(system, i * h, y, h)
                    y = y_new.copy()
                    xs.append(float(y[0]))
                ax.plot(np.arange(13) * h * k, xs, "o-", ms=3,
                        label=f"{name} h={h * k:.1f}/k: {run['behaviour']}")
        t = np.linspace(0, 12 * max(r["h"] for r in study.methods[methods[0]].runs) * k, 400)
        ax.plot(t, np.exp(-t), "k--", label="exact e^(-kt)")
        ax.set_ylim(-3, 3)
        ax.set_xlabel("k t")
        ax.set_ylabel("x")
        ax.set_title(f"x' = -kx, k = {k:g}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
