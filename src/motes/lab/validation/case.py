"""What every validation case is: a reference that motes did not make, and a measurement.

How to add a validation case
----------------------------
Subclass :class:`ValidationCase` in a module of this package, set its class attributes —
``name`` (kebab-case, unique), ``title``, ``reference`` (the true value in words: an
analytic solution, a conservation law, a published measurement or another code's output)
and ``source`` (where that truth comes from: a paper, a log, a textbook) — and implement
:meth:`ValidationCase.run`, which runs the case (coarser when ``quick``) and returns an
:class:`Outcome`: the headline measurement, the reference value, the tolerance as text
and whether it passed, plus a :class:`Figure` of measured against reference. Tolerances
are fixed in the class, before anything is measured, and say where they come from. Then
add the class to :data:`motes.lab.validation.CASES`. A case may also say it cannot run
here (:class:`UnavailableError`, e.g. LAMMPS missing); the suite then reports it as skipped,
never as passed.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Figure", "Outcome", "Series", "UnavailableError", "ValidationCase", "relative_error"]


class UnavailableError(RuntimeError):
    """A case that cannot run on this machine (an external code is missing), and why."""


@dataclass(frozen=True)
class Series:
    """One curve or point set of a figure.

    Parameters
    ----------
    label : str
    x, y : array_like, shape (k,)
    style : {"line", "points", "dashed"}
        Measured data is usually a line, reference data points or a dashed line.
    """

    label: str
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    style: str = "line"

    @classmethod
    def of(cls, label: str, x: ArrayLike, y: ArrayLike, style: str = "line") -> Series:
        return cls(label, np.asarray(x, dtype=np.float64).ravel(),
                   np.asarray(y, dtype=np.float64).ravel(), style)


@dataclass(frozen=True)
class Figure:
    """A plot of measured against reference: axis labels, the series, the axis scales."""

    xlabel: str
    ylabel: str
    series: list[Series]
    log_x: bool = False
    log_y: bool = False


@dataclass(frozen=True, kw_only=True)
class Outcome:
    """What one case measured.

    Parameters
    ----------
    measured, expected : float
        The headline number and the reference's value of it (same units).
    tolerance : str
        The pass band as text, e.g. ``"±5 %"``.
    passed : bool
    summary : str
        One line of detail (what was measured, on what).
    figure : Figure or None
    """

    measured: float
    expected: float
    tolerance: str
    passed: bool
    summary: str = ""
    figure: Figure | None = None
    rows: list[tuple[str, str]] = field(default_factory=list)
    """Further (quantity, value) lines for the report."""


class ValidationCase(ABC):
    """One check of motes against something true and independent of its code."""

    name: ClassVar[str]
    title: ClassVar[str]
    reference: ClassVar[str]
    source: ClassVar[str]

    @abstractmethod
    def run(self, quick: bool) -> Outcome:
        """Run the case (a coarse version if ``quick``) and compare with the reference.

        Raises
        ------
        UnavailableError
            If it cannot run here.
        """


def relative_error(measured: float, expected: float) -> float:
    """``measured / expected − 1``."""
    return float(measured / expected - 1.0)
