"""The generic ODE layer: it sees a state vector and a derivative, nothing about particles."""

from motes.ode.adaptive import BogackiShampine23, DormandPrince45, EmbeddedRK, PIController
from motes.ode.base import OdeSystem, StateSystem, StepInfo, Stepper
from motes.ode.driver import NonFiniteStateError, StepSizeCollapseError, advance
from motes.ode.explicit import Euler, ExplicitRK, Heun, Midpoint, RungeKutta4
from motes.ode.implicit import BackwardEuler
from motes.ode.integrate import FunctionSystem, OdeResult, integrate
from motes.ode.registry import METHODS, get_stepper
from motes.ode.symplectic import SymplecticEuler, VelocityVerlet
from motes.ode.tableau import ButcherTableau, TableauError

__all__ = [
    "METHODS",
    "BackwardEuler",
    "BogackiShampine23",
    "ButcherTableau",
    "DormandPrince45",
    "EmbeddedRK",
    "Euler",
    "ExplicitRK",
    "FunctionSystem",
    "Heun",
    "Midpoint",
    "NonFiniteStateError",
    "OdeResult",
    "OdeSystem",
    "PIController",
    "RungeKutta4",
    "StateSystem",
    "StepInfo",
    "StepSizeCollapseError",
    "Stepper",
    "SymplecticEuler",
    "TableauError",
    "VelocityVerlet",
    "advance",
    "get_stepper",
    "integrate",
]
