"""Numba kernel of :mod:`motes.state`: removing particles in place."""

from __future__ import annotations

import numba as nb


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
