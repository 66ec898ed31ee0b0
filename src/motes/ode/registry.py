"""Integrators by name: one plain map from name to stepper class."""

from __future__ import annotations

from typing import Any

from motes.ode.adaptive import BogackiShampine23, DormandPrince45
from motes.ode.base import Stepper
from motes.ode.explicit import Euler, Heun, Midpoint, RungeKutta4
from motes.ode.implicit import BackwardEuler
from motes.ode.symplectic import SymplecticEuler, VelocityVerlet

__all__ = ["METHODS", "get_stepper"]

METHODS: dict[str, type[Stepper]] = {
    cls.name: cls
    for cls in (
        Euler,
        Midpoint,
        Heun,
        RungeKutta4,
        DormandPrince45,
        BogackiShampine23,
        SymplecticEuler,
        VelocityVerlet,
        BackwardEuler,
    )
}
"""Every integrator motes knows."""


def get_stepper(method: str | Stepper, **options: Any) -> Stepper:
    """Return a stepper for a registered name, or the instance itself.

    Parameters
    ----------
    method : str or Stepper
        A name from :data:`METHODS` or a ready instance.
    **options
        Keyword arguments for the stepper class (``rtol``, ``atol`` for adaptive ones).
        Options a fixed-step method does not take are ignored.

    Raises
    ------
    ValueError
        For an unknown name, listing the known ones.
    """
    if isinstance(method, Stepper):
        return method
    try:
        cls = METHODS[method]
    except KeyError:
        known = ", ".join(sorted(METHODS))
        raise ValueError(f"unknown integrator {method!r}; choose one of: {known}") from None
    if cls.adaptive:
        return cls(**options)
    return cls()
