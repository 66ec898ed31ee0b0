"""Which steppers the lab studies, each run at a fixed step size."""

from __future__ import annotations

from motes.ode.adaptive import EmbeddedRK
from motes.ode.base import Stepper
from motes.ode.explicit import ExplicitRK
from motes.ode.registry import METHODS

__all__ = ["fixed_step_stepper", "lab_methods"]


def lab_methods() -> list[str]:
    """Every registered method, in registry order."""
    return list(METHODS)


def fixed_step_stepper(name: str) -> tuple[Stepper, int]:
    """A fixed-step stepper for ``name`` and the order it should show.

    Adaptive pairs are run at fixed steps with their propagating weights, so their
    convergence order (5 for ``rk45``, 3 for ``bs23``) is measured like the others'.
    """
    cls = METHODS[name]
    if issubclass(cls, EmbeddedRK):
        return ExplicitRK(cls.tableau), cls.tableau.order
    return cls(), cls.order
