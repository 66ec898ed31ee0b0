"""ParticleModel: a particle system, its integrator and its step policy, as a world model."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.ode.base import Stepper
from motes.ode.driver import NonFiniteStateError, advance, all_finite
from motes.ode.registry import get_stepper
from motes.particles.system import ParticleSystem
from motes.world.model import Model

__all__ = ["ParticleModel"]


def _nest(flat: dict[str, NDArray[Any]]) -> dict[str, Any]:
    """``{"field/color": a}`` → ``{"field": {"color": a}}`` (checkpoint groups)."""
    nested: dict[str, Any] = {}
    for key, value in flat.items():
        head, _, tail = key.partition("/")
        if tail:
            nested.setdefault(head, {})[tail] = value
        else:
            nested[key] = value
    return nested


def _flatten(nested: dict[str, Any]) -> dict[str, NDArray[Any]]:
    flat: dict[str, NDArray[Any]] = {}
    for key, value in nested.items():
        if isinstance(value, dict):
            flat.update({f"{key}/{sub}": array for sub, array in value.items()})
        else:
            flat[key] = value
    return flat


class ParticleModel(Model):
    """Witkin & Baraff's particle system advanced by an ODE stepper.

    Alone (:meth:`advance`), a frame is one call of the ODE driver: fixed-step methods
    take even steps of at most ``dt`` per frame, adaptive ones follow their controller.
    In a coupled world (:meth:`step`) it takes the world's step, and :meth:`stable_dt`
    offers the world its own: the even fixed step, or the controller's proposal.

    Parameters
    ----------
    system : ParticleSystem
    method : str or Stepper
        Integrator name (see :data:`motes.ode.METHODS`) or instance.
    dt : float, optional
        Fixed step size in s; for adaptive methods the first step, guessed when omitted.
    rtol, atol : float
        Tolerances of adaptive methods.
    fps : float
        Frame rate the fixed steps are evened out to, 1/s.
    name : str
        The model's name in the world and the run file.

    Attributes
    ----------
    steps, rejected, nfev : int
        Accepted and rejected steps and derivative evaluations so far.
    """

    def __init__(self, system: ParticleSystem, method: str | Stepper = "rk4",
                 dt: float | None = None, *, rtol: float = 1e-6, atol: float = 1e-9,
                 fps: float = 30.0, name: str = "particles") -> None:
        self.system, self.name, self.fps = system, name, fps
        self.stepper = get_stepper(method, rtol=rtol, atol=atol)
        if dt is not None and not dt > 0:
            raise ValueError(f"dt must be > 0, got {dt}")
        if dt is None and not self.stepper.adaptive:
            raise ValueError(f"{self.stepper.name} is a fixed-step method; give dt")
        self.dt = dt
        self.steps = self.rejected = self.nfev = 0
        self._dt_next = dt

    @property
    def dim(self) -> int:  # type: ignore[override]
        """Spatial dimension."""
        return self.system.dim

    @property
    def particles(self) -> Any:
        """The system's :class:`~motes.state.Particles`."""
        return self.system.particles

    def _frame_step(self) -> float | None:
        """The step size a frame starts with: the controller's, or the even fixed step."""
        if self.stepper.adaptive:
            return self._dt_next
        assert self.dt is not None
        frame_dt = 1.0 / self.fps
        substeps = max(1, math.ceil(frame_dt / self.dt - 1e-9))
        return frame_dt / substeps

    def advance(self, t: float, t_end: float) -> None:
        stats = advance(self.system, self.stepper, t, t_end, self._frame_step(),
                        post_step=self.system.post_step)
        self.steps += stats.accepted
        self.rejected += stats.rejected
        self.nfev += stats.nfev
        self._dt_next = stats.dt_next

    def stable_dt(self) -> float:
        step = self._frame_step()
        return math.inf if step is None else step

    def step(self, t: float, dt: float) -> None:
        """One step of exactly ``dt``; if an adaptive stepper rejects it, the ODE driver
        finishes the interval in the shorter steps its controller proposes."""
        y_new, info = self.stepper.step(self.system, t, self.system.state(), dt)
        self.nfev += info.nfev
        if not info.accepted:
            self.rejected += 1
            retry = float(info.dt_next) if info.dt_next is not None else 0.5 * dt
            stats = advance(self.system, self.stepper, t, t + dt, retry,
                            post_step=self.system.post_step)
            self.steps += stats.accepted
            self.rejected += stats.rejected
            self.nfev += stats.nfev
            self._dt_next = stats.dt_next
            return
        self._accept(y_new, t, dt, info.dt_next)

    def _accept(self, y_new: NDArray[np.float64], t: float, h: float,
                dt_next: float | None) -> None:
        if not all_finite(y_new):
            raise NonFiniteStateError(f"state became non-finite in the step from t={t:.6g}")
        self.system.set_state(y_new)
        self.steps += 1
        if self.stepper.adaptive and dt_next is not None:
            proposal = self._dt_next
            # A step shorter than the proposal (clipped to a frame end) keeps the proposal.
            self._dt_next = (float(dt_next) if proposal is None or h == proposal
                             else max(proposal, float(dt_next)))
        if self.system.post_step(t + h, h):
            self.stepper.reset()

    def state_dict(self) -> dict[str, Any]:
        return {"steps": self.steps, "rejected": self.rejected, "nfev": self.nfev,
                "dt_next": self._dt_next, "stepper": self.stepper.get_state(),
                "system": self.system.operator_state(),
                "particles": _nest(self.system.particles.snapshot())}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.system.particles.restore(_flatten(state["particles"]))
        self.steps, self.rejected = int(state["steps"]), int(state["rejected"])
        self.nfev = int(state["nfev"])
        self._dt_next = None if state["dt_next"] is None else float(state["dt_next"])
        self.stepper.set_state(state["stepper"])
        self.system.restore_operator_state(state.get("system", {}))

    def count(self) -> int:
        return int(self.system.particles.n)

    def frame_arrays(self) -> dict[str, NDArray[Any]]:
        return self.system.particles.arrays()

    def mass(self) -> float:
        return float(self.system.particles.mass.sum())

    def momentum(self) -> NDArray[np.float64]:
        return self.system.momentum()

    def kinetic_energy(self) -> float:
        return self.system.kinetic_energy()

    def potential_energy(self, t: float = 0.0) -> float:
        return self.system.potential_energy(t)
