"""``dam-break-2d`` against Martin & Moyce (1952, Fig. 3), for both pressure solvers.

Data: Martin, J. C. & Moyce, W. J., "An experimental study of the collapse of liquid
columns on a rigid horizontal plane", Phil. Trans. R. Soc. Lond. A 244 (1952) 312–324,
Fig. 3, n² = 2 (see :mod:`motes.lab.dam_break`). Stated tolerance: the simulated front
is within 20 % of every measured point with T ≤ 3 and not behind it by more than 5 %.
SPH and grid solvers alike run ahead of these measurements (the experiment's gate took
time to open); from a/20 to a/80 motes leads by 9–20 % (docs/sph.md has the study).
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.lab.dam_break import front_curve, martin_moyce
from motes.sph import PRESSURE_SOLVERS


def test_martin_moyce_points_up_to_t3():
    T, Z = martin_moyce(3.0)
    assert len(T) == 9 and np.all(np.diff(T) > 0) and T.max() <= 3.0
    assert Z[0] == pytest.approx(1.217) and np.all(np.diff(Z) > 0)


@pytest.mark.parametrize("solver", sorted(PRESSURE_SOLVERS))
def test_surge_front_follows_martin_moyce_and_nothing_leaks(solver):
    curve = front_curve(resolution=20, solver=solver, until=3.0)
    deviation = curve.deviation(3.0)
    assert np.all(np.abs(deviation) < 0.20), deviation
    assert np.all(deviation > -0.05), deviation
    assert curve.leaked == 0
    assert curve.particles == 20 * 40  # no particle created or lost
    assert curve.Z[0] == pytest.approx(1.0 - 0.5 / 20)  # the column's last particle centre
