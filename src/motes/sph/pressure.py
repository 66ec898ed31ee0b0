"""Pressure solvers of the SPH fluid by name: WCSPH (state equation) and DFSPH (two velocity
solves). How to add one: :class:`motes.sph.solver.PressureSolver`."""

from __future__ import annotations

from motes.sph.dfsph import DFSPH
from motes.sph.solver import PressureSolver
from motes.sph.wcsph import WCSPH

__all__ = ["DFSPH", "PRESSURE_SOLVERS", "WCSPH", "PressureSolver"]

PRESSURE_SOLVERS: dict[str, type[PressureSolver]] = {"wcsph": WCSPH, "dfsph": DFSPH}
"""Pressure solvers by name."""
