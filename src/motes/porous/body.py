"""A porous solid sampled on a lattice, with the water it holds and moves.

Each sample i is a cube (square in 2-D) of side ``d`` and volume ``V = d^dim`` holding
pore water ``w_i ∈ [0, ρ_w φ V]`` (saturation ``S_i = w_i / (ρ_w φ V)`` stays in [0, 1])
and, beyond that, buffered water ``b_i ≥ 0`` (a film or puddle the pores have no room
for). Water moves between face neighbours down the potential (Richards' equation)

``Φ_i = p_c(S_i) + ψ_i − ρ_w g·x_i``,

``p_c`` the capillary pressure of the material (suction, ≤ 0), ``ψ_i = |g| b_i /
d^(dim−1)`` the pressure of the buffered water's head (plus, in a soft body squeezed
smaller than its water, the skeleton's squeeze ``E_s b_i / (ρ_w V)``), and ``−ρ_w g·x``
gravity's potential, by two-point Darcy fluxes (see :mod:`motes.porous._kernels`). Open
faces that do not face up are **seepage faces** (:mod:`motes.porous.faces`): a saturated
sample loses water through each at the Darcy rate across half a sample, ``ρ_w (K/μ)
(2ψ/d + ρ_w g·n) d^(dim−1)`` (n the face's outward normal: a side face seeps by the
buffered water's pressure alone), into its **drip** store, and a drop falls when that
store reaches one fluid particle's mass.

A **deforming** body's samples are the nodes of a soft body (:meth:`PorousBody.deform`):
its skeleton keeps its volume, so a sample squeezed to a fraction J of its volume keeps
pores of ``V (J − 1 + φ)``, and the water they lose room for is squeezed out.

Finite volumes on the lattice instead of an SPH Laplacian between samples (Lenaerts et
al. 2008, *Porous flow in particle-based fluid simulations*): the two-point flux is exact
for Darcy flow on a lattice and needs no kernel correction at the body's faces, and a
static or rigidly moving lattice keeps its face table for good.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.geometry.keyframes import Keyframes
from motes.porous import _kernels
from motes.porous.darcy import face_flows
from motes.porous.faces import coalesce_drops, lattice_faces, seepage_faces
from motes.porous.material import PorousMaterial

__all__ = ["PorousBody", "lattice_faces"]


@dataclass(kw_only=True, eq=False)
class PorousBody:
    """A static or kinematic porous solid: lattice samples, their material and water.

    Parameters
    ----------
    position : array_like, shape (n, dim)
        Sample centres on a lattice of the spacing, m.
    spacing : float
        Lattice spacing d, m.
    material : PorousMaterial
    gravity : array_like, shape (dim,)
        Gravitational acceleration, m/s².
    initial_saturation : float or array_like
        Saturation at the start, in [0, 1].
    reservoir : array_like of bool, shape (n,), optional
        Samples held saturated (a water table); the water they supply is counted in
        :attr:`supplied` so that the books still balance.
    reservoir_head : float
        Pressure of water ponded on the reservoir samples, Pa (≥ 0): they are held with
        the buffered water whose head ψ is this (0: a water table at their centres).
    path : Keyframes, optional
        A kinematic body's translation from ``position`` over time (:meth:`move_to`);
        static without. The lattice moves rigidly, so its faces stay as they are.
    carried : bool
        The body is carried by a coupling (a porous body that is a rigid body: see
        :class:`motes.coupling.Soaking`), which places it every step (:meth:`place`).
    deforming : bool
        The samples are the nodes of a soft body that a coupling moves and deforms every
        step (:meth:`deform`; :class:`motes.coupling.Squeezing`): the pores follow each
        sample's volume, so squeezing pushes water out.
    side_seepage : bool
        Saturated side faces seep too (not only bottom faces); off for a column that
        stands for a wide slab, whose sides are not faces.
    pressure_faces : bool
        Water crosses the open faces by Darcy's law across half a sample, pushed by the
        fluid's pressure on wet faces (:attr:`wet_pressure`, set by a coupling) and seeping
        into the air from dry ones, through the saturated samples' steady potential
        (:mod:`motes.porous.darcy`); the intake waits in :attr:`intake` for the coupling
        to deliver as particles. Off: absorption at the material's rate.
    squeeze_modulus : float
        E_s, Pa: the pressure ``E_s b / (ρ_w V)`` at which a deforming sample's skeleton
        squeezes the water ``b`` its shrunken pores have no room for (0: none; a soft
        body takes its lattice's stiffness).

    Attributes
    ----------
    wet_pressure : ndarray, shape (n, 2·dim)
        The fluid's pressure on each open face under it, Pa (NaN: no fluid there), set by
        a coupling before each transport (:attr:`pressure_faces` bodies).
    intake : ndarray, shape (n,)
        Water pushed in through each sample's wet faces, not yet delivered as particles, kg.
    pore_volume : ndarray, shape (n,)
        Each sample's pore volume, m³ (m² in 2-D): ``φ V`` at rest; a deforming sample's
        follows its volume (:meth:`deform`).
    water, buffer, drip : ndarray, shape (n,)
        Pore water, buffered water and the drop forming below a seepage face, kg (kg/m
        in 2-D).
    rest_position : ndarray, shape (n, dim)
        The samples where ``position`` first put them; ``position`` is ``rest_position
        Rᵀ + t`` for the body's rigid frame (:attr:`rotation` R, :attr:`translation` t).
    rotation : ndarray, shape (dim, dim)
    translation : ndarray, shape (dim,)
        The rigid frame the body was last placed in (:meth:`move_to`, :meth:`place`).
    velocity : ndarray, shape (n, dim)
        Each sample's velocity, m/s: what the fluid's boundary moves at and drops leave
        with.
    linear_inflow, angular_inflow : ndarray
        Momentum (dim,), kg m/s, and angular momentum about the origin (a scalar in 2-D,
        (3,) in 3-D), kg m²/s, that water brought in (absorbed particles) less what it
        took out (drops), since a coupling last took them (:meth:`take_inflow`); per unit
        depth in 2-D.
    """

    position: NDArray[np.float64]
    spacing: float
    material: PorousMaterial
    gravity: NDArray[np.float64]
    initial_saturation: ArrayLike = 0.0
    reservoir: NDArray[np.bool_] | None = None
    reservoir_head: float = 0.0
    path: Keyframes | None = None
    carried: bool = False
    deforming: bool = False
    squeeze_modulus: float = 0.0
    side_seepage: bool = True
    pressure_faces: bool = False
    water: NDArray[np.float64] = field(init=False)
    buffer: NDArray[np.float64] = field(init=False)
    drip: NDArray[np.float64] = field(init=False)
    supplied: float = field(init=False, default=0.0)
    faces: NDArray[np.int64] = field(init=False, repr=False)
    rest_position: NDArray[np.float64] = field(init=False, repr=False)
    rotation: NDArray[np.float64] = field(init=False, repr=False)
    translation: NDArray[np.float64] = field(init=False, repr=False)
    velocity: NDArray[np.float64] = field(init=False, repr=False)
    pore_volume: NDArray[np.float64] = field(init=False, repr=False)
    wet_pressure: NDArray[np.float64] = field(init=False, repr=False)
    closed: NDArray[np.bool_] = field(init=False, repr=False)
    outflow_speed: NDArray[np.float64] = field(init=False, repr=False)
    intake: NDArray[np.float64] = field(init=False, repr=False)
    linear_inflow: NDArray[np.float64] = field(init=False, repr=False)
    angular_inflow: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.position = np.ascontiguousarray(self.position, dtype=np.float64)
        if self.position.ndim != 2 or self.position.shape[1] not in (2, 3):
            raise ValueError("porous sample positions must have shape (n, 2) or (n, 3)")
        if not self.spacing > 0:
            raise ValueError(f"porous spacing must be > 0, got {self.spacing}")
        n, dim = self.position.shape
        self.gravity = np.asarray(self.gravity, dtype=np.float64).reshape(dim)
        start = np.broadcast_to(np.asarray(self.initial_saturation, dtype=np.float64), (n,))
        if np.any((start < 0) | (start > 1)):
            raise ValueError("initial saturation must lie in [0, 1]")
        self.faces = lattice_faces(self.position, self.spacing)
        if self.path is not None and self.path.dim != dim:
            raise ValueError(f"a {dim}-D porous body needs a {dim}-D path, got {self.path.dim}")
        if sum((self.path is not None, self.carried, self.deforming)) > 1:
            raise ValueError("a porous body follows a path, is carried or deforms: one")
        if not self.squeeze_modulus >= 0:
            raise ValueError(f"squeeze modulus must be ≥ 0 Pa, got {self.squeeze_modulus}")
        self.rest_position = self.position.copy()
        self.rotation, self.translation = np.eye(dim), np.zeros(dim)
        self.velocity = np.zeros((n, dim))
        self.pore_volume = np.full(n, self.material.porosity * self.volume)
        self.wet_pressure = np.full((n, 2 * dim), np.nan)
        self.closed = np.zeros((n, 2 * dim), dtype=bool)  # open faces against a solid
        self.outflow_speed = np.zeros(n)  # m/s out of seeping faces (pressure faces)
        self.intake = np.zeros(n)
        self.linear_inflow = np.zeros(dim)
        self.angular_inflow = np.zeros(3 if dim == 3 else ())
        self.water = start * self.capacity
        self.buffer = np.zeros(n)
        self.drip = np.zeros(n)
        self.reservoir = (np.zeros(n, dtype=bool) if self.reservoir is None
                          else np.asarray(self.reservoir, dtype=bool).reshape(n))
        if not self.reservoir_head >= 0:
            raise ValueError(f"reservoir head must be ≥ 0 Pa, got {self.reservoir_head}")
        g = float(np.linalg.norm(self.gravity))
        if self.reservoir_head > 0 and g == 0:
            raise ValueError("a ponded reservoir (reservoir_head > 0) needs gravity")
        # ψ = |g| b / d^(dim−1) (buffer_head), solved for the buffer b.
        self._held_buffer = (self.reservoir_head * self.spacing ** (dim - 1) / g
                             if self.reservoir_head > 0 else 0.0)
        self.water[self.reservoir] = self.capacity[self.reservoir]
        self.buffer[self.reservoir] = self._held_buffer
        self.seepage = seepage_faces(self.faces, self.gravity, sides=self.side_seepage)
        self._scratch = np.empty(n), np.empty(n)

    # -- geometry --------------------------------------------------------------------------

    @property
    def moving(self) -> bool:
        """Whether the body moves: along a path, or carried."""
        return self.path is not None or self.carried or self.deforming

    def move_to(self, t: float) -> None:
        """Put a kinematic body where its path has it at time t (others stay)."""
        if self.path is None:
            return
        self.translation = self.path.at(t)
        self.velocity[...] = self.path.velocity(t)
        np.add(self.rest_position, self.translation, out=self.position)

    def place(self, rotation: NDArray[np.float64], translation: NDArray[np.float64],
              velocity: NDArray[np.float64] | None = None) -> None:
        """Put the body in the rigid frame ``x = R x_rest + t``, its samples moving at
        ``velocity`` (n, dim), m/s (None: :attr:`velocity` is the caller's to set)."""
        self.rotation = np.array(rotation, dtype=np.float64).reshape(self.dim, self.dim)
        self.translation = np.array(translation, dtype=np.float64).reshape(self.dim)
        np.matmul(self.rest_position, self.rotation.T, out=self.position)
        self.position += self.translation
        if velocity is not None:
            self.velocity[...] = velocity

    def deform(self, position: NDArray[np.float64], velocity: NDArray[np.float64],
               pore_volume: NDArray[np.float64]) -> None:
        """Move a deforming body's samples to ``position`` (n, dim), m, at ``velocity``
        (n, dim), m/s, their pores now ``pore_volume`` (n,), m³ (m² in 2-D); a sample
        squeezed smaller than its water buffers what it lost room for."""
        if not self.deforming:
            raise ValueError("only a deforming porous body is deformed")
        self.position[...] = position
        self.velocity[...] = velocity
        self.pore_volume = np.maximum(np.asarray(pore_volume, dtype=np.float64),
                                      1e-3 * self.material.porosity * self.volume)
        self._split(self.water + self.buffer)

    def to_rest(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """World points (m, dim) in the body's rest placement, ``Rᵀ (x − t)``."""
        return np.asarray((points - self.translation) @ self.rotation)

    def add_inflow(self, mass: NDArray[np.float64], velocity: NDArray[np.float64],
                   position: NDArray[np.float64]) -> None:
        """Book the momentum of water of ``mass`` (m,) at ``position`` (m, dim) moving at
        ``velocity`` (m, dim) coming in (``mass`` < 0: going out)."""
        momentum = mass[:, None] * velocity
        self.linear_inflow += momentum.sum(axis=0)
        if self.dim == 2:
            self.angular_inflow += float(np.sum(position[:, 0] * momentum[:, 1]
                                                - position[:, 1] * momentum[:, 0]))
        else:
            self.angular_inflow += np.cross(position, momentum).sum(axis=0)

    def take_inflow(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The booked momentum and angular momentum (:attr:`linear_inflow`,
        :attr:`angular_inflow`), the books then cleared."""
        taken = self.linear_inflow.copy(), self.angular_inflow.copy()
        self.linear_inflow[...] = 0.0
        self.angular_inflow[...] = 0.0
        return taken

    @property
    def n(self) -> int:
        return int(self.position.shape[0])

    @property
    def dim(self) -> int:
        return int(self.position.shape[1])

    @property
    def volume(self) -> float:
        """Volume of one sample, m³ (m² in 2-D)."""
        return float(self.spacing**self.dim)

    @property
    def capacity(self) -> NDArray[np.float64]:
        """Pore water each sample holds when saturated, ``ρ_w`` times its pore volume
        (``φ V`` at rest), kg, shape (n,)."""
        return self.material.water_density * self.pore_volume

    @property
    def surface(self) -> NDArray[np.bool_]:
        """Samples with at least one open face."""
        return np.asarray((self.faces < 0).any(axis=1))

    # -- water -----------------------------------------------------------------------------

    @property
    def saturation(self) -> NDArray[np.float64]:
        """Pore saturation S ∈ [0, 1], shape (n,)."""
        return np.asarray(np.clip(self.water / self.capacity, 0.0, 1.0))

    def total_water(self) -> float:
        """Pore, buffered and dripping water together, kg."""
        return float(self.water.sum() + self.buffer.sum() + self.drip.sum())

    def buffer_head(self) -> NDArray[np.float64]:
        """``ψ = |g| b / d^(dim−1) + E_s b / (ρ_w V)``: the pressure of the buffered
        water, Pa, (n,) — its head, and a deforming body's skeleton squeezing it."""
        head = np.linalg.norm(self.gravity) / self.spacing ** (self.dim - 1)
        if self.squeeze_modulus > 0:
            head += self.squeeze_modulus / (self.material.water_density * self.volume)
        return np.asarray(head * self.buffer)

    def potential(self) -> NDArray[np.float64]:
        """``Φ = p_c(S) + ψ − ρ_w g·x``, Pa, shape (n,)."""
        return (self.material.capillary_pressure(self.saturation) + self.buffer_head()
                - self.material.water_density * (self.position @ self.gravity))

    def stable_step(self) -> float:
        """Largest explicit transport step, s: each face's fastest rate — capillary ``K p_e /
        (μ φ d²)``, head ``ρ_w K |g| / (μ d)``, gravity's ``n K ρ_w |g| / (μ φ d)``, squeeze
        ``2 K E_s / (μ d²)`` (φ the smallest pore fraction now, ≥ φ/10) — times 2·dim below 1.
        """
        m, d = self.material, self.spacing
        g = float(np.linalg.norm(self.gravity))
        base = m.permeability / m.water_viscosity
        phi = max(float(self.pore_volume.min()) / self.volume, 0.1 * m.porosity)
        rate = max(base * m.entry_suction / (phi * d * d),
                   base * m.water_density * g / d,
                   m.relative_permeability_exponent * base * m.water_density * g / (phi * d),
                   2 * base * self.squeeze_modulus / (d * d))
        return 0.8 / (2 * self.dim * rate) if rate > 0 else float("inf")

    def transport(self, dt: float) -> None:
        """Move water inside the body for ``dt`` seconds (sub-stepped to stay stable)."""
        steps = max(1, int(np.ceil(dt / self.stable_step())))
        for _ in range(steps):
            self._transport_step(dt / steps)

    def _transport_step(self, dt: float) -> None:
        m = self.material
        total = self.water + self.buffer
        saturation, potential = self.saturation, self.potential()
        conductance = m.water_density * m.permeability * self.spacing ** (self.dim - 2) \
            / m.water_viscosity
        flows = None
        if self.pressure_faces:
            full = total >= 0.98 * self.capacity  # nearly saturated: in the steady zone
            flows = face_flows(self.faces, self.position, self.rotation, self.spacing, potential,
                               full, self.wet_pressure, self.seepage.mask & ~self.closed,
                               self.gravity, m.water_density, conductance)
            potential = flows.potential
            self.intake += flows.intake * dt
            # Water leaves a seeping face at Darcy's flux speed (its drops with it).
            self.outflow_speed = flows.seepage / (m.water_density * self.spacing ** (self.dim - 1))
        scale, change = self._scratch
        _kernels.donor_scale(potential, total, saturation, self.faces, conductance,
                             m.relative_permeability_exponent, dt, scale)
        _kernels.face_fluxes(potential, saturation, self.faces, conductance,
                             m.relative_permeability_exponent, dt, scale, change)
        total += change
        # Pores with room again (a squeezed sponge let go) suck back a side face's drop.
        back = ~self.seepage.bottom & (self.drip > 0) & (self.water < 0.99 * self.capacity)
        if back.any():
            total[back] += self.drip[back]
            self.drip[back] = 0.0
        # Seepage: a saturated sample drains through each open face that does not face
        # up into its drop at the Darcy rate — across half a sample, driven by the
        # buffered water's pressure, and down a bottom face by gravity too.
        g = float(np.linalg.norm(self.gravity))
        faces = self.seepage
        draining = (faces.count > 0) & (self.water >= self.capacity) & (total > 0)
        drive = (faces.count * 2 * self.buffer_head() / self.spacing
                 + m.water_density * g * faces.downhill)
        rate = (m.water_density * m.permeability / m.water_viscosity * drive
                * self.spacing ** (self.dim - 1))
        if flows is not None:  # Darcy across the dry faces' half samples instead
            rate = flows.seepage
        seep = np.where(draining, np.minimum(rate * dt, total), 0.0)
        total -= seep
        # A body under pressure drips from every outlet (a stream, not a few drops).
        self.drip = (self.drip + seep if flows is not None
                     else coalesce_drops(self.drip + seep, self.faces, faces))
        self._split(np.maximum(total, 0.0))
        held = self.reservoir
        if held is not None and held.any():
            self.supplied += float((self.capacity[held] - self.water[held]).sum()
                                   + (self._held_buffer - self.buffer[held]).sum())
            self.water[held], self.buffer[held] = self.capacity[held], self._held_buffer

    def _split(self, total: NDArray[np.float64]) -> None:
        """Fill the pores first; the rest is buffered."""
        self.water = np.minimum(total, self.capacity)
        self.buffer = total - self.water

    def receive(self, index: NDArray[np.int64], mass: NDArray[np.float64]) -> None:
        """Take absorbed water into samples ``index`` (repeats allowed), kg."""
        total = self.water + self.buffer
        np.add.at(total, index, mass)
        self._split(total)

    # -- checkpoints -----------------------------------------------------------------------

    def get_state(self) -> dict[str, Any]:
        return {"water": self.water.copy(), "buffer": self.buffer.copy(),
                "pore_volume": self.pore_volume.copy(), "position": self.position.copy(),
                "intake": self.intake.copy(),
                "drip": self.drip.copy(), "supplied": self.supplied,
                "rotation": self.rotation.copy(), "translation": self.translation.copy(),
                "velocity": self.velocity.copy(), "linear_inflow": self.linear_inflow.copy(),
                "angular_inflow": self.angular_inflow.copy()}

    def set_state(self, state: dict[str, Any]) -> None:
        self.water = np.array(state["water"], dtype=np.float64)
        self.buffer = np.array(state["buffer"], dtype=np.float64)
        self.drip = np.array(state["drip"], dtype=np.float64)
        if "pore_volume" in state:  # checkpoints before soft bodies had none
            self.pore_volume = np.array(state["pore_volume"], dtype=np.float64)
            self.intake = np.array(state["intake"], dtype=np.float64)
            if self.deforming:
                self.position[...] = state["position"]
        self.supplied = float(state["supplied"])
        if "rotation" in state:  # checkpoints before carried bodies had none
            self.place(state["rotation"], state["translation"], state["velocity"])
            self.linear_inflow[...] = state["linear_inflow"]
            self.angular_inflow[...] = state["angular_inflow"]
