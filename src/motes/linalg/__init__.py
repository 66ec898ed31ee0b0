"""Small shared solvers (the filtered conjugate gradient)."""

from motes.linalg.cg import CGResult, filtered_cg

__all__ = ["CGResult", "filtered_cg"]
