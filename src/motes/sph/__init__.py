"""Smoothed particle hydrodynamics: kernels (solvers follow, issue 7)."""

from motes.sph.kernels import KERNELS, Kernel

__all__ = ["KERNELS", "Kernel"]
