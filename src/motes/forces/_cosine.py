"""A cosine that LLVM can vectorise: the flows' Fourier modes call it millions of times a step.

Numba calls libm's ``cos`` one value at a time (it vectorises it only with Intel's SVML
runtime, not a motes dependency). This one is plain arithmetic with no branch, so a loop
of it runs four values at a time under AVX2.

The method is fdlibm's (Sun Microsystems, 1993; the algorithm of ``k_sin.c``, ``k_cos.c``
and ``e_rem_pio2.c``, whose minimax coefficients are used here):

* reduce: ``n = rint(x · 2/π)``, ``r = x − n π/2`` with π/2 split in three parts
  (Cody & Waite 1980), exact products while ``|n| < 2²⁰``;
* on ``|r| ≤ π/4``: ``sin r = r + r³ S(r²)`` and ``cos r = 1 − r²/2 + r⁴ C(r²)``, degree-6
  polynomials ``S`` and ``C``;
* ``cos x`` is ``cos r, −sin r, −cos r, sin r`` for ``n mod 4 = 0, 1, 2, 3``.

Within 2 ulp of libm for ``|x| < 10⁶`` (``tests/forces/test_cosine.py``); past that the
reduction loses bits gradually (the flows' phases are ``k·x + ω t``, far smaller).
"""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["cosine"]

_TWO_OVER_PI = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e+00  # the first 33 bits of π/2
_PIO2_2 = 6.07710050630396597660e-11  # the next 33
_PIO2_3 = 2.02226624871116645580e-21  # and the next
_S = (-1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04,
      2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10)
_C = (4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05,
      -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11)


@nb.njit(inline="always")
def cosine(x: float) -> float:
    """``cos x`` (x in radians) without a branch."""
    n = np.rint(x * _TWO_OVER_PI)
    r = ((x - n * _PIO2_1) - n * _PIO2_2) - n * _PIO2_3
    z = r * r
    sine = r + r * z * (_S[0] + z * (_S[1] + z * (_S[2] + z * (_S[3] + z * (
        _S[4] + z * _S[5])))))
    cosine_r = 1.0 - (0.5 * z - z * z * (_C[0] + z * (_C[1] + z * (_C[2] + z * (
        _C[3] + z * (_C[4] + z * _C[5]))))))
    quadrant = np.int64(n) & 3
    value = sine if quadrant & 1 else cosine_r
    # + for quadrants 0 and 3, − for 1 and 2.
    return -value if (quadrant + 1) & 2 else value
