"""Simulation: one model, an integrator, a step policy, a frame schedule and observers."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from motes.ode.base import Stepper
from motes.ode.driver import NonFiniteStateError, StepSizeCollapseError, advance
from motes.ode.registry import get_stepper
from motes.system import ParticleSystem

__all__ = ["Observer", "Simulation", "SimulationError"]

Observer = Callable[["Simulation"], None]
"""Called once per frame (and once for the initial frame) with the simulation."""


class SimulationError(RuntimeError):
    """The simulation cannot go on: the state blew up or the step size collapsed.

    The system keeps the last good state (from the end of the last accepted step).
    """


@dataclass(kw_only=True)
class Simulation:
    """Advance a particle system frame by frame.

    Parameters
    ----------
    system : ParticleSystem
    method : str or Stepper
        Integrator name (see :data:`motes.ode.METHODS`) or instance.
    dt : float, optional
        Fixed step size in s; for adaptive methods (``rk45``, ``bs23``) the first step,
        guessed when omitted. Fixed steps are shortened evenly so that every frame time
        is hit exactly.
    rtol, atol : float
        Tolerances of adaptive methods.
    fps : float
        Frames per second of the output.
    observers : sequence of Observer
        Called at frame 0 and after every frame.

    Attributes
    ----------
    t : float
        Simulated time, s.
    frame : int
        Index of the last completed frame.
    steps, rejected, nfev : int
        Accepted and rejected steps and derivative evaluations so far.
    """

    system: ParticleSystem
    method: str | Stepper = "rk4"
    dt: float | None = None
    rtol: float = 1e-6
    atol: float = 1e-9
    fps: float = 30.0
    observers: Sequence[Observer] = ()
    t: float = 0.0
    frame: int = 0
    steps: int = 0
    rejected: int = 0
    nfev: int = 0
    _stepper: Stepper = field(init=False, repr=False)
    _dt_next: float | None = field(init=False, repr=False, default=None)
    _started: bool = field(init=False, repr=False, default=False)

    def __post_init__(self) -> None:
        self._stepper = get_stepper(self.method, rtol=self.rtol, atol=self.atol)
        if not self.fps > 0:
            raise ValueError(f"fps must be > 0, got {self.fps}")
        if self.dt is not None and not self.dt > 0:
            raise ValueError(f"dt must be > 0, got {self.dt}")
        if self.dt is None and not self._stepper.adaptive:
            raise ValueError(f"{self._stepper.name} is a fixed-step method; give dt")
        self.observers = list(self.observers)
        self._dt_next = self.dt

    @property
    def stepper(self) -> Stepper:
        """The integrator instance."""
        return self._stepper

    @property
    def frame_dt(self) -> float:
        """Time between frames, s."""
        return 1.0 / self.fps

    def _notify(self) -> None:
        for observer in self.observers:
            observer(self)

    def _step_size(self) -> float | None:
        if self._stepper.adaptive:
            return self._dt_next
        assert self.dt is not None
        substeps = max(1, math.ceil(self.frame_dt / self.dt - 1e-9))
        return self.frame_dt / substeps

    def advance_frame(self) -> None:
        """Simulate up to the next frame time and notify the observers."""
        if not self._started:
            self._started = True
            self._notify()
        t_end = (self.frame + 1) * self.frame_dt
        try:
            stats = advance(
                self.system, self._stepper, self.t, t_end, self._step_size(),
                post_step=self.system.post_step,
            )
        except NonFiniteStateError as error:
            raise SimulationError(
                f"simulation blew up during frame {self.frame + 1} (t={self.t:.6g} s): {error}; "
                f"try a smaller dt or another method"
            ) from None
        except StepSizeCollapseError as error:
            raise SimulationError(f"frame {self.frame + 1}: {error}") from None
        self.t = t_end
        self.frame += 1
        self.steps += stats.accepted
        self.rejected += stats.rejected
        self.nfev += stats.nfev
        self._dt_next = stats.dt_next
        self._notify()

    def get_state(self) -> dict[str, Any]:
        """Counters and stepper memory at a frame boundary, for checkpoints."""
        return {
            "t": self.t, "frame": self.frame, "steps": self.steps, "rejected": self.rejected,
            "nfev": self.nfev, "dt_next": self._dt_next, "started": self._started,
            "stepper": self._stepper.get_state(), "system": self.system.operator_state(),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore :meth:`get_state` (the system's particles are restored separately)."""
        self.t = float(state["t"])
        self.frame = int(state["frame"])
        self.steps = int(state["steps"])
        self.rejected = int(state["rejected"])
        self.nfev = int(state["nfev"])
        self._dt_next = None if state["dt_next"] is None else float(state["dt_next"])
        self._started = bool(state["started"])
        self._stepper.set_state(state["stepper"])
        self.system.restore_operator_state(state.get("system", {}))

    def run(self, *, frames: int | None = None, duration: float | None = None) -> None:
        """Simulate a number of frames, or for a duration in seconds (rounded to frames)."""
        if (frames is None) == (duration is None):
            raise ValueError("give exactly one of frames or duration")
        count = frames if frames is not None else round(float(duration) * self.fps)  # type: ignore[arg-type]
        if count < 0:
            raise ValueError("the number of frames must be ≥ 0")
        for _ in range(count):
            self.advance_frame()
