"""Fluid particles to a surface mesh: splashsurf's pipeline, or anisotropic kernels.

Both paths take the colour field ``c(x) = Σ_j V_j W_j(x)`` (``V_j = m/ρ_j``, ρ_j the
particle's SPH density) and extract its iso-surface ``c = iso`` by marching cubes
(Lorensen & Cline 1987), as splashsurf does (Löschner et al., "Weighted Laplacian
smoothing for surface reconstruction of particle-based fluids", VMV 2023):

* ``isotropic``: pysplashsurf's own reconstruction pipeline (spheres of support 2h);
* ``anisotropic``: Yu & Turk's (2013) ellipsoids (:mod:`motes.surface.kernels`),
  evaluated on a dense grid in Numba and handed to pysplashsurf's marching cubes — thin
  sheets and flat pools stay flat, lone particles make small drops, not blobs.

Either way the mesh comes back in canonical order (:meth:`SurfaceMesh.canonical`) with the
particles' velocity interpolated onto its vertices.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motes.neighbors import CellGrid
from motes.surface import _kernels
from motes.surface.kernels import (
    NEIGHBOURHOOD,
    ParticleKernels,
    anisotropic_kernels,
    neighbourhoods,
)
from motes.surface.mesh import SurfaceMesh

__all__ = ["KERNELS", "SurfaceSettings", "reconstruct"]

KERNELS = ("anisotropic", "isotropic")


@dataclass(frozen=True, kw_only=True)
class SurfaceSettings:
    """How to mesh a fluid.

    Parameters
    ----------
    kernel : {"anisotropic", "isotropic"}
    smoothing_length : float
        h in particle radii (splashsurf's ``-l``; support 2h).
    cube_size : float
        Marching-cubes cell in particle radii (splashsurf's ``-c``); smaller is finer.
    iso : float
        Iso-value of the colour field (splashsurf's ``-t``).
    smoothing_iterations : int, optional
        Weighted Laplacian smoothing of the mesh (Löschner et al. 2023: weights from the
        particles near each vertex keep edges, thin sheets and drops from shrinking while
        flat parts are smoothed). None: 5 for the isotropic mesh (splashsurf's weights;
        a resting block keeps −1.7 % of its volume, 25 would lose 4.3 %) and 20 for the
        anisotropic one (:func:`feature_weights`; a jittered pool's top 30 % flatter than
        splashsurf's, its volume within 0.5 %).
    max_cells : int
        Refuse a dense grid larger than this (the anisotropic path), instead of running
        out of memory.
    """

    kernel: str = "anisotropic"
    smoothing_length: float = 2.0
    cube_size: float = 0.75
    iso: float = 0.6
    smoothing_iterations: int | None = None
    max_cells: int = 200_000_000

    def iterations(self) -> int:
        """Smoothing iterations for this kernel (its default where not given)."""
        if self.smoothing_iterations is not None:
            return self.smoothing_iterations
        return 20 if self.kernel == "anisotropic" else 5

    def __post_init__(self) -> None:
        if self.kernel not in KERNELS:
            raise ValueError(f"surface kernel must be one of {', '.join(KERNELS)}, "
                             f"got {self.kernel!r}")
        if not 0.5 <= self.smoothing_length <= 8.0:
            raise ValueError(f"smoothing_length must be in [0.5, 8] particle radii, got "
                             f"{self.smoothing_length}")
        if not 0.1 <= self.cube_size <= 4.0:
            raise ValueError(f"cube_size must be in [0.1, 4] particle radii, got "
                             f"{self.cube_size}")
        if not 0.0 < self.iso < 1.0:
            raise ValueError(f"iso must be in (0, 1), got {self.iso}")
        if self.smoothing_iterations is not None and not 0 <= self.smoothing_iterations <= 1000:
            raise ValueError(f"smoothing_iterations must be in [0, 1000], got "
                             f"{self.smoothing_iterations}")


def reconstruct(position: NDArray[np.float64], spacing: float, settings: SurfaceSettings,
                velocity: NDArray[np.float64] | None = None, rest_density: float = 1000.0,
                ) -> SurfaceMesh:
    """The surface of 3-D fluid particles on a lattice of ``spacing`` (m), canonical.

    Parameters
    ----------
    position : ndarray, shape (n, 3)
    spacing : float
        The fluid's particle spacing s, m (particle radius s/2, volume s³).
    settings : SurfaceSettings
    velocity : ndarray, shape (n, 3), optional
        Interpolated onto the vertices as ``velocity``.
    """
    x = np.ascontiguousarray(position, dtype=np.float64)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"surfaces are for 3-D fluids; positions have shape {x.shape}")
    if len(x) == 0:
        return SurfaceMesh.empty()
    radius = 0.5 * spacing
    h = settings.smoothing_length * radius
    mass = rest_density * spacing**3
    # One cell grid for the particles' moments and the vertices' feature counts. The
    # isotropic path needs only the densities (for the velocity), within 2h.
    grid = CellGrid.of(x, 2.0 * h)
    around = neighbourhoods(x, h, mass, (NEIGHBOURHOOD if settings.kernel == "anisotropic"
                                         else 2.0) * h, grid)
    density = around.density
    if settings.kernel == "isotropic":
        mesh = _splashsurf(x, radius, settings, rest_density)
    else:
        mesh = _anisotropic(anisotropic_kernels(x, h, around), radius * settings.cube_size,
                            settings.iso, mass / density, spacing**3, settings.max_cells)
        mesh = smoothed(mesh, feature_weights(mesh.vertices, grid, h), settings.iterations())
    attributes = {}
    if velocity is not None and len(mesh.vertices):
        import pysplashsurf

        interpolator = pysplashsurf.SphInterpolator(x, density, mass, 2.0 * h)
        attributes["velocity"] = np.asarray(interpolator.interpolate_quantity(
            np.ascontiguousarray(velocity, dtype=np.float64), mesh.vertices,
            first_order_correction=True), dtype=np.float64)
    return SurfaceMesh(mesh.vertices, mesh.triangles, attributes).canonical()


def _splashsurf(x: NDArray[np.float64], radius: float, settings: SurfaceSettings,
                rest_density: float) -> SurfaceMesh:
    import pysplashsurf

    # One thread: its patches run in parallel otherwise, and the order in which they meet
    # changes the last bits of the vertices — this keeps reruns byte-identical.
    result = pysplashsurf.reconstruction_pipeline(
        x, particle_radius=radius, rest_density=rest_density,
        smoothing_length=settings.smoothing_length, cube_size=settings.cube_size,
        iso_surface_threshold=settings.iso, multi_threading=False, mesh_cleanup=True,
        mesh_smoothing_weights=True,
        mesh_smoothing_iters=settings.iterations() or None)
    mesh = result[0].mesh if isinstance(result, tuple) else result.mesh
    return _copied(mesh)


def _anisotropic(kernels: ParticleKernels, cell: float, iso: float,
                 volume: NDArray[np.float64], rest_volume: float, max_cells: int
                 ) -> SurfaceMesh:
    import pysplashsurf

    # A sparse particle's SPH density is low, so m/ρ would swell its small sphere back into
    # a blob: it keeps its rest volume (a lone particle then falls below the iso-value and
    # is spray, not surface).
    volume = np.where(kernels.sparse, np.minimum(volume, rest_volume), volume)
    lower = (kernels.centre - kernels.extent).min(axis=0) - 2 * cell
    upper = (kernels.centre + kernels.extent).max(axis=0) + 2 * cell
    shape = np.ceil((upper - lower) / cell).astype(np.int64) + 1
    if int(np.prod(shape)) > max_cells:
        raise ValueError(f"the fluid's surface grid would have {int(np.prod(shape)):,} cells "
                         f"(over {max_cells:,}): use a larger cube_size")
    xmin = kernels.centre[:, 0] - kernels.extent[:, 0]
    xmax = kernels.centre[:, 0] + kernels.extent[:, 0]
    order = np.argsort(xmin, kind="stable")
    field = np.zeros(tuple(shape), dtype=np.float64)
    _kernels.colour_field(kernels.centre, kernels.quadric, volume * kernels.determinant,
                          order, xmin, xmax, lower, cell, shape, field)
    mesh = pysplashsurf.marching_cubes(field, iso_surface_threshold=iso, cube_size=cell,
                                       translation=lower)
    mesh = mesh[0] if isinstance(mesh, tuple) else mesh
    return _copied(mesh.mesh if hasattr(mesh, "mesh") else mesh)


FEATURE_COUNTS = (10.0, 20.0)
"""Particles within 2h of a vertex below which it is not smoothed, and above which fully.
With h = s (the default smoothing length on a lattice of spacing s) a vertex on a flat face
has about 17 particles within 2h, one on an edge about 8, one on a corner or a lone drop
fewer: faces are smoothed, edges, thin sheets and drops are kept."""


def feature_weights(vertices: NDArray[np.float64], grid: CellGrid, h: float
                    ) -> NDArray[np.float64]:
    """Smoothing weight of each vertex in [0, 1]: the smoothstep of its count of particles
    (sorted into ``grid``) within 2h between :data:`FEATURE_COUNTS` (after Löschner et al.
    2023's feature weights)."""
    if len(vertices) == 0:
        return np.zeros(0)
    counts = np.empty(len(vertices), dtype=np.int64)
    _kernels.counts_within(np.ascontiguousarray(vertices, dtype=np.float64), grid.lower,
                           grid.size, grid.cells, grid.offsets, grid.sorted_position, 2.0 * h,
                           counts)
    low, high = FEATURE_COUNTS
    t = np.clip((counts - low) / (high - low), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def smoothed(mesh: SurfaceMesh, weights: NDArray[np.float64], iterations: int) -> SurfaceMesh:
    """``iterations`` weighted Laplacian steps (:func:`_kernels.smooth_vertices`) over the
    mesh's edges; the topology is kept."""
    if iterations == 0 or len(mesh.triangles) == 0:
        return mesh
    tri = np.ascontiguousarray(mesh.triangles, dtype=np.int64)
    starts, neighbours = _kernels.vertex_neighbours(tri, len(mesh.vertices))
    vertices = np.ascontiguousarray(mesh.vertices, dtype=np.float64)
    out = np.empty_like(vertices)
    for _ in range(iterations):
        _kernels.smooth_vertices(vertices, starts, neighbours, weights, out)
        vertices, out = out, vertices
    return SurfaceMesh(vertices, tri, mesh.attributes)


def _copied(mesh: object) -> SurfaceMesh:
    """Own copies of a pysplashsurf mesh's arrays, so the record does not depend on the
    lifetime of the extension object that holds them."""
    return SurfaceMesh(np.array(mesh.vertices, dtype=np.float64, copy=True),  # type: ignore[attr-defined]
                       np.array(mesh.triangles, dtype=np.int64, copy=True))  # type: ignore[attr-defined]
