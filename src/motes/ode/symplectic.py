"""Symplectic methods for second-order systems x'' = a(t, x, v).

The state vector is split in halves: positions first, velocities second, as in a
particle system's phase-space state (Witkin & Baraff, *Particle System Dynamics*).
The derivative's second half is the acceleration; its first half is not used.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.ode import _kernels
from motes.ode.base import OdeSystem, StepInfo, Stepper

__all__ = ["SymplecticEuler", "VelocityVerlet"]


def _halves(y: NDArray[np.float64], name: str) -> int:
    if y.shape[0] % 2:
        raise ValueError(
            f"{name} needs a state of positions then velocities (even length), got {y.shape[0]}"
        )
    return y.shape[0] // 2


class SymplecticEuler(Stepper):
    """Symplectic (semi-implicit) Euler: kick, then drift with the new velocity.

        v_{n+1} = v_n + h a(t_n, x_n, v_n),     x_{n+1} = x_n + h v_{n+1}.

    First order, one evaluation per step; preserves phase-space area, so the energy error
    of a conservative system stays bounded.
    """

    name: ClassVar[str] = "symplectic_euler"
    order: ClassVar[int] = 1
    second_order: ClassVar[bool] = True

    def __init__(self) -> None:
        self._derivative = np.empty(0)
        self._out = np.empty(0)

    def step(
        self, system: OdeSystem, t: float, y: NDArray[np.float64], dt: float
    ) -> tuple[NDArray[np.float64], StepInfo]:
        _halves(y, self.name)  # an even length, or a clear error
        if self._out.shape != y.shape:
            self._derivative = np.empty_like(y)
            self._out = np.empty_like(y)
        system.derivative(t, y, self._derivative)
        _kernels.symplectic_euler(y, self._derivative, dt, self._out)
        return self._out, StepInfo(accepted=True, nfev=1)


class VelocityVerlet(Stepper):
    """Velocity Verlet (leapfrog in kick–drift–kick form).

        v_{n+½} = v_n + (h/2) a_n,   x_{n+1} = x_n + h v_{n+½},   v_{n+1} = v_{n+½} + (h/2) a_{n+1}.

    Second order, symplectic and time-reversible for velocity-independent forces. The
    acceleration ``a_{n+1}`` is kept for the next step, so a step costs one evaluation;
    for velocity-dependent forces it is evaluated at ``v_{n+½}``.
    """

    name: ClassVar[str] = "verlet"
    order: ClassVar[int] = 2
    second_order: ClassVar[bool] = True

    def __init__(self) -> None:
        self._derivative = np.empty(0)
        self._stage = np.empty(0)
        self._out = np.empty(0)
        self._cached_time: float | None = None

    def reset(self) -> None:
        self._cached_time = None

    def get_state(self) -> dict[str, Any]:
        if self._cached_time is None:
            return {"cached_time": None}
        return {"cached_time": self._cached_time, "derivative": self._derivative.copy()}

    def set_state(self, state: dict[str, Any]) -> None:
        self._cached_time = state.get("cached_time")
        if self._cached_time is not None:
            derivative = np.asarray(state["derivative"], dtype=np.float64)
            self._derivative = derivative.copy()
            self._stage = np.empty_like(derivative)
            self._out = np.empty_like(derivative)

    def step(
        self, system: OdeSystem, t: float, y: NDArray[np.float64], dt: float
    ) -> tuple[NDArray[np.float64], StepInfo]:
        half = _halves(y, self.name)
        if self._out.shape != y.shape:
            self._derivative = np.empty_like(y)
            self._stage = np.empty_like(y)
            self._out = np.empty_like(y)
            self._cached_time = None
        nfev = 0
        if self._cached_time != t:
            system.derivative(t, y, self._derivative)
            nfev += 1
        stage, out, acc = self._stage, self._out, self._derivative[half:]
        # stage = (x_{n+1}, v_{n+1/2})
        np.multiply(acc, 0.5 * dt, out=stage[half:])
        stage[half:] += y[half:]
        np.multiply(stage[half:], dt, out=stage[:half])
        stage[:half] += y[:half]
        system.derivative(t + dt, stage, self._derivative)
        nfev += 1
        out[:half] = stage[:half]
        np.multiply(acc, 0.5 * dt, out=out[half:])
        out[half:] += stage[half:]
        self._cached_time = t + dt
        return out, StepInfo(accepted=True, nfev=nfev)
