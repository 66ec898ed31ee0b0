"""The SPH fluid model: particles, boundary samples, kernel sums and non-pressure forces.

:class:`SPHFluid` holds the fluid's data — its boundary samples and their Akinci
volumes, the neighbour search — and computes, at each update, the
:class:`~motes.sph.neighbourhood.Neighbourhood` record every pressure solver reads (lists,
densities, kernel gradients), and the non-pressure accelerations of the fluid
(viscosity, surface tension, XSPH). Time stepping is :class:`motes.sph.stepper.SPHStepper`,
which owns the pressure solver (:class:`motes.sph.pressure.PressureSolver`).
The fluid particles are all the particles of the :class:`motes.particles.system.ParticleSystem`
being stepped, each of mass ``ρ0 · spacing^d``; the system's own forces (gravity, wind,
any motes force) are the external forces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.forces.pair import three_columns
from motes.geometry.samples import FreeBodies
from motes.neighbors.grid import NeighborList, NeighborSearch
from motes.sph import _boundary_kernels, _kernels, _surface_kernels
from motes.sph.boundary import boundary_volumes
from motes.sph.kernels import KERNELS
from motes.sph.neighbourhood import Neighbourhood

__all__ = ["SPHFluid"]


@dataclass(kw_only=True)
class SPHFluid:
    """A Lagrangian fluid of equal particles sampled ``spacing`` apart.

    Parameters
    ----------
    spacing : float
        Particle spacing (diameter), m; the kernel support is ``h = 2 × spacing`` (cubic
        spline, as SPlisHSPlasH).
    dim : int
        2 or 3.
    rest_density : float
        ρ0, kg/m^d.
    viscosity : float
        Kinematic viscosity ν among fluid particles, m²/s (Monaghan 2005's Laplacian;
        also the artificial viscosity that keeps WCSPH quiet).
    boundary_viscosity : float
        ν against boundary samples, m²/s (0: free-slip walls).
    xsph : float
        XSPH strength ε (Monaghan 1989), 0 to ~0.5; smooths the velocities used to move.
    surface_tension : float
        γ of Akinci et al.'s surface tension ("Versatile Surface Tension and Adhesion for
        SPH Fluids", TOG 2013): cohesion between particle pairs with their spline
        ``C(r)`` (normalised ``32/(π h⁹)`` in 3-D as in the paper, ``32/(π h⁸)`` in 2-D by
        analogy — γ is a tuning coefficient, not the physical σ) plus a curvature term
        from the surface normals that minimises the surface area. 0 (default): none.
        Adhesion to boundaries is not modelled.
    boundary : array_like, shape (m, d)
        Static boundary samples (see :mod:`motes.sph.boundary`).
    boundary_volume : array_like, shape (m,), optional
        Their volumes, m^d; Akinci et al. 2012's ``1/Σ_k W_bk`` when omitted (right for
        one layer of samples on a surface). Samples on the fluid's own lattice, two layers
        deep (:func:`~motes.sph.boundary.container_samples`), are frozen fluid: give them
        :attr:`lattice_volume` each, and a fluid block resting on them starts at ρ0 (the Akinci
        volumes of such a wall are 20–40 % larger, for its samples miss the fluid side).
    gravity : array_like, shape (d,), optional
        g, m/s². Given, the samples' pressure is the fluid's mirrored pressure plus its
        hydrostatic change over the distance to the sample (Adami, Hu & Adams 2012;
        :func:`motes.sph.solver.hydrostatic_boundary`). With the mirrored pressure alone
        a particle beside a wall feels only its fluid neighbours' share of the pressure
        gradient along the wall: in a resting 2-D pool the water within 3 cm of the side
        walls sank at 20–40 mm/s, and the pool turned over for seconds.
    hydrostatic_samples : array_like of bool, shape (m,), optional
        Which samples take the hydrostatic part (default all). The solvers hand its
        reaction to free rigid bodies only: leave out the samples of anything else whose
        forces are read (cloth, squeezed sponges).

    Attributes
    ----------
    density : ndarray, shape (n,)
        ρ_i at the start of the last step, kg/m^d.
    lists : NeighborList
        Neighbours of the fluid particles (indices ≥ n are boundary samples).
    neighbourhood : Neighbourhood or None
        The record of the last :meth:`update`.
    """

    spacing: float
    dim: int = 3
    rest_density: float = 1000.0
    viscosity: float = 1e-3
    boundary_viscosity: float = 0.0
    xsph: float = 0.0
    surface_tension: float = 0.0
    boundary: ArrayLike = field(default_factory=lambda: np.zeros((0, 3)))
    boundary_volume: ArrayLike | None = None
    gravity: ArrayLike | None = None
    hydrostatic_samples: ArrayLike | None = None
    density: NDArray[np.float64] = field(init=False, repr=False,
                                         default_factory=lambda: np.zeros(0))
    position: NDArray[np.float64] = field(init=False, repr=False,
                                          default_factory=lambda: np.zeros((0, 3)))
    mass: NDArray[np.float64] = field(init=False, repr=False,
                                      default_factory=lambda: np.zeros(0))
    lists: NeighborList | None = field(init=False, repr=False, default=None)
    neighbourhood: Neighbourhood | None = field(init=False, repr=False, default=None)
    free_bodies: FreeBodies | None = field(init=False, repr=False, default=None)
    """The free rigid bodies behind some boundary samples (set by their coupling before
    every step), handed to the pressure solver with the neighbourhood."""
    _volume: NDArray[np.float64] = field(init=False, repr=False)
    _gradients: NDArray[np.float64] | None = field(init=False, repr=False, default=None)
    _gradient_buffer: NDArray[np.float64] = field(init=False, repr=False,
                                                  default_factory=lambda: np.zeros((0, 3)))
    _index_buffer: NDArray[np.int64] = field(
        init=False, repr=False, default_factory=lambda: np.zeros(0, dtype=np.int64))
    _grid_lower: NDArray[np.float64] = field(init=False, repr=False)
    _grid_dims: NDArray[np.int64] = field(init=False, repr=False)
    _grid_order: NDArray[np.int64] = field(init=False, repr=False)
    _grid_offsets: NDArray[np.int64] = field(init=False, repr=False)
    _boundary: NDArray[np.float64] = field(init=False, repr=False)
    _boundary_velocity: NDArray[np.float64] = field(init=False, repr=False)
    _boundary_moved: bool = field(init=False, repr=False, default=False)
    _search: NeighborSearch = field(init=False, repr=False)
    _gravity: NDArray[np.float64] | None = field(init=False, repr=False, default=None)
    _hydrostatic: NDArray[np.bool_] | None = field(init=False, repr=False, default=None)
    _viscous_velocity: NDArray[np.float64] | None = field(init=False, repr=False,
                                                          default=None)

    def __post_init__(self) -> None:
        if not (self.spacing > 0 and self.rest_density > 0):
            raise ValueError("spacing and rest_density must be > 0")
        if self.dim not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, got {self.dim}")
        if self.viscosity < 0 or self.boundary_viscosity < 0 or not 0 <= self.xsph <= 1:
            raise ValueError("viscosities must be ≥ 0 and xsph in [0, 1]")
        if self.surface_tension < 0:
            raise ValueError(f"surface_tension must be ≥ 0, got {self.surface_tension}")
        samples = np.asarray(self.boundary, dtype=np.float64)
        samples = samples.reshape(-1, samples.shape[-1] if samples.size else self.dim)
        if samples.shape[1] != self.dim:
            raise ValueError(f"boundary samples have {samples.shape[1]} coordinates, the "
                             f"fluid is {self.dim}-D")
        self._boundary = three_columns(samples)
        if self.boundary_volume is None:
            self._volume = boundary_volumes(samples, self.support, self.dim)
        else:
            self._volume = np.asarray(self.boundary_volume, dtype=np.float64).reshape(-1)
            if self._volume.shape[0] != samples.shape[0] or np.any(self._volume <= 0):
                raise ValueError("boundary_volume needs one positive volume per sample")
        self._boundary_velocity = np.zeros_like(self._boundary)
        if self.gravity is not None:
            gravity = np.asarray(self.gravity, dtype=np.float64).reshape(-1)
            if gravity.shape != (self.dim,) or not np.all(np.isfinite(gravity)):
                raise ValueError(f"gravity needs {self.dim} finite components")
            self._gravity = three_columns(gravity[None, :])[0]
        if self.hydrostatic_samples is not None:
            self._hydrostatic = np.asarray(self.hydrostatic_samples, dtype=np.bool_).reshape(-1)
            if self._hydrostatic.shape[0] != samples.shape[0]:
                raise ValueError("hydrostatic_samples needs one flag per boundary sample")
        self._search = NeighborSearch(skin=0.0, cell_reach=1)
        # Bin the samples once into cells a support wide, and each step only the fluid is
        # sorted and searched (SPlisHSPlasH's static point sets); moved samples
        # (move_boundary) are binned again before the next update.
        self._grid_lower = np.zeros(3)
        self._grid_dims = np.ones(3, dtype=np.int64)
        self._bin_boundary()
        if len(self._boundary):
            # The fluid's own grid spans the walls' box, fixed: its stencil is built once.
            self._search.grid_bounds = (self._grid_lower[: self.dim],
                                        (self._grid_lower + self._grid_dims * self.support)
                                        [: self.dim])

    def _bin_boundary(self) -> None:
        """Cells a support wide over the samples' box, one support beyond them: every
        fluid particle within reach of a sample lies inside the grid."""
        if len(self._boundary):
            low, high = _boundary_kernels.sample_bounds(self._boundary)
            self._grid_lower = low - self.support
            span = high + self.support - self._grid_lower
            self._grid_dims = np.maximum(1, np.ceil(span / self.support)).astype(np.int64)
        self._grid_order, self._grid_offsets = _kernels.bin_static(
            self._boundary, self._grid_lower, self.support, self._grid_dims)

    def move_boundary(self, start: int, position: ArrayLike, velocity: ArrayLike) -> None:
        """Move boundary samples ``start … start + k − 1`` (a kinematic body) for the next
        update.

        Parameters
        ----------
        start : int
            Index of the first sample moved.
        position : array_like, shape (k, d)
            Their new positions, m.
        velocity : array_like, shape (d,) or (k, d)
            Their velocity, m/s: the fluid's density rate and wall friction see the
            samples' motion (``v_i − v_b``), so a moving body pushes and drags the fluid.
        """
        position = np.asarray(position, dtype=np.float64).reshape(-1, self.dim)
        stop = start + position.shape[0]
        if not 0 <= start <= stop <= len(self._boundary):
            raise ValueError(f"boundary samples {start}–{stop - 1} do not exist "
                             f"({len(self._boundary)} samples)")
        # A body held still (before its first key, after its last) costs no re-binning.
        if not np.array_equal(self._boundary[start:stop, : self.dim], position):
            self._boundary[start:stop, : self.dim] = position
            self._boundary_moved = True
        self._boundary_velocity[start:stop, : self.dim] = np.broadcast_to(
            np.asarray(velocity, dtype=np.float64), position.shape)

    @property
    def boundary_velocities(self) -> NDArray[np.float64]:
        """Velocities of the boundary samples, shape (m, 3), m/s (zero unless moved)."""
        return self._boundary_velocity

    @property
    def support(self) -> float:
        """Kernel support h, m."""
        return 2.0 * self.spacing

    @property
    def sigma(self) -> float:
        """Cubic-spline normalisation σ_d / h^d."""
        return KERNELS["cubic"].normalisation[self.dim] / self.support**self.dim

    @property
    def lattice_volume(self) -> float:
        """``1 / Σ_k W(x_k)`` over a square lattice of the spacing, m^d.

        The volume of one particle of a fluid at rest on the lattice: within 0.1 % of
        ``spacing^d`` for the cubic spline of support 2·spacing.
        """
        reach = np.arange(-2, 3) * self.spacing
        offsets = np.stack(np.meshgrid(*[reach] * self.dim), axis=-1).reshape(-1, self.dim)
        weights = KERNELS["cubic"].value(np.linalg.norm(offsets, axis=1), self.support,
                                         self.dim)
        return float(1.0 / weights.sum())

    @property
    def particle_mass(self) -> float:
        """``ρ0 · lattice_volume``: a block sampled on the lattice starts at ρ0, kg."""
        return self.rest_density * self.lattice_volume

    @property
    def n(self) -> int:
        """Fluid particles in the last update."""
        return int(self.density.shape[0])

    @property
    def boundary_samples(self) -> NDArray[np.float64]:
        """The boundary samples, shape (m, d)."""
        return np.asarray(self._boundary[:, : self.dim])

    def update(self, position: NDArray[np.float64], mass: NDArray[np.float64],
               ids: NDArray[np.int64] | None = None) -> Neighbourhood:
        """Neighbour lists and densities for fluid positions (n, d) and masses (n,): the
        :class:`Neighbourhood` of the step (``ids``: the particles' stable ids)."""
        n = position.shape[0]
        if self._boundary_moved:
            self._bin_boundary()
        if self.position.shape[0] != n + len(self._boundary):
            self.position = np.concatenate([np.zeros((n, 3)), self._boundary])
        elif self._boundary_moved:
            self.position[n:] = self._boundary
        self._boundary_moved = False
        self.position[:n, : self.dim] = position
        self.mass = mass
        self._gradients = None
        fluid = self._search.build(np.ascontiguousarray(position), self.support)
        starts, indices, self._index_buffer = _kernels.merge_static_neighbours(
            self.position, n, fluid.starts, fluid.indices, self._boundary, self._grid_order,
            self._grid_offsets, self._grid_lower, self.support, self._grid_dims, self.support,
            self._index_buffer)
        self.lists = NeighborList(starts=starts, indices=indices, radius=self.support)
        self.density = np.empty(n)
        # The pairs' gradients (and, above, their indices) in buffers kept from step to
        # step and grown as needed: 160 MB for 195,112 particles, fresh each step, was first
        # touched by both threads at once (a third of the step). The last step's
        # neighbourhood is not read once this one exists.
        if self._gradient_buffer.shape[0] < indices.shape[0]:
            self._gradient_buffer = np.empty((int(1.1 * indices.shape[0]), 3))
        self._gradients = self._gradient_buffer[: indices.shape[0]]
        _kernels.densities_and_gradients(self.position, mass, self._volume, n, starts, indices,
                                         self.support, self.sigma, self.rest_density,
                                         self.density, self._gradients)
        self.neighbourhood = Neighbourhood(
            position=self.position, mass=mass, density=self.density,
            ids=np.arange(n) if ids is None else ids, boundary_volume=self._volume,
            boundary_velocity=self._boundary_velocity, starts=starts, indices=indices,
            gradients=self._gradients, support=self.support, sigma=self.sigma,
            rest_density=self.rest_density, spacing=self.spacing, dim=self.dim,
            free_bodies=self.free_bodies, gravity=self._gravity,
            hydrostatic=self._hydrostatic)
        return self.neighbourhood

    def pair_gradients(self) -> NDArray[np.float64]:
        """``∇W_ij`` of every listed pair at the last update, shape (pairs, 3) (computed with
        the densities in :meth:`update`)."""
        assert self._gradients is not None, "call update() first"
        return self._gradients

    def nonpressure_accelerations(self, velocity: NDArray[np.float64],
                                  out: NDArray[np.float64]) -> None:
        """Add the viscous and surface-tension accelerations for velocities (n, 3) into
        ``out`` (n, 3), m/s²."""
        assert self.lists is not None, "call update() first"
        if self.surface_tension > 0:
            normals = np.empty((self.n, 3))
            _surface_kernels.surface_normals(self.mass, self.density, self.n,
                                             self.lists.starts, self.lists.indices,
                                             self.pair_gradients(), self.support, normals)
            normaliser = 32.0 / (math.pi * self.support ** (9 if self.dim == 3 else 8))
            _surface_kernels.surface_tension_accelerations(
                self.position, self.mass, self.density, normals, self.n, self.lists.starts,
                self.lists.indices, self.support, self.surface_tension, normaliser,
                self.rest_density, out)
        if self.viscosity == 0 and self.boundary_viscosity == 0:
            return
        # What the samples' friction did is asked for after the step (by moving bodies),
        # when these velocities have moved on.
        self._viscous_velocity = velocity.copy()
        _kernels.viscosity_accelerations(
            self.position, velocity, self._boundary_velocity, self.mass, self.density,
            self._volume, self.n,
            self.lists.starts, self.lists.indices, self.pair_gradients(), self.support,
            self.viscosity, self.boundary_viscosity, self.dim, out)

    def viscous_boundary_forces(self) -> NDArray[np.float64]:
        """The wall friction's force on each boundary sample in the last
        :meth:`nonpressure_accelerations`, shape (m, 3), N (N/m in 2-D): pair by pair minus
        what the sample did to the particle, so a moving body feels the drag it exerts."""
        hood = self.neighbourhood
        if hood is None or self.boundary_viscosity == 0 or self._viscous_velocity is None:
            return np.zeros((len(self._boundary), 3))
        pairs = np.empty((hood.indices.shape[0], 3))
        _kernels.boundary_viscous_pair_forces(
            hood.position, self._viscous_velocity, self._boundary_velocity, hood.mass,
            self._volume, hood.n, hood.starts, hood.indices, hood.gradients, self.support,
            self.boundary_viscosity, self.dim, pairs)
        return hood.onto_samples(pairs)

    def viscous_step_limit(self) -> float:
        """Largest stable step of the explicit viscosity, ``0.125 spacing² / ν``, s (Morris,
        Fox & Zhu 1997, whose smoothing length is motes' spacing), ∞ without one.

        Forward Euler on this Laplacian is stable below ``0.153 spacing² / ν`` (its largest
        eigenvalue on a 2-D lattice, ``13.1 ν / spacing²``, is for compressive modes,
        which the pressure solve also damps). The wall friction ``ν_b`` is left out: it
        damps each particle against the samples on its own, and the built-in scenes that
        set it high (``sponge``, ``dunk``: ν_b = 5e-3 at 5 mm) run stably at three times
        this step.
        """
        return 0.125 * self.spacing**2 / self.viscosity if self.viscosity > 0 else math.inf

    def smoothed(self, velocity: NDArray[np.float64]) -> NDArray[np.float64]:
        """XSPH velocities (n, 3) (``velocity`` itself when ``xsph`` is 0)."""
        if self.xsph == 0:
            return velocity
        assert self.lists is not None, "call update() first"
        out = np.empty_like(velocity)
        _kernels.xsph_velocities(self.position, velocity, self.mass, self.density, self.n,
                                 self.lists.starts, self.lists.indices, self.support,
                                 self.sigma, self.xsph, out)
        return out

    def volume(self) -> float:
        """Fluid volume ``Σ m_i / ρ_i`` at the last update, m^d."""
        return float(np.sum(self.mass / self.density)) if self.n else 0.0

    def state_summary(self) -> dict[str, Any]:
        """Mean and max relative compression ``max(ρ/ρ0 − 1, 0)`` and the volume."""
        error = np.maximum(self.density / self.rest_density - 1.0, 0.0)
        return {"mean_density_error": float(error.mean()) if error.size else 0.0,
                "max_density_error": float(error.max()) if error.size else 0.0,
                "volume": self.volume()}
