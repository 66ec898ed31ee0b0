"""Butcher tableaus: explicit Runge–Kutta methods as data.

A tableau ``(A, b, c)`` defines the stages

    k_i = f(t + c_i h, y + h Σ_j a_ij k_j),      y_{n+1} = y_n + h Σ_i b_i k_i,

and an embedded pair adds a second weight vector ``b_hat`` whose solution differs
from the main one by an estimate of the local error (Hairer, Nørsett & Wanner,
*Solving ODEs I*, §II.4).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "BOGACKI_SHAMPINE_23",
    "DORMAND_PRINCE_45",
    "EULER",
    "HEUN",
    "MIDPOINT",
    "RK4",
    "ButcherTableau",
    "TableauError",
]


class TableauError(ValueError):
    """A Butcher tableau breaks one of the consistency conditions."""


@dataclass(frozen=True, kw_only=True)
class ButcherTableau:
    """An explicit Runge–Kutta method.

    Parameters
    ----------
    name : str
        Human-readable name.
    a : array_like, shape (s, s)
        Stage coefficients; strictly lower triangular for an explicit method.
    b : array_like, shape (s,)
        Weights of the propagated solution.
    c : array_like, shape (s,)
        Stage times as fractions of the step.
    order : int
        Classical order of the propagated solution.
    b_hat : array_like, shape (s,), optional
        Weights of the embedded solution (adaptive pairs only).
    error_order : int, optional
        Order of the embedded solution.
    fsal : bool
        First same as last: the final stage equals the first stage of the next step.

    Raises
    ------
    TableauError
        If the tableau is not explicit, row sums differ from ``c``, or the weights do not
        sum to one.
    """

    name: str
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    order: int
    b_hat: NDArray[np.float64] | None = None
    error_order: int | None = None
    fsal: bool = False
    _tol: float = field(default=1e-13, repr=False)

    def __post_init__(self) -> None:
        # Freeze plain lists into read-only float arrays so a tableau cannot be edited by accident.
        for name in ("a", "b", "c", "b_hat"):
            value = getattr(self, name)
            if value is None:
                continue
            array = np.array(value, dtype=np.float64)
            array.flags.writeable = False
            object.__setattr__(self, name, array)
        self.validate()

    @classmethod
    def define(
        cls,
        *,
        name: str,
        a: ArrayLike,
        b: ArrayLike,
        c: ArrayLike,
        order: int,
        b_hat: ArrayLike | None = None,
        error_order: int | None = None,
        fsal: bool = False,
    ) -> ButcherTableau:
        """Build a tableau from nested lists (or arrays) of coefficients."""
        return cls(
            name=name, a=np.asarray(a, dtype=np.float64), b=np.asarray(b, dtype=np.float64),
            c=np.asarray(c, dtype=np.float64), order=order,
            b_hat=None if b_hat is None else np.asarray(b_hat, dtype=np.float64),
            error_order=error_order, fsal=fsal,
        )

    @property
    def stages(self) -> int:
        """Number of stages ``s``."""
        return int(self.b.shape[0])

    @property
    def embedded(self) -> bool:
        """Whether the tableau carries an embedded error estimate."""
        return self.b_hat is not None

    @property
    def error_weights(self) -> NDArray[np.float64]:
        """``b - b_hat``, shape (s,): weights of the local error estimate."""
        if self.b_hat is None:
            raise TableauError(f"{self.name}: tableau has no embedded weights")
        return np.asarray(self.b - self.b_hat)

    def validate(self) -> None:
        """Check the shape, explicitness and consistency conditions.

        Raises
        ------
        TableauError
            Naming the condition that fails.
        """
        s = self.b.shape[0]
        if self.a.shape != (s, s) or self.c.shape != (s,):
            raise TableauError(f"{self.name}: a must be ({s}, {s}) and c ({s},)")
        if np.any(np.triu(self.a) != 0.0):
            raise TableauError(f"{self.name}: a must be strictly lower triangular (explicit)")
        row_sums = self.a.sum(axis=1)
        if not np.allclose(row_sums, self.c, rtol=0.0, atol=self._tol):
            raise TableauError(f"{self.name}: row sums of a {row_sums} differ from c {self.c}")
        if abs(self.b.sum() - 1.0) > self._tol:
            raise TableauError(f"{self.name}: weights b sum to {self.b.sum()!r}, not 1")
        if self.b_hat is not None:
            if self.b_hat.shape != (s,):
                raise TableauError(f"{self.name}: b_hat must have shape ({s},)")
            if abs(self.b_hat.sum() - 1.0) > self._tol:
                raise TableauError(f"{self.name}: weights b_hat sum to {self.b_hat.sum()!r}, not 1")
            if self.error_order is None:
                raise TableauError(f"{self.name}: an embedded tableau needs error_order")
        if self.fsal and not (
            np.allclose(self.a[-1], self.b, atol=self._tol) and self.c[-1] == 1.0
        ):
            raise TableauError(f"{self.name}: fsal requires the last row of a to equal b")


EULER = ButcherTableau.define(name="Euler", a=[[0.0]], b=[1.0], c=[0.0], order=1)

MIDPOINT = ButcherTableau.define(
    name="explicit midpoint", a=[[0.0, 0.0], [0.5, 0.0]], b=[0.0, 1.0], c=[0.0, 0.5], order=2
)

HEUN = ButcherTableau.define(
    name="Heun", a=[[0.0, 0.0], [1.0, 0.0]], b=[0.5, 0.5], c=[0.0, 1.0], order=2
)

RK4 = ButcherTableau.define(
    name="classical Runge–Kutta",
    a=np.array([[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, 1.0, 0]], dtype=np.float64),
    b=[1 / 6, 1 / 3, 1 / 3, 1 / 6],
    c=[0.0, 0.5, 0.5, 1.0],
    order=4,
)

# Bogacki & Shampine, "A 3(2) pair of Runge–Kutta formulas", Appl. Math. Lett. 2(4), 1989.
BOGACKI_SHAMPINE_23 = ButcherTableau.define(
    name="Bogacki–Shampine 3(2)",
    a=np.array(
        [[0, 0, 0, 0], [1 / 2, 0, 0, 0], [0, 3 / 4, 0, 0], [2 / 9, 1 / 3, 4 / 9, 0]],
        dtype=np.float64,
    ),
    b=[2 / 9, 1 / 3, 4 / 9, 0.0],
    b_hat=[7 / 24, 1 / 4, 1 / 3, 1 / 8],
    c=[0.0, 1 / 2, 3 / 4, 1.0],
    order=3,
    error_order=2,
    fsal=True,
)

# Dormand & Prince, "A family of embedded Runge–Kutta formulae", J. Comp. Appl. Math. 6(1), 1980.
DORMAND_PRINCE_45 = ButcherTableau.define(
    name="Dormand–Prince 5(4)",
    a=np.array([
        [0, 0, 0, 0, 0, 0, 0],
        [1 / 5, 0, 0, 0, 0, 0, 0],
        [3 / 40, 9 / 40, 0, 0, 0, 0, 0],
        [44 / 45, -56 / 15, 32 / 9, 0, 0, 0, 0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0, 0, 0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0, 0],
        [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0],
    ], dtype=np.float64),
    b=[35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0],
    b_hat=[5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40],
    c=[0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1],
    order=5,
    error_order=4,
    fsal=True,
)
