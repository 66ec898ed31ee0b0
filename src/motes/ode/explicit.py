"""Explicit Runge–Kutta methods: one stepper driven by a Butcher tableau."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.ode import _kernels
from motes.ode.base import FusedRKSystem, OdeSystem, StepInfo, Stepper
from motes.ode.tableau import EULER, HEUN, MIDPOINT, RK4, ButcherTableau

__all__ = ["Euler", "ExplicitRK", "Heun", "Midpoint", "RungeKutta4"]


class _StageBuffers:
    """Stage derivatives ``k`` (s, N), one stage state and one output state, reused across steps."""

    def __init__(self, stages: int) -> None:
        self._stages = stages
        self.k = np.empty((stages, 0))
        self.stage = np.empty(0)
        self.out = np.empty(0)

    def ensure(self, size: int) -> None:
        if self.out.shape[0] != size:
            self.k = np.empty((self._stages, size))
            self.stage = np.empty(size)
            self.out = np.empty(size)


class ExplicitRK(Stepper):
    """Explicit Runge–Kutta step for any validated :class:`ButcherTableau`.

    Stage ``i`` evaluates ``k_i = f(t + c_i h, y + h Σ_{j<i} a_ij k_j)``, and the step
    returns ``y + h Σ_i b_i k_i``; each stage combination is one fused pass over the state.

    Parameters
    ----------
    tableau : ButcherTableau, optional
        The method; subclasses provide a default.
    """

    name: ClassVar[str] = "explicit_rk"
    order: ClassVar[int] = 0
    tableau: ButcherTableau

    def __init__(self, tableau: ButcherTableau | None = None) -> None:
        if tableau is not None:
            self.tableau = tableau
        if not hasattr(self, "tableau"):
            raise TypeError("ExplicitRK needs a tableau")
        self.method_order = self.tableau.order
        self._buffers = _StageBuffers(self.tableau.stages)

    def _stages(self, system: OdeSystem, t: float, y: NDArray[np.float64], dt: float,
                first: int = 0) -> None:
        """Fill stage derivatives ``first..s-1`` into the stage buffer."""
        tab, buf = self.tableau, self._buffers
        for i in range(first, tab.stages):
            if i == 0:
                system.derivative(t, y, buf.k[0])
                continue
            _kernels.lincomb(y, dt, tab.a[i], buf.k, i, buf.stage)
            system.derivative(t + tab.c[i] * dt, buf.stage, buf.k[i])

    def step(
        self, system: OdeSystem, t: float, y: NDArray[np.float64], dt: float
    ) -> tuple[NDArray[np.float64], StepInfo]:
        buf = self._buffers
        buf.ensure(y.shape[0])
        if isinstance(system, FusedRKSystem):
            result = system.explicit_rk_step(self.tableau, t, y, dt, buf.out)
            if result is not None:
                return result, StepInfo(accepted=True, nfev=self.tableau.stages)
        self._stages(system, t, y, dt)
        _kernels.lincomb(y, dt, self.tableau.b, buf.k, self.tableau.stages, buf.out)
        return buf.out, StepInfo(accepted=True, nfev=self.tableau.stages)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(tableau={self.tableau.name!r})"


class Euler(ExplicitRK):
    """Forward Euler, ``y_{n+1} = y_n + h f(t_n, y_n)`` (order 1)."""

    name = "euler"
    order = 1
    tableau = EULER


class Midpoint(ExplicitRK):
    """Explicit midpoint: an Euler half step, then a full step with the midpoint slope (order 2)."""

    name = "midpoint"
    order = 2
    tableau = MIDPOINT


class Heun(ExplicitRK):
    """Heun's method: the trapezoid of the slopes at both ends of an Euler step (order 2)."""

    name = "heun"
    order = 2
    tableau = HEUN


class RungeKutta4(ExplicitRK):
    """The classical fourth-order Runge–Kutta method, four evaluations per step."""

    name = "rk4"
    order = 4
    tableau = RK4
