"""Small shared solvers (the filtered conjugate gradient and its reused factorisation)."""

from motes.linalg.cg import CGResult, filtered_cg
from motes.linalg.factor import ReusedFactorization

__all__ = ["CGResult", "ReusedFactorization", "filtered_cg"]
