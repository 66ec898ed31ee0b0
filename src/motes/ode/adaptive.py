"""Embedded Runge–Kutta pairs with error control, and the PI step-size controller."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.ode import _kernels
from motes.ode.base import OdeSystem, StepInfo
from motes.ode.explicit import ExplicitRK
from motes.ode.tableau import BOGACKI_SHAMPINE_23, DORMAND_PRINCE_45, ButcherTableau

__all__ = ["BogackiShampine23", "DormandPrince45", "EmbeddedRK", "PIController", "initial_step"]


@dataclass(kw_only=True)
class PIController:
    """Proportional–integral step-size control (Gustafsson 1991; Hairer & Wanner II, §IV.2).

    After a step with scaled error ``err_n`` the next step is

        h_{n+1} = h_n · clip(safety · err_n^(−α/k) · err_{n−1}^(β/k), factor_min, factor_max),

    with ``k`` the order of the error estimate plus one. A step is accepted when
    ``err_n ≤ 1``; right after a rejection the step may not grow.

    Parameters
    ----------
    safety : float
        Safety factor below one.
    alpha, beta : float
        Proportional and integral gains before division by ``k``.
    factor_min, factor_max : float
        Bounds on the change of step size per step.
    """

    safety: float = 0.9
    alpha: float = 0.7
    beta: float = 0.4
    factor_min: float = 0.2
    factor_max: float = 5.0
    _previous_error: float = field(default=1.0, repr=False)
    _rejected: bool = field(default=False, repr=False)

    def propose(self, dt: float, error: float, k: int) -> tuple[bool, float]:
        """Decide on a step with scaled error ``error``; return (accepted, next step size)."""
        accepted = error <= 1.0
        if error == 0.0:
            factor = self.factor_max
        else:
            factor = self.safety * error ** (-self.alpha / k)
            if accepted:
                factor *= self._previous_error ** (self.beta / k)
        upper = 1.0 if (self._rejected or not accepted) else self.factor_max
        factor = min(upper, max(self.factor_min, factor))
        if accepted:
            self._previous_error = max(error, 1e-4)
        self._rejected = not accepted
        return accepted, dt * factor

    def reset(self) -> None:
        """Forget the error history."""
        self._previous_error = 1.0
        self._rejected = False


class EmbeddedRK(ExplicitRK):
    """An embedded explicit Runge–Kutta pair with local error control.

    The step is advanced with the higher-order weights ``b`` (local extrapolation) and
    the difference to ``b_hat`` estimates the local error, measured in the norm
    ``sqrt(mean((err / (atol + rtol·max(|y|, |y_new|)))²))``.

    Parameters
    ----------
    rtol, atol : float
        Relative and absolute tolerances.
    controller : PIController, optional
        Step-size controller; a default one is made per stepper.
    tableau : ButcherTableau, optional
        An embedded tableau; subclasses provide a default.
    """

    adaptive = True
    name: ClassVar[str] = "embedded_rk"

    def __init__(
        self,
        *,
        rtol: float = 1e-6,
        atol: float = 1e-9,
        controller: PIController | None = None,
        tableau: ButcherTableau | None = None,
    ) -> None:
        super().__init__(tableau)
        if not self.tableau.embedded:
            raise ValueError(f"{self.tableau.name} has no embedded error estimate")
        if rtol <= 0 and atol <= 0:
            raise ValueError("rtol and atol cannot both be zero")
        self.rtol = rtol
        self.atol = atol
        self.controller = controller if controller is not None else PIController()
        self._error_weights = self.tableau.error_weights
        self._k_order = int(min(self.tableau.order, self.tableau.error_order or 0)) + 1
        self._first_stage_valid = False

    def reset(self) -> None:
        self._first_stage_valid = False
        self.controller.reset()

    def get_state(self) -> dict[str, Any]:
        return {
            "first_stage": self._buffers.k[0].copy() if self._first_stage_valid else None,
            "previous_error": self.controller._previous_error,
            "rejected": self.controller._rejected,
        }

    def set_state(self, state: dict[str, Any]) -> None:
        first = state.get("first_stage")
        if first is not None:
            self._buffers.ensure(np.asarray(first).shape[0])
            self._buffers.k[0] = first
        self._first_stage_valid = first is not None
        self.controller._previous_error = float(state["previous_error"])
        self.controller._rejected = bool(state["rejected"])

    def step(
        self, system: OdeSystem, t: float, y: NDArray[np.float64], dt: float
    ) -> tuple[NDArray[np.float64], StepInfo]:
        buf, tab = self._buffers, self.tableau
        if buf.out.shape[0] != y.shape[0]:
            buf.ensure(y.shape[0])
            self._first_stage_valid = False
        first = 1 if self._first_stage_valid else 0
        self._stages(system, t, y, dt, first=first)
        nfev = tab.stages - first
        _kernels.lincomb(y, dt, tab.b, buf.k, tab.stages, buf.out)
        error = _kernels.error_norm(
            y, buf.out, dt, self._error_weights, buf.k, self.rtol, self.atol
        )
        accepted, dt_next = self.controller.propose(dt, error, self._k_order)
        if not accepted:
            # k_0 = f(t, y) is still valid for the retry from the same point.
            self._first_stage_valid = True
            return y, StepInfo(accepted=False, nfev=nfev, error=error, dt_next=dt_next)
        if tab.fsal:
            buf.k[0] = buf.k[-1]
            self._first_stage_valid = True
        else:
            self._first_stage_valid = False
        return buf.out, StepInfo(accepted=True, nfev=nfev, error=error, dt_next=dt_next)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(rtol={self.rtol!r}, atol={self.atol!r})"


class DormandPrince45(EmbeddedRK):
    """Dormand–Prince 5(4): seven stages, FSAL, so six evaluations per accepted step."""

    name = "rk45"
    order = 5
    tableau = DORMAND_PRINCE_45


class BogackiShampine23(EmbeddedRK):
    """Bogacki–Shampine 3(2): four stages, FSAL, so three evaluations per accepted step."""

    name = "bs23"
    order = 3
    tableau = BOGACKI_SHAMPINE_23


def initial_step(
    system: OdeSystem, t: float, y: NDArray[np.float64], order: int, rtol: float, atol: float
) -> tuple[float, int]:
    """Starting step size for an adaptive method (Hairer, Nørsett & Wanner I, §II.4).

    Returns
    -------
    dt : float
        Proposed first step.
    nfev : int
        Derivative evaluations spent (2).
    """
    scale = atol + rtol * np.abs(y)
    f0 = np.empty_like(y)
    system.derivative(t, y, f0)
    d0 = float(np.sqrt(np.mean((y / scale) ** 2))) if y.size else 0.0
    d1 = float(np.sqrt(np.mean((f0 / scale) ** 2))) if y.size else 0.0
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    f1 = np.empty_like(y)
    system.derivative(t + h0, y + h0 * f0, f1)
    d2 = float(np.sqrt(np.mean(((f1 - f0) / scale) ** 2))) / h0 if y.size else 0.0
    if max(d1, d2) <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (order + 1))
    return min(100 * h0, h1), 2
