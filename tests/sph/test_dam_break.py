"""``dam-break-2d`` against Koshizuka & Oka's MPS solution and Martin & Moyce's experiment,
for both pressure solvers, and its walls without their safety net.

* MPS (Koshizuka & Oka 1996, the same column: a = 0.146 m, height 2a): the front is within
  ±5 % of every MPS point with T ≤ 3 (the issue's band; measured at a/20: worst 4.1 %
  DFSPH, 3.6 % WCSPH).
* Martin & Moyce (1952, Fig. 3, n² = 2): every simulation leads the experiment, whose gate
  took time to open; that lead is a documented offset (docs/sph.md), not a tolerance, so
  only its sign is checked (no point more than 5 % behind). An upper bound of +20 % was
  held until 2026-12-22; the converged DFSPH front (a/80) itself reads +20.4 % at
  T = 1.21, so it was not a property of the solution.
* Leaks: every fluid tank also has a restitution-0 box at its inner faces behind the
  boundary samples (a safety net for a lone particle too fast for the pressure), so counting
  particles outside the tank with it cannot fail. The walls are tested without it
  (``container.safety_net = false``): for 1 s, through the surge's run up the far wall and
  back, no particle's centre may pass the walls' first layer of samples, half a spacing
  behind the inner faces (past it, that layer pushes a particle outwards), and none is lost.
  Measured: DFSPH 0.06 spacing past the faces at most, WCSPH 0.12 (a/20; 0.12 at a/40 too);
  with the walls' sample volumes scaled by 0.7, WCSPH lost particles through the floor.
  WCSPH's centres reach the faces because its state equation is clamped at ρ0: a spreading
  layer stretched below ρ0 has no pressure, and only the samples' density, rising as a
  particle comes near, pushes it back. With the net, DFSPH's never fires (0 at a/20).
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.lab.dam_break import KOSHIZUKA_OKA_MPS, WIDTH, front_curve, martin_moyce
from motes.scene.build import build_scene
from motes.scene.load import load_scene
from motes.sph import PRESSURE_SOLVERS


def test_reference_data_up_to_t3():
    T, Z = martin_moyce(3.0)
    assert len(T) == 9 and np.all(np.diff(T) > 0) and T.max() <= 3.0
    assert Z[0] == pytest.approx(1.217) and np.all(np.diff(Z) > 0)
    T, Z = (np.array(v) for v in KOSHIZUKA_OKA_MPS)
    assert len(T) == len(Z) == 18 and np.all(np.diff(T) > 0) and np.all(np.diff(Z) > 0)


@pytest.mark.parametrize("solver", sorted(PRESSURE_SOLVERS))
def test_surge_front_follows_mps_and_leads_the_experiment(solver):
    curve = front_curve(resolution=20, solver=solver, until=3.0)
    mps = curve.deviation_from_mps(3.0)
    assert np.all(np.abs(mps) <= 0.05), mps
    assert np.all(curve.deviation(3.0) >= -0.05), curve.deviation(3.0)
    if solver == "dfsph":
        assert curve.caught == 0  # the safety net never fired
    assert curve.particles == 20 * 40  # no particle created or lost
    assert curve.Z[0] == pytest.approx(1.0 - 0.5 / 20)  # the column's last particle centre


@pytest.mark.parametrize("solver", sorted(PRESSURE_SOLVERS))
def test_the_walls_hold_the_water_without_the_safety_net(solver):
    spacing = WIDTH / 20
    loaded = load_scene("dam-break-2d", (f"fluid.spacing={spacing}", f"fluid.solver={solver}",
                                         "container.safety_net=false", "simulation.fps=20",
                                         "simulation.frames=20"))
    world = build_scene(loaded.scene).world
    water = world.primary.particles  # type: ignore[attr-defined]
    assert not world.primary.system.colliders  # type: ignore[attr-defined]
    lower = np.asarray(loaded.scene.container.lower)
    upper = np.asarray(loaded.scene.container.upper)
    deepest = -np.inf
    for _ in range(20):  # 1 s
        world.advance_frame()
        position = water.position[:water.n]
        deepest = max(deepest, float(np.maximum(lower - position, position - upper).max()))
    assert water.n == 20 * 40
    assert deepest < 0.5 * spacing, deepest / spacing
