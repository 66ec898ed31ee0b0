"""``motes.integrate``: solve y' = f(t, y) with any registered method."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.ode.base import OdeSystem, Stepper
from motes.ode.driver import advance, ensure_vector
from motes.ode.registry import get_stepper

__all__ = ["FunctionSystem", "OdeResult", "integrate"]

RightHandSide = Callable[[float, NDArray[np.float64]], ArrayLike]


class FunctionSystem:
    """Wraps ``f(t, y) -> dy/dt`` (any array shape) as a state-owning ODE system.

    Parameters
    ----------
    f : callable
        Right-hand side on arrays shaped like ``y0``.
    y0 : array_like
        Initial state; copied.
    """

    def __init__(self, f: RightHandSide | OdeSystem, y0: ArrayLike) -> None:
        initial = np.asarray(y0, dtype=np.float64)
        self.shape = initial.shape
        self._y = ensure_vector(initial)
        self._f = f
        # Decided once: a runtime Protocol check costs more than a small derivative.
        self._is_system = isinstance(f, OdeSystem)

    def state(self) -> NDArray[np.float64]:
        return self._y

    def set_state(self, y: NDArray[np.float64]) -> None:
        self._y[:] = y

    def derivative(self, t: float, y: NDArray[np.float64], out: NDArray[np.float64]) -> None:
        if self._is_system:
            self._f.derivative(t, y, out)  # type: ignore[union-attr]
            return
        function = cast(RightHandSide, self._f)
        value = np.asarray(function(t, y.reshape(self.shape)), dtype=np.float64)
        if value.size != out.size:
            raise ValueError(
                f"f(t, y) returned {value.size} values for a state of {out.size}"
            )
        out[:] = value.reshape(-1)


@dataclass(kw_only=True)
class OdeResult:
    """Solution of :func:`integrate`.

    Attributes
    ----------
    t : ndarray, shape (m,)
        Times of the accepted steps, starting at ``t_span[0]`` and ending at ``t_span[1]``.
    y : ndarray, shape (m, *y0.shape)
        Solution at those times.
    nfev : int
        Derivative evaluations.
    n_accepted, n_rejected : int
        Step counts (``n_rejected`` is 0 for fixed-step methods).
    method : str
    """

    t: NDArray[np.float64]
    y: NDArray[np.float64]
    nfev: int
    n_accepted: int
    n_rejected: int
    method: str
    _extra: dict[str, object] = field(default_factory=dict, repr=False)


def integrate(
    f: RightHandSide | OdeSystem,
    y0: ArrayLike,
    t_span: tuple[float, float],
    *,
    dt: float | None = None,
    method: str | Stepper = "rk4",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    save_every: int = 1,
    max_steps: int = 100_000_000,
) -> OdeResult:
    """Integrate the initial-value problem ``y' = f(t, y)``, ``y(t0) = y0``.

    Parameters
    ----------
    f : callable or OdeSystem
        ``f(t, y)`` returning an array shaped like ``y``, or an object with
        ``derivative(t, y, out)`` on the flattened state.
    y0 : array_like
        Initial state, any shape. Symplectic methods (``symplectic_euler``, ``verlet``)
        read its flattened form as positions then velocities.
    t_span : (float, float)
        Start and end time.
    dt : float, optional
        Step size for fixed-step methods; first step for adaptive ones (guessed if None).
    method : str or Stepper
        A name from :data:`motes.ode.METHODS` or a stepper instance.
    rtol, atol : float
        Tolerances of adaptive methods.
    save_every : int
        Keep every n-th accepted step (the last one is always kept).
    max_steps : int
        Upper bound on attempted steps.

    Returns
    -------
    OdeResult

    Examples
    --------
    >>> import numpy as np, motes
    >>> res = motes.integrate(lambda t, y: -y, [1.0], (0.0, 1.0), dt=0.01, method="rk4")
    >>> bool(abs(res.y[-1, 0] - np.exp(-1)) < 1e-9)
    True
    """
    t0, t1 = (float(t_span[0]), float(t_span[1]))
    if not np.isfinite([t0, t1]).all() or t1 < t0:
        raise ValueError(f"t_span must be finite with t1 >= t0, got {t_span}")
    if save_every < 1:
        raise ValueError("save_every must be at least 1")
    stepper = get_stepper(method, rtol=rtol, atol=atol)
    system = FunctionSystem(f, y0)
    times, states = [t0], [system.state().copy()]
    counter = 0

    def record(t: float, _dt: float) -> bool:
        nonlocal counter
        counter += 1
        if counter % save_every == 0 or t == t1:
            times.append(t)
            states.append(system.state().copy())
        return False

    stats = advance(system, stepper, t0, t1, dt, post_step=record, max_steps=max_steps)
    if times[-1] != t1:
        times.append(t1)
        states.append(system.state().copy())
    y = np.stack(states).reshape((len(states), *system.shape))
    return OdeResult(
        t=np.array(times),
        y=y,
        nfev=stats.nfev,
        n_accepted=stats.accepted,
        n_rejected=stats.rejected,
        method=stepper.name,
    )
