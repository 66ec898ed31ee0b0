"""``dam-break-2d`` against Koshizuka & Oka's MPS solution and Martin & Moyce's experiment,
for both pressure solvers, and its walls without their safety net.

* MPS (Koshizuka & Oka 1996, the same column: a = 0.146 m, height 2a): the front is within
  ±5 % of every MPS point with T ≤ 3 (the issue's band; measured at a/20: worst 4.1 %
  DFSPH, 4.2 % WCSPH).
* Martin & Moyce (1952, Fig. 3, n² = 2): every simulation leads the experiment, whose gate
  took time to open; that lead is a documented offset (docs/sph.md), checked to stay within
  −5 % … +20 % (a/20: +4.5 … +17 %).
* Leaks: every fluid scene has a restitution-0 box at the tank's inner faces behind the
  boundary samples (a safety net for a lone particle too fast for the pressure), so
  counting particles outside the tank cannot fail. Instead the net's own contacts are
  counted: the boundary samples must hold every particle, so it never fires. DFSPH holds
  (0 at a/20); WCSPH does not yet (~1,000 contacts at a/20, 2,342 at a/40): the surge's tip
  particles have too few neighbours, their density is clamped to ρ0, so their pressure —
  and with it the boundary's push (Akinci et al. 2012 mirror the particle's own pressure)
  — is zero and gravity takes them to the floor's plane. A strict xfail until fixed.
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.lab.dam_break import KOSHIZUKA_OKA_MPS, front_curve, martin_moyce
from motes.sph import PRESSURE_SOLVERS


def test_reference_data_up_to_t3():
    T, Z = martin_moyce(3.0)
    assert len(T) == 9 and np.all(np.diff(T) > 0) and T.max() <= 3.0
    assert Z[0] == pytest.approx(1.217) and np.all(np.diff(Z) > 0)
    T, Z = (np.array(v) for v in KOSHIZUKA_OKA_MPS)
    assert len(T) == len(Z) == 18 and np.all(np.diff(T) > 0) and np.all(np.diff(Z) > 0)


@pytest.mark.parametrize("solver", sorted(PRESSURE_SOLVERS))
def test_surge_front_follows_mps_and_leads_the_experiment_and_nothing_reaches_a_wall(solver):
    curve = front_curve(resolution=20, solver=solver, until=3.0)
    mps = curve.deviation_from_mps(3.0)
    assert np.all(np.abs(mps) <= 0.05), mps
    experiment = curve.deviation(3.0)
    assert np.all((experiment >= -0.05) & (experiment <= 0.20)), experiment
    if solver == "wcsph":
        assert curve.caught > 0
        pytest.xfail("WCSPH's clamped pressure lets the surge's tip reach the floor's plane "
                     f"({curve.caught} safety-net contacts; docs/sph.md)")
    assert curve.caught == 0  # the safety net never fired
    assert curve.particles == 20 * 40  # no particle created or lost
    assert curve.Z[0] == pytest.approx(1.0 - 0.5 / 20)  # the column's last particle centre
