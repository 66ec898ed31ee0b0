"""Driving a stepper over an interval: fixed steps or error-controlled ones."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from motes.ode import _kernels
from motes.ode.adaptive import EmbeddedRK, initial_step
from motes.ode.base import StateSystem, Stepper

__all__ = ["AdvanceStats", "NonFiniteStateError", "StepSizeCollapseError", "advance",
           "all_finite"]

PostStep = Callable[[float, float], bool]
"""Called after each accepted step with ``(t, dt)``; returns True if it changed the state."""


class NonFiniteStateError(FloatingPointError):
    """The state became NaN or infinite."""


class StepSizeCollapseError(RuntimeError):
    """An adaptive step size fell below the resolvable minimum."""


@dataclass(slots=True)
class AdvanceStats:
    """Counters of one :func:`advance` call.

    Attributes
    ----------
    t : float
        Time reached.
    dt_next : float
        Step size to continue with (unclipped by the interval end).
    accepted, rejected, nfev : int
        Accepted and rejected steps, derivative evaluations.
    """

    t: float
    dt_next: float
    accepted: int = 0
    rejected: int = 0
    nfev: int = 0


def all_finite(y: np.ndarray) -> bool:
    """Whether every entry of a state vector is finite (a compiled early-exit scan)."""
    return bool(_kernels.all_finite(y))


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-12 * max(1.0, abs(a), abs(b))


def advance(
    system: StateSystem,
    stepper: Stepper,
    t: float,
    t_end: float,
    dt: float | None,
    *,
    post_step: PostStep | None = None,
    max_steps: int = 100_000_000,
    check_finite: bool = True,
) -> AdvanceStats:
    """Advance ``system`` from ``t`` to exactly ``t_end``.

    Fixed-step methods take steps of ``dt`` measured from ``t`` (so times do not
    accumulate round-off) and a shorter last step when ``dt`` does not divide the
    interval. Adaptive methods start from ``dt`` (or an automatic guess when None) and
    follow their controller, clipping the last step to land on ``t_end``.

    Parameters
    ----------
    system : StateSystem
        Owns the state; ``set_state`` is called after every accepted step.
    stepper : Stepper
    t, t_end : float
        Interval, ``t_end >= t``.
    dt : float or None
        Fixed step, or the first step of an adaptive method.
    post_step : callable, optional
        Discontinuous operations between steps (collisions); see :data:`PostStep`.
    max_steps : int
        Safety limit on attempted steps.
    check_finite : bool
        Raise :class:`NonFiniteStateError` as soon as a step produces NaN or inf.

    Returns
    -------
    AdvanceStats
    """
    adaptive = stepper.adaptive
    stats = AdvanceStats(t=t, dt_next=dt if dt is not None else 0.0)
    if t_end < t:
        raise ValueError(f"t_end {t_end} is before t {t}")
    if dt is None:
        if not isinstance(stepper, EmbeddedRK):
            raise ValueError(f"{stepper.name} needs dt (a fixed step, or the first step)")
        dt, nfev = initial_step(
            system, t, system.state(), stepper.tableau.order, stepper.rtol, stepper.atol
        )
        stats.nfev += nfev
    if not dt > 0:
        raise ValueError(f"dt must be positive, got {dt}")
    start, steps_taken, h_proposed = t, 0, dt
    while not _close(t, t_end) and t < t_end:
        if stats.accepted + stats.rejected >= max_steps:
            raise RuntimeError(f"more than {max_steps} steps between t={start} and t={t_end}")
        if adaptive:
            h = h_proposed
            if t + h > t_end or _close(t + h, t_end):
                h = t_end - t
            elif t + 2 * h > t_end and not _close(t + 2 * h, t_end):
                # Two even steps rather than a full one and a sliver: a sliver of a step
                # is wasted work for error-controlled methods and, for projection methods
                # (SPH's density solve corrects the whole density error within the step),
                # a velocity spike of order error / sliver.
                h = 0.5 * (t_end - t)
            t_next = t + h
        else:
            t_next = start + (steps_taken + 1) * dt
            if t_next > t_end or _close(t_next, t_end):
                t_next = t_end
            h = t_next - t
        y = system.state()
        y_new, info = stepper.step(system, t, y, h)
        stats.nfev += info.nfev
        if not info.accepted:
            stats.rejected += 1
            h_proposed = float(info.dt_next) if info.dt_next is not None else 0.5 * h
            if h_proposed < 1e-14 * max(1.0, abs(t)):
                raise StepSizeCollapseError(
                    f"step size collapsed to {h_proposed:.3g} at t={t:.6g}"
                )
            continue
        if check_finite and not _kernels.all_finite(y_new):
            raise NonFiniteStateError(f"state became non-finite in the step from t={t:.6g}")
        system.set_state(y_new)
        stats.accepted += 1
        steps_taken += 1
        if adaptive and info.dt_next is not None and h == h_proposed:
            h_proposed = float(info.dt_next)
        elif adaptive and info.dt_next is not None:
            # A step clipped to the interval end keeps the controller's earlier proposal.
            h_proposed = max(h_proposed, float(info.dt_next))
        t = t_next
        if post_step is not None and post_step(t, h):
            stepper.reset()
    stats.t = t_end
    stats.dt_next = h_proposed
    return stats


def ensure_vector(y: np.ndarray) -> np.ndarray:
    """A 1-D C-contiguous float64 copy of ``y``."""
    return np.ascontiguousarray(np.asarray(y, dtype=np.float64).reshape(-1)).copy()
