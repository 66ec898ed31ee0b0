"""Fluid surfaces: particles to closed triangle meshes (splashsurf, Yu & Turk kernels)."""

from motes.surface.mesh import SurfaceMesh
from motes.surface.reconstruction import KERNELS, SurfaceSettings, reconstruct

__all__ = ["KERNELS", "SurfaceMesh", "SurfaceSettings", "reconstruct"]
