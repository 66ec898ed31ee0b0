"""Geometry shared by models and couplings: boundary-sample records."""

from motes.geometry.samples import BoundarySamples

__all__ = ["BoundarySamples"]
