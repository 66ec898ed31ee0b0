"""The reused factorisation as a CG preconditioner: on a stiff spring chain it solves each of
a sequence of slowly changing systems to the same tolerance as Jacobi in a few iterations,
keeps filtered (pinned) unknowns at zero, refactors once a solve takes too long, and a copy
restored from its state gives bit-identical solutions."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from motes.linalg import ReusedFactorization, filtered_cg


def _chain(n: int, stiffness: float) -> sp.csr_matrix:
    """``M + h² K`` of a chain of n unit masses and springs (h = 1): SPD and stiff."""
    laplacian = sp.diags([-np.ones(n - 1), 2 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1])
    return (sp.identity(n) + stiffness * laplacian).tocsr()


def test_few_iterations_on_slowly_changing_systems_and_the_jacobi_answer():
    rng = np.random.default_rng(0)
    free = np.ones(400)
    free[:3] = 0.0  # pinned
    factor = ReusedFactorization(refresh_iterations=10)
    for step in range(5):
        matrix = _chain(400, 5000.0 * (1.0 + 0.02 * step))
        b = rng.normal(size=400)
        jacobi = filtered_cg(matrix, b, free=free, diagonal=matrix.diagonal(), tolerance=1e-8)
        solve = filtered_cg(matrix, b, free=free, tolerance=1e-8,
                            preconditioner=factor.preconditioner(matrix, free))
        factor.solved(solve.iterations)
        assert solve.converged and jacobi.converged
        assert solve.iterations <= 10 < jacobi.iterations
        assert np.all(solve.x[:3] == 0.0)
        np.testing.assert_allclose(solve.x, jacobi.x, rtol=0, atol=1e-5 * np.abs(jacobi.x).max())
    assert factor.factorizations == 1


def test_a_system_that_moved_on_is_refactored_at_the_next_solve():
    factor = ReusedFactorization(refresh_iterations=2)
    b = np.ones(300)
    for stiffness in (1e3, 1e5, 1e5):
        matrix = _chain(300, stiffness)
        solve = filtered_cg(matrix, b, tolerance=1e-10,
                            preconditioner=factor.preconditioner(matrix, None))
        factor.solved(solve.iterations)
    assert factor.factorizations == 2  # the 1e5 system took > 2 iterations on the 1e3 factor


def test_a_restored_factorisation_gives_the_same_bits():
    matrix, b = _chain(200, 2000.0), np.linspace(-1.0, 1.0, 200)
    first = ReusedFactorization()
    first.preconditioner(matrix, None)
    second = ReusedFactorization()
    second.set_state(first.get_state())
    moved = _chain(200, 2100.0)
    a = filtered_cg(moved, b, tolerance=1e-12, preconditioner=first.preconditioner(moved, None))
    c = filtered_cg(moved, b, tolerance=1e-12, preconditioner=second.preconditioner(moved, None))
    assert a.iterations == c.iterations
    np.testing.assert_array_equal(a.x, c.x)


def test_a_system_too_large_to_factor_keeps_jacobi():
    assert ReusedFactorization(max_unknowns=100).preconditioner(_chain(200, 1.0), None) is None
