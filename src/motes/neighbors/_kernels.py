"""Numba kernels of the cell-list neighbour search.

Particles are sorted into cells of side ≥ the search radius with a counting sort; each
particle then gathers the candidates of its 3^d surrounding cells, so every list is built
by one thread without write races and in a fixed order.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from motes.neighbors.images import nearest_image


@nb.njit(cache=True, inline="always")
def _wrap(value, length):
    """Minimum-image displacement along a periodic axis, for any separation."""
    return value - length * np.floor(value / length + 0.5)


@nb.njit(cache=True)
def cell_sort(position, lower, cell_size, cells, periodic, box):
    """Counting sort of particles by cell: (cell of each particle, cell offsets, order).

    Along periodic axes positions are wrapped into the box first; along open axes they are
    clamped into the first or last cell.
    """
    n, dim = position.shape
    total = 1
    for k in range(dim):
        total *= cells[k]
    cell_of = np.empty(n, dtype=np.int64)
    counts = np.zeros(total + 1, dtype=np.int64)
    for i in range(n):
        index = 0
        for k in range(dim):
            offset = position[i, k] - lower[k]
            if periodic[k]:
                offset -= box[k] * np.floor(offset / box[k])
            c = int(np.floor(offset / cell_size[k]))
            c = min(max(c, 0), cells[k] - 1)
            index = index * cells[k] + c
        cell_of[i] = index
        counts[index + 1] += 1
    offsets = np.cumsum(counts)
    fill = offsets[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        order[fill[cell_of[i]]] = i
        fill[cell_of[i]] += 1
    return cell_of, offsets, order


@nb.njit(cache=True, inline="always")
def _visit(p, sorted_position, cell_of_sorted, offsets, order, table, periodic, box, radius_sq,
           out, count, end, write):
    """Count (write=False) or store (write=True) the neighbours of the ``p``-th sorted particle.

    Positions are read in cell order, so each candidate cell is a contiguous block of memory.
    A store never passes ``end`` (the row's end from the counting pass): a pair exactly at
    the radius must not be counted once and stored twice.
    """
    dim = sorted_position.shape[1]
    found = 0
    x0 = sorted_position[p, 0]
    x1 = sorted_position[p, 1]
    x2 = sorted_position[p, 2] if dim == 3 else 0.0
    for slot in range(table.shape[1]):
        cell = table[cell_of_sorted[p], slot]
        if cell < 0:
            break
        for q in range(offsets[cell], offsets[cell + 1]):
            if q == p:
                continue
            d0 = x0 - sorted_position[q, 0]
            d1 = x1 - sorted_position[q, 1]
            d2 = x2 - sorted_position[q, 2] if dim == 3 else 0.0
            if periodic[0]:
                d0 = nearest_image(d0, box[0])
            if periodic[1]:
                d1 = nearest_image(d1, box[1])
            if dim == 3 and periodic[2]:
                d2 = nearest_image(d2, box[2])
            if d0 * d0 + d1 * d1 + d2 * d2 < radius_sq:
                if write:
                    if count + found >= end:
                        return found
                    out[count + found] = order[q]
                found += 1
    return found


@nb.njit(parallel=True, fastmath=False, cache=True)
def build_lists(position, cell_of, offsets, order, table, periodic, box, radius, max_pairs):
    """CSR neighbour lists ``(starts (n+1,), neighbours)`` by a counting pass and a filling
    pass, with the nearest image taken per pair (works for any number of cells). With more
    than ``max_pairs`` pairs the counting pass ends it: ``neighbours`` comes back empty.

    No fastmath: both passes must decide every pair alike, and with contraction or
    reassociation a pair at exactly the radius (lattices have many) could be inside in
    one pass and outside in the other — the filling pass then wrote past its row (another
    particle's neighbours, or the heap). The store is also bounded by the row (``_visit``).
    """
    n = position.shape[0]
    radius_sq = radius * radius
    sorted_position = np.empty_like(position)
    cell_of_sorted = np.empty(n, dtype=np.int64)
    for p in nb.prange(n):
        sorted_position[p] = position[order[p]]
        cell_of_sorted[p] = cell_of[order[p]]
    counts = np.zeros(n + 1, dtype=np.int64)
    dummy = np.empty(0, dtype=np.int64)
    for p in nb.prange(n):
        counts[order[p] + 1] = _visit(p, sorted_position, cell_of_sorted, offsets, order, table,
                                      periodic, box, radius_sq, dummy, 0, 0, False)
    starts = np.cumsum(counts)
    if starts[-1] > max_pairs:
        return starts, np.empty(0, dtype=np.int64)
    neighbours = np.empty(starts[-1], dtype=np.int64)
    for p in nb.prange(n):
        _visit(p, sorted_position, cell_of_sorted, offsets, order, table, periodic, box,
               radius_sq, neighbours, starts[order[p]], starts[order[p] + 1], True)
    return starts, neighbours


@nb.njit(parallel=True, cache=True)
def max_displacement_sq(position, reference, periodic, box):
    """Largest squared displacement since the lists were built (minimum image)."""
    n, dim = position.shape
    worst = np.zeros(n)
    for i in nb.prange(n):
        total = 0.0
        for k in range(dim):
            d = position[i, k] - reference[i, k]
            if periodic[k]:
                d = _wrap(d, box[k])
            total += d * d
        worst[i] = total
    return worst.max() if n else 0.0


@nb.njit(cache=True)
def neighbour_cells(cells, periodic, reach, box):
    """For every cell, the distinct cells within ``reach`` cells per axis, and their shifts.

    Returns ``(table, shifts)`` of shapes (cells, (2·reach + 1)^d) and (…, 3); ``−1`` pads
    the table. Cells of side ≥ r/reach make each block complete. With at least
    ``2·reach + 1`` cells along every periodic axis each neighbour cell appears once and all
    of its atoms share one periodic image, ``x_j + shift``; with fewer, repeated cells are
    dropped and the shifts are not meaningful (the caller then takes the nearest image per
    pair).
    """
    dim = cells.shape[0]
    total = 1
    for k in range(dim):
        total *= cells[k]
    width = 2 * reach + 1
    span = width**dim
    repeats = False
    for k in range(dim):
        if periodic[k] and cells[k] < width:
            repeats = True
    table = np.full((total, span), -1, dtype=np.int64)
    shifts = np.zeros((total, span, 3))
    coords = np.empty(dim, dtype=np.int64)
    for home in range(total):
        rest = home
        for k in range(dim - 1, -1, -1):
            coords[k] = rest % cells[k]
            rest //= cells[k]
        used = 0
        for combo in range(span):
            code = combo
            index = 0
            valid = True
            shift = np.zeros(3)
            for k in range(dim):
                c = coords[k] + code % width - reach
                code //= width
                if c < 0 or c >= cells[k]:
                    if not periodic[k]:
                        valid = False
                        break
                    shift[k] = box[k] if c >= cells[k] else -box[k]
                    c %= cells[k]
                index = index * cells[k] + c
            if not valid:
                continue
            duplicate = False
            for slot in range(used if repeats else 0):
                if table[home, slot] == index:
                    duplicate = True
            if not duplicate:
                table[home, used] = index
                shifts[home, used] = shift
                used += 1
    return table, shifts


@nb.njit(parallel=True, fastmath=True, cache=True)
def build_rows_by_cell(sorted_position, offsets, order, table, shifts, radius, capacity, rows):
    """One pass over home cells into fixed rows ``rows`` (≥ n·capacity, its first n·capacity
    entries overwritten where lists reach); returns (counts (n+1,), rows).

    Each home cell copies its candidates — the atoms of its stencil cells, shifted to
    their periodic images — into one contiguous buffer; each of its atoms then marks the
    candidates in range in a branch-free pass and compacts them. In a melted LJ liquid the
    in-range test is a coin toss that a branch predictor loses: 82 ms for 32,000 atoms on
    one core when tested and stored cell by cell, 52 ms like this. Neighbours keep the
    stencil order.
    """
    n = sorted_position.shape[0]
    dim = sorted_position.shape[1]
    radius_sq = radius * radius
    counts = np.zeros(n + 1, dtype=np.int64)
    cells = offsets.shape[0] - 1
    fullest = 0
    for cell in range(cells):
        fullest = max(fullest, offsets[cell + 1] - offsets[cell])
    span = table.shape[1] * fullest
    for cell in nb.prange(cells):
        if offsets[cell] == offsets[cell + 1]:
            continue
        b0 = np.empty(span)
        b1 = np.empty(span)
        b2 = np.zeros(span)
        slot_of = np.empty(span, dtype=np.int64)
        original = np.empty(span, dtype=np.int64)
        keep = np.empty(span, dtype=np.int64)
        found_here = np.empty(span, dtype=np.int64)
        m = 0
        for slot in range(table.shape[1]):
            other = table[cell, slot]
            if other < 0:
                break
            s0 = shifts[cell, slot, 0]
            s1 = shifts[cell, slot, 1]
            s2 = shifts[cell, slot, 2]
            for q in range(offsets[other], offsets[other + 1]):
                b0[m] = sorted_position[q, 0] + s0
                b1[m] = sorted_position[q, 1] + s1
                if dim == 3:
                    b2[m] = sorted_position[q, 2] + s2
                slot_of[m] = q
                original[m] = order[q]
                m += 1
        for p in range(offsets[cell], offsets[cell + 1]):
            x0 = sorted_position[p, 0]
            x1 = sorted_position[p, 1]
            x2 = sorted_position[p, 2] if dim == 3 else 0.0
            for k in range(m):
                d0 = x0 - b0[k]
                d1 = x1 - b1[k]
                d2 = x2 - b2[k]
                keep[k] = (np.int64(d0 * d0 + d1 * d1 + d2 * d2 < radius_sq)
                           & np.int64(slot_of[k] != p))
            found = 0
            for k in range(m):
                found_here[found] = original[k]
                found += keep[k]
            i = order[p]
            counts[i + 1] = found
            base = i * capacity
            for k in range(min(found, capacity)):
                rows[base + k] = found_here[k]
    return counts, rows


@nb.njit(parallel=True, cache=True)
def compact_rows(counts, rows, capacity):
    """CSR ``(starts, neighbours)`` from fixed-size rows."""
    n = counts.shape[0] - 1
    starts = np.cumsum(counts)
    neighbours = np.empty(starts[-1], dtype=np.int64)
    for i in nb.prange(n):
        for q in range(starts[i + 1] - starts[i]):
            neighbours[starts[i] + q] = rows[i * capacity + q]
    return starts, neighbours


@nb.njit(cache=True)
def bounds(position):
    """Per-axis minimum and maximum of ``position`` (n ≥ 1, d) in one pass.

    NumPy's ``min(axis=0)`` of an (n, 3) array walks it at ~40 ns an element.
    """
    dim = position.shape[1]
    low = position[0].copy()
    high = position[0].copy()
    for i in range(1, position.shape[0]):
        for k in range(dim):
            value = position[i, k]
            if value < low[k]:
                low[k] = value
            elif value > high[k]:
                high[k] = value
    return low, high
