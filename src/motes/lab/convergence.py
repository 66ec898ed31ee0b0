"""Error against step size for every method, and the order fitted from the log–log slope."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from motes.lab.methods import fixed_step_stepper, lab_methods
from motes.lab.problems import PROBLEMS, HarmonicOscillator, KeplerOrbit
from motes.lab.study import Inline, StudyTable
from motes.ode.integrate import integrate

__all__ = ["ConvergenceStudy", "MethodConvergence", "fit_order", "run_convergence"]


def fit_order(step_sizes: np.ndarray, errors: np.ndarray) -> float:
    """Least-squares slope of ``log(error)`` against ``log(h)``."""
    slope, _ = np.polyfit(np.log(step_sizes), np.log(errors), 1)
    return float(slope)


@dataclass(kw_only=True)
class MethodConvergence:
    """One method's errors over the step sizes, with fitted and expected order."""

    h: list[float]
    error: list[float]
    nfev: list[int]
    order: float
    expected_order: int


@dataclass(kw_only=True)
class AdaptiveRun:
    """Work and accuracy of an adaptive method at a set of tolerances."""

    rtol: list[float]
    error: list[float]
    nfev: list[int]


@dataclass(kw_only=True)
class ConvergenceStudy(Inline):
    """Results of :func:`run_convergence`."""

    system: str
    t_end: float
    methods: dict[str, MethodConvergence]
    adaptive: dict[str, AdaptiveRun] = field(default_factory=dict)

    has_plot: ClassVar[bool] = True

    def tables(self) -> list[StudyTable]:
        """Error at each step size and the fitted order, per method; adaptive runs below."""
        steps = next(iter(self.methods.values())).h
        rows = [[name, str(result.expected_order), f"{result.order:.3f}",
                 *(f"{e:.3e}" for e in result.error)] for name, result in self.methods.items()]
        notes = [f"adaptive {name}: " + ", ".join(
            f"rtol={r:g}: error {e:.2e} in {n} evaluations"
            for r, e, n in zip(run.rtol, run.error, run.nfev, strict=True))
            for name, run in self.adaptive.items()]
        return [StudyTable(title=f"Convergence on the {self.system} (t = {self.t_end:.4g})",
                           columns=["method", "expected", "fitted order",
                                    *(f"error h={h:.3g}" for h in steps)],
                           rows=rows, notes=notes)]

    def plot(self, path: Path) -> None:
        plot_convergence(self, path)

    def to_json(self) -> dict[str, Any]:
        """The study as plain data (``{"methods": {"rk4": {"order": …}}}``)."""
        return {
            "system": self.system,
            "t_end": self.t_end,
            "methods": {name: vars(result) for name, result in self.methods.items()},
            "adaptive": {name: vars(result) for name, result in self.adaptive.items()},
        }


def run_convergence(
    system: str = "oscillator", methods: list[str] | None = None
) -> ConvergenceStudy:
    """Integrate a test problem at halving step sizes with every method.

    Parameters
    ----------
    system : {"oscillator", "kepler"}
        The harmonic oscillator (x0 = 1, v0 = 0, ω = 1, T = 10) or one Kepler orbit (e = 0.5).
    methods : list of str, optional
        Method names; all registered ones by default.
    """
    try:
        problem: HarmonicOscillator | KeplerOrbit = PROBLEMS[system]()
    except KeyError:
        raise ValueError(f"unknown system {system!r}; choose one of {sorted(PROBLEMS)}") from None
    y0 = problem.initial_state()
    results: dict[str, MethodConvergence] = {}
    for name in methods or lab_methods():
        stepper, expected = fixed_step_stepper(name)
        hs, errors, counts = [], [], []
        for steps in problem.steps:
            h = problem.t_end / steps
            solution = integrate(problem.rhs, y0, (0.0, problem.t_end), dt=h, method=stepper,
                                 save_every=steps)
            stepper.reset()
            hs.append(h)
            errors.append(problem.error(solution.y[-1]))
            counts.append(solution.nfev)
        results[name] = MethodConvergence(
            h=hs, error=errors, nfev=counts,
            order=fit_order(np.array(hs), np.array(errors)), expected_order=expected,
        )
    adaptive: dict[str, AdaptiveRun] = {}
    for name in ("rk45", "bs23"):
        if methods is not None and name not in methods:
            continue
        tolerances = [1e-4, 1e-6, 1e-8]
        runs = [
            integrate(problem.rhs, y0, (0.0, problem.t_end), method=name, rtol=tol, atol=tol * 1e-3)
            for tol in tolerances
        ]
        adaptive[name] = AdaptiveRun(
            rtol=tolerances,
            error=[problem.error(run.y[-1]) for run in runs],
            nfev=[run.nfev for run in runs],
        )
    return ConvergenceStudy(system=system, t_end=problem.t_end, methods=results, adaptive=adaptive)


def plot_convergence(study: ConvergenceStudy, path: Path) -> None:
    """Log–log plot of error against step size, one line per method."""
    from motes.render.plots import figure

    with figure(path, size=(6.4, 4.8)) as (_fig, ax):
        for name, result in study.methods.items():
            ax.loglog(result.h, result.error, "o-", label=f"{name} (order {result.order:.2f})")
        ax.set_xlabel("step size h")
        ax.set_ylabel(f"global error at t = {study.t_end:g}")
        ax.set_title(f"Convergence on the {study.system}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
