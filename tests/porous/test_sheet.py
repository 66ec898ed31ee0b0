"""Water along a porous sheet (a cloth's nodes), checked against Lucas–Washburn and Jurin.

* A horizontal strip fed from a water table at one end takes up water as √t (Lucas 1918,
  Washburn 1921): log–log slope 0.5 ± 0.05 (the issue's band).
* A vertical strip dipped in a water table rises as √t while the rise is small against
  its equilibrium height (slope 0.5 ± 0.05 over 0.01–0.05 s, where it stays below 1/10
  of that height; a 1 mm strip resolves it) and stalls where suction balances gravity:
  with the linear retention curve ``p_c = −p_e (1 − S)`` the potential ``p_c + ρ_w g z``
  is level when S falls from 1 at the table to 0 at ``H = p_e / (ρ_w g)`` (Jurin's
  height), so the water held above the table is that of a saturated column ``H / 2``
  high — within 10 % after two minutes, and rising by less than 1 % of it in the last
  10 s.
* Water is conserved to round-off (held + dripping − fed by the table), never negative,
  and moves with its momentum: the momentum it carries between nodes sums to zero.
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.cloth import cloth_grid
from motes.porous import MATERIALS, PorousSheet, edge_table

G = 9.81
MATERIAL = MATERIALS["cloth"].with_(permeability=1.5e-9, suction=3000.0)


def _strip(spacing: float, count: int, *, upright: bool) -> PorousSheet:
    """A strip 3 nodes wide hanging in the x–z plane, its lowest row in a water table;
    upright: gravity along the strip (−z), else across it (−y)."""
    grid = cloth_grid((3, count), spacing, np.zeros(3), vertical=True)
    width, area = grid.dual_cells(spacing)
    z = grid.position[:, 2]
    return PorousSheet(position=grid.position, edges=grid.structural, rest_length=spacing,
                       width=width, area=area, thickness=0.002, material=MATERIAL,
                       gravity=(0.0, 0.0, -G) if upright else (0.0, -G, 0.0),
                       reservoir=z <= z.min() + 1e-9)


def _wetted_height(sheet: PorousSheet, spacing: float) -> float:
    """Water held above the table over what a saturated metre of strip holds, m."""
    above = ~sheet.reservoir
    per_metre = sheet.capacity[above].sum() / (spacing * (sheet.n // 3 - 1))
    return float(sheet.water[above].sum() / per_metre)


def _rise(sheet: PorousSheet, spacing: float, step: float, seconds: float):
    times = np.arange(1, round(seconds / step) + 1) * step
    heights = []
    for _ in times:
        sheet.transport(step)
        assert np.all(sheet.water >= 0.0)
        heights.append(_wetted_height(sheet, spacing))
    return times, np.array(heights)


def test_edge_table_lists_each_nodes_edges():
    edges = np.array([[0, 1], [1, 2], [2, 0], [2, 3]])
    neighbours, table = edge_table(edges, np.array([1.0, 2.0, 3.0, 4.0]), 4)
    # Each node's edges as the first end, then as the second, in edge order.
    assert neighbours.tolist() == [[1, 2, -1], [2, 0, -1], [0, 3, 1], [2, -1, -1]]
    assert table.tolist() == [[1.0, 3.0, 0.0], [2.0, 1.0, 0.0], [3.0, 4.0, 2.0],
                              [4.0, 0.0, 0.0]]


def test_horizontal_strip_takes_up_water_as_root_t():
    sheet = _strip(0.002, 250, upright=False)
    times, heights = _rise(sheet, 0.002, 0.02, 2.0)
    early = times >= 0.1
    slope = np.polyfit(np.log(times[early]), np.log(heights[early]), 1)[0]
    assert abs(slope - 0.5) < 0.05, slope
    assert sheet.water[-3:].max() == 0.0  # the front never reached the far end


def test_vertical_strip_rises_as_root_t_early_and_stalls_at_jurins_height():
    fine = _strip(0.001, 400, upright=True)
    times, heights = _rise(fine, 0.001, 0.001, 0.05)
    height = MATERIAL.rise_height()
    assert heights[-1] < height / 2 / 10  # early: small against the equilibrium
    window = times >= 0.01
    slope = np.polyfit(np.log(times[window]), np.log(heights[window]), 1)[0]
    assert abs(slope - 0.5) < 0.05, slope

    coarse = _strip(0.005, 80, upright=True)  # 0.4 m: above H = 0.31 m
    start = coarse.total_water()
    times, heights = _rise(coarse, 0.005, 1.0, 120.0)
    assert heights[-1] == pytest.approx(height / 2, rel=0.10), (heights[-1], height / 2)
    assert heights[-1] - heights[-11] < 0.01 * height / 2  # stalled
    books = coarse.total_water() - start - coarse.supplied
    assert abs(books) < 1e-12 * coarse.capacity.sum()


def test_water_carries_its_momentum_between_nodes():
    sheet = _strip(0.005, 40, upright=True)
    rng = np.random.default_rng(3)
    sheet.place(sheet.position, rng.normal(size=(sheet.n, 3)))
    sheet.reservoir[...] = False
    sheet.water[:] = rng.uniform(0, 1, sheet.n) * sheet.capacity
    sheet.transport(0.5)
    moved = sheet.take_momentum()
    # Between nodes only (nothing saturated at the lowest row drips here).
    assert sheet.drip.sum() == 0.0
    scale = np.abs(moved).sum()
    assert scale > 0 and np.abs(moved.sum(axis=0)).max() < 1e-12 * scale
