"""Numba kernels of :mod:`motes.state`: removing particles in place."""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True)
def compact_rows(source, alive, target):
    """Copy the rows of ``source`` (n, w) where ``alive`` into the first rows of ``target``
    (≥ count alive, w), in order; returns how many.

    One forward pass, so ``target`` may be ``source`` itself or any view that starts at or
    before it in memory (a row never lands after the place it is read from): the
    particles' velocities move down the state block as the positions shrink.
    """
    kept = 0
    for i in range(source.shape[0]):
        if alive[i]:
            for k in range(source.shape[1]):
                target[kept, k] = source[i, k]
            kept += 1
    return kept


@nb.njit(parallel=True, cache=True)
def compact_each_in_place(arrays, alive):
    """:func:`compact_rows` of every array of ``arrays`` (a typed list of (n, w) float64
    arrays) into itself, the arrays shared among the threads: each is one serial pass,
    and the passes are independent."""
    for j in nb.prange(len(arrays)):
        array = arrays[np.int64(j)]  # prange counts in uint64; a typed list wants int64
        compact_rows(array, alive, array)
