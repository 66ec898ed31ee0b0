"""The cell grid: every point sorted into the cell that holds it, cells in ascending index
order, and the grid coarsened instead of allocating a cell per metre of a far-flung drop."""

from __future__ import annotations

import numpy as np

from motes.neighbors import CellGrid


def _cells_of(grid: CellGrid) -> np.ndarray:
    index = np.floor((grid.sorted_position - grid.lower) / grid.size).astype(np.int64)
    index = np.minimum(index, grid.cells - 1)
    return (index[:, 0] * grid.cells[1] + index[:, 1]) * grid.cells[2] + index[:, 2]


def test_every_point_lies_in_its_cell_in_index_order():
    x = np.random.default_rng(0).uniform(-1.0, 2.0, (2000, 3))
    grid = CellGrid.of(x, 0.3)
    assert grid.size == 0.3
    assert sorted(grid.order) == list(range(len(x)))
    np.testing.assert_array_equal(grid.sorted_position, x[grid.order])
    cell = _cells_of(grid)
    for c in range(int(np.prod(grid.cells))):
        held = grid.order[grid.offsets[c]:grid.offsets[c + 1]]
        assert np.all(cell[grid.offsets[c]:grid.offsets[c + 1]] == c)
        assert np.all(np.diff(held) > 0)  # ascending: sums over a cell run in a fixed order


def test_a_far_flung_point_coarsens_the_grid_instead_of_allocating_it():
    x = np.vstack([np.random.default_rng(1).uniform(0.0, 0.1, (100, 3)), [[1e4, 1e4, 1e4]]])
    grid = CellGrid.of(x, 0.01)
    assert np.prod(grid.cells) <= 8 * len(x)
    assert grid.size > 0.01
    assert np.all(_cells_of(grid) == np.sort(_cells_of(grid)))
