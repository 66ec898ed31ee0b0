"""The ODE contract: systems, steppers and what a step reports.

How to add an integrator
------------------------
Subclass :class:`Stepper`, set ``name``, ``order`` and ``adaptive``, and implement
:meth:`Stepper.step`. A step reads the state vector ``y`` (1-D, float64), calls
``system.derivative(t, y_stage, out)`` as often as it needs, and returns the new state
with a :class:`StepInfo`. Keep stage buffers on the instance between steps and count
every derivative evaluation in ``StepInfo.nfev``. If the stepper caches a derivative
from the end of the previous step (FSAL), :meth:`Stepper.reset` must drop it: drivers
call ``reset`` whenever the state was changed between steps (collisions, emission).
Then add the class to :data:`motes.ode.registry.METHODS`; the generic tests in
``tests/ode`` pick it up from there.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

__all__ = ["FusedRKSystem", "OdeSystem", "StateSystem", "StepInfo", "Stepper"]


@runtime_checkable
class OdeSystem(Protocol):
    """Anything with a derivative: y' = f(t, y)."""

    def derivative(self, t: float, y: NDArray[np.float64], out: NDArray[np.float64]) -> None:
        """Write f(t, y) into ``out`` (same shape as ``y``)."""


@runtime_checkable
class StateSystem(OdeSystem, Protocol):
    """An ODE system that also owns its state (Witkin & Baraff's get/set state)."""

    def state(self) -> NDArray[np.float64]:
        """The current state vector, 1-D; a view where possible."""

    def set_state(self, y: NDArray[np.float64]) -> None:
        """Replace the current state by ``y``."""


@runtime_checkable
class FusedRKSystem(OdeSystem, Protocol):
    """A system that can evaluate a whole explicit Runge–Kutta step itself.

    Systems whose derivative decouples into independent pieces (particles under
    pointwise forces) can run all stages of a piece while it is in cache. The result
    must equal the stage-by-stage step to round-off; the generic tests check that.
    """

    def explicit_rk_step(
        self,
        tableau: Any,
        t: float,
        y: NDArray[np.float64],
        dt: float,
        out: NDArray[np.float64],
    ) -> NDArray[np.float64] | None:
        """Take the step and return the array holding its result, or None (untouched).

        The result goes into ``out`` — or into ``y`` itself where ``y`` is the system's
        own state and every piece's stages read only that piece (then the step is done in
        place, and the driver's ``set_state`` has nothing to copy).
        """


@dataclass(frozen=True, slots=True)
class StepInfo:
    """What one attempted step did.

    Attributes
    ----------
    accepted : bool
        False when an adaptive stepper rejected the step (the state is unchanged).
    nfev : int
        Derivative evaluations spent on this attempt.
    error : float or None
        Scaled error norm of an adaptive step (≤ 1 means accepted).
    dt_next : float or None
        Step size proposed for the next attempt (adaptive steppers).
    """

    accepted: bool
    nfev: int
    error: float | None = None
    dt_next: float | None = None


class Stepper(ABC):
    """Advances an :class:`OdeSystem` by one step. See the module docstring for the contract."""

    name: ClassVar[str]
    order: ClassVar[int]
    adaptive: ClassVar[bool] = False
    second_order: ClassVar[bool] = False
    """True for methods that need the state split into positions then velocities."""

    @abstractmethod
    def step(
        self, system: OdeSystem, t: float, y: NDArray[np.float64], dt: float
    ) -> tuple[NDArray[np.float64], StepInfo]:
        """Take one step of size ``dt`` from ``(t, y)``.

        Parameters
        ----------
        system : OdeSystem
            Provides ``derivative(t, y, out)``.
        t : float
            Current time.
        y : ndarray, shape (N,)
            Current state, float64, C-contiguous. Not modified.
        dt : float
            Step size (> 0).

        Returns
        -------
        y_new : ndarray, shape (N,)
            The new state, in a buffer owned by the stepper that the next call overwrites.
            A rejected adaptive step returns ``y`` itself.
        info : StepInfo
        """

    def reset(self) -> None:  # noqa: B027 - optional hook, empty by default
        """Forget anything cached from the previous step (the state was changed outside)."""

    def get_state(self) -> dict[str, Any]:
        """What the stepper carries between steps (caches, controller memory), for checkpoints.

        Restoring it with :meth:`set_state` makes a resumed run continue bit for bit.
        """
        return {}

    def set_state(self, state: dict[str, Any]) -> None:  # noqa: B027 - nothing by default
        """Restore what :meth:`get_state` returned."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"
