"""Stiff cloth across step sizes: where each integrator is stable, and what a second costs.

The lecture's "bigger steps, bigger error" meets stiffness: a cloth whose springs have
``k_s = 10⁴ N/m`` on half-gram nodes has a fastest mode of ``√(k/m) ≈ 10⁴ rad/s``, so an
explicit method must take steps of ~10⁻⁴ s; backward Euler (Baraff & Witkin 1998) takes
the frame step.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from motes.cloth import cloth_grid
from motes.forces import DampedSprings, Gravity
from motes.lab.study import Inline, StudyTable
from motes.particles.system import ParticleSystem
from motes.state import FieldSpec, Particles
from motes.world.simulation import Simulation, SimulationError

__all__ = ["StiffnessStudy", "hanging_cloth", "is_stable", "rest_lengths", "run_stiffness"]

METHODS = ("rk4", "verlet", "backward_euler")
STEPS = tuple(1.0 / (60 * 2**k) for k in range(8))
"""1/60 s down to 1/7680 s, halving."""


def hanging_cloth(counts: int = 12, stiffness: float = 1e4, mass: float = 5e-4,
                  spacing: float = 0.05, damping: float = 0.02) -> ParticleSystem:
    """A square cloth hanging from its two top corners, at rest length, under gravity."""
    grid = cloth_grid((counts, counts), spacing, np.array([0.0, 0.0, 1.0]), vertical=True)
    particles = Particles(3, capacity=grid.position.shape[0],
                          fields={"pinned": FieldSpec(default=0.0)})
    particles.add(grid.position, None, mass)
    particles.field("pinned")[[grid.index(0, -1), grid.index(-1, -1)]] = 1.0
    pairs = np.concatenate([grid.structural, grid.shear, grid.bend])
    springs = DampedSprings.from_positions(pairs, grid.position, stiffness=stiffness,
                                           damping=damping)
    return ParticleSystem(particles=particles,
                          forces=[Gravity(acceleration=(0.0, 0.0, -9.81)), springs])


@dataclass
class MethodStiffness:
    """One method over the step sizes."""

    runs: list[dict[str, Any]] = field(default_factory=list)

    @property
    def largest_stable(self) -> float | None:
        """Largest step at which the run stayed stable, s."""
        stable = [r["dt"] for r in self.runs if r["stable"]]
        return max(stable) if stable else None

    @property
    def cost_at_largest(self) -> float | None:
        """Wall seconds per simulated second at the largest stable step."""
        best = self.largest_stable
        return next((r["wall_per_second"] for r in self.runs if r["dt"] == best), None)


@dataclass
class StiffnessStudy(Inline):
    """Every method at every step size on one cloth."""

    stiffness: float
    counts: int
    duration: float
    methods: dict[str, MethodStiffness]

    has_plot: ClassVar[bool] = False

    def tables(self) -> list[StudyTable]:
        """Stable or not at every step, the largest stable step and its cost, per method."""
        steps = [r["dt"] for r in max(self.methods.values(), key=lambda m: len(m.runs)).runs]
        rows = []
        for name, result in self.methods.items():
            marks = {r["dt"]: ("ok" if r["stable"] else "BLOWS UP") for r in result.runs}
            best, cost = result.largest_stable, result.cost_at_largest
            rows.append([name, *(marks.get(dt, "-") for dt in steps),
                         "none" if best is None else f"{best:.3g} s",
                         "-" if cost is None else f"{cost:.3g}"])
        return [StudyTable(
            title=f"{self.counts}×{self.counts} cloth, k_s = {self.stiffness:g} N/m, 0.5 g "
                  f"nodes, {self.duration:g} s per run",
            columns=["method", *(f"1/{1 / dt:.0f} s" for dt in steps), "largest stable dt",
                     "wall s per simulated s"], rows=rows)]

    def plot(self, path: Path) -> None:
        raise ValueError("the stiffness study has no figure")

    def to_json(self) -> dict[str, Any]:
        return {"stiffness": self.stiffness, "counts": self.counts, "duration": self.duration,
                "methods": {name: {"largest_stable_dt": m.largest_stable,
                                   "wall_per_simulated_second": m.cost_at_largest,
                                   "runs": m.runs} for name, m in self.methods.items()}}


def rest_lengths(system: ParticleSystem) -> np.ndarray:
    """Lengths of the cloth's springs (its second force) in the current configuration."""
    springs = system.forces[1]
    assert isinstance(springs, DampedSprings)
    return springs.lengths(system.particles.position)


def is_stable(system: ParticleSystem, rest: np.ndarray) -> bool:
    """Finite, not flying apart: speeds under 20 m/s and no spring stretched by half."""
    position, velocity = system.particles.position, system.particles.velocity
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite(velocity))):
        return False
    springs = system.forces[1]
    assert isinstance(springs, DampedSprings)
    stretch = springs.lengths(position) / rest
    return bool(np.max(np.abs(velocity)) < 20.0 and np.max(np.abs(stretch - 1.0)) < 0.5)


def run_stiffness(stiffness: float = 1e4, counts: int = 12, duration: float = 0.5,
                  methods: Sequence[str] = METHODS, steps: Sequence[float] = STEPS,
                  budget: float = 20.0) -> StiffnessStudy:
    """Run the hanging cloth for ``duration`` s with each method at each step.

    A run is stopped (and counted unstable) when it blows up; steps that would cost more
    than ``budget`` wall seconds (extrapolated from a method's previous step size) are
    skipped once the method has been found stable.
    """
    results: dict[str, MethodStiffness] = {}
    for name in methods:
        record = MethodStiffness()
        for dt in sorted(steps, reverse=True):
            if record.largest_stable is not None:
                previous = record.runs[-1]["wall_per_second"] * duration
                if previous * record.runs[-1]["dt"] / dt > budget:
                    break
            system = hanging_cloth(counts, stiffness)
            rest = rest_lengths(system)
            frames = max(1, round(duration * 60))
            simulation = Simulation(system=system, method=name, dt=dt, fps=frames / duration)
            start = time.perf_counter()
            stable = True
            try:
                for _ in range(frames):
                    simulation.advance_frame()
                    if not is_stable(system, rest):
                        stable = False
                        break
            except SimulationError:
                stable = False
            wall = time.perf_counter() - start
            record.runs.append({"dt": dt, "stable": stable,
                                "wall_per_second": wall / max(simulation.t, 1e-12)
                                if stable else math.nan})
        results[name] = record
    return StiffnessStudy(stiffness=stiffness, counts=counts, duration=duration,
                          methods=results)
