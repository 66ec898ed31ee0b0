"""The Jacobians' precomputed pattern assembles the same matrix as the direct COO
assembly — repeated pairs (two springs on one pair) and both orders of a pair included —
with sorted column indices, in 2-D and 3-D."""

from __future__ import annotations

import numpy as np
import pytest

from motes.forces.jacobians import BlockPattern, block_matrix


@pytest.mark.parametrize("dim", [2, 3])
def test_the_pattern_assembles_the_direct_matrix(dim):
    rng = np.random.default_rng(5)
    n = 30
    pairs = rng.integers(0, n, size=(120, 2))
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    pairs = np.vstack([pairs, pairs[:5], pairs[5:10, ::-1]])  # repeated and reversed pairs
    blocks = rng.normal(size=(len(pairs), dim, dim))
    direct = block_matrix(pairs, blocks, n)
    assembled = BlockPattern.of(pairs, n, dim).matrix(blocks)
    assert assembled.has_sorted_indices
    np.testing.assert_array_equal(assembled.indptr, direct.indptr)
    np.testing.assert_array_equal(assembled.indices, direct.indices)
    np.testing.assert_allclose(assembled.data, direct.data, rtol=0, atol=1e-13)
