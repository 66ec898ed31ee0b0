"""Smoothed particle hydrodynamics: kernels and a weakly compressible fluid (issue 7, begun)."""

from motes.sph.kernels import KERNELS, Kernel

__all__ = ["KERNELS", "Kernel"]
