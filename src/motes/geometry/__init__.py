"""Geometry shared by models and couplings: boundary-sample records, free bodies behind them."""

from motes.geometry.samples import BoundarySamples, FreeBodies

__all__ = ["BoundarySamples", "FreeBodies"]
