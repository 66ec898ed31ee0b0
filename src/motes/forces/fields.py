"""Unary forces: each acts on every particle on its own (Witkin & Baraff's unary forces)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.forces import _kernels
from motes.forces.base import ForceContext

if TYPE_CHECKING:  # SciPy's sparse modules are imported where used (start-up time)
    import scipy.sparse as sp

__all__ = ["Attractor", "Buoyancy", "CurlNoise", "Gravity", "LinearDrag", "Vortex", "Wind"]


@dataclass(frozen=True, kw_only=True)
class Gravity:
    """Uniform gravity, ``f = m g``.

    Parameters
    ----------
    acceleration : sequence of float, length d
        ``g`` in m/s²; (0, -9.81) or (0, 0, -9.81) for Earth with z (or y) up.
    """

    acceleration: Sequence[float]
    _g: NDArray[np.float64] = field(init=False, repr=False)
    pointwise_kernel: ClassVar[Any] = _kernels.uniform_acceleration_pointwise

    def __post_init__(self) -> None:
        g = np.asarray(self.acceleration, dtype=np.float64)
        if g.ndim != 1 or g.shape[0] not in (2, 3) or not np.isfinite(g).all():
            raise ValueError(f"gravity acceleration must be 2 or 3 finite numbers, got {g}")
        object.__setattr__(self, "_g", g)

    def uniform_acceleration(self) -> float:
        """``|g|``, m/s²."""
        return float(np.linalg.norm(self.acceleration))

    def _check(self, ctx: ForceContext) -> None:
        if self._g.shape[0] != ctx.dim:
            raise ValueError(f"gravity has {self._g.shape[0]} components for a {ctx.dim}-D system")

    def jacobians(self, ctx: ForceContext, definite: bool = False
                  ) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """Uniform gravity depends on neither position nor velocity: both Jacobians are 0."""
        import scipy.sparse as sp
        size = ctx.n * ctx.dim
        return sp.csr_matrix((size, size)), sp.csr_matrix((size, size))

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        self._check(ctx)
        _kernels.add_uniform_acceleration(ctx.mass, self._g, out)

    def pointwise_parameters(self) -> NDArray[np.float64]:
        return self._g

    def energy(self, ctx: ForceContext) -> float:
        """``E = −Σ_i m_i g·x_i``."""
        self._check(ctx)
        return float(-ctx.mass @ (ctx.position @ self._g))


@dataclass(frozen=True, kw_only=True)
class LinearDrag:
    """Viscous drag, ``f = −k_d v``.

    Parameters
    ----------
    coefficient : float
        ``k_d`` in kg/s, ≥ 0. A particle of mass m slows with time constant m / k_d.
    """

    coefficient: float
    pointwise_kernel: ClassVar[Any] = _kernels.linear_drag_pointwise

    def __post_init__(self) -> None:
        if not self.coefficient >= 0:
            raise ValueError(f"drag coefficient must be ≥ 0, got {self.coefficient}")

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        _kernels.add_linear_drag(ctx.velocity, float(self.coefficient), out)

    def pointwise_parameters(self) -> NDArray[np.float64]:
        return np.array([self.coefficient], dtype=np.float64)

    def jacobians(self, ctx: ForceContext, definite: bool = False
                  ) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """``∂f/∂x = 0``, ``∂f/∂v = −k_d I``."""
        import scipy.sparse as sp
        size = ctx.n * ctx.dim
        return (sp.csr_matrix((size, size)),
                -float(self.coefficient) * sp.identity(size, format="csr"))


@dataclass(frozen=True, kw_only=True)
class CurlNoise:
    """Turbulence: drag towards a divergence-free random flow (curl noise, Bridson et al. 2007).

    The flow is the curl of a random vector potential made of Fourier modes,
    ``ψ(x, t) = Σ_m a_m sin(k_m·x + φ_m + ω_m t)``, so
    ``u = ∇×ψ = Σ_m cos(k_m·x + φ_m + ω_m t) (k_m × a_m)`` and ``∇·u = 0`` exactly (in 2-D
    a stream function: ``u = Σ_m a_m cos(…)(k_y, −k_x)``). Particles feel
    ``f = c (u − v)``: they are carried along the swirls.

    Parameters
    ----------
    amplitude : float
        RMS flow speed, m/s.
    wavelength : float
        Typical size of the swirls, m.
    coefficient : float
        ``c``, kg/s: how strongly particles follow the flow.
    modes : int
        Number of Fourier modes.
    frequency : float
        Typical ω of the modes, rad/s (0: a frozen field).
    dim : int
        2 or 3.
    seed : int
        Seed of the modes.
    """

    amplitude: float
    wavelength: float
    coefficient: float
    modes: int = 12
    frequency: float = 1.0
    dim: int = 3
    seed: int = 0
    _params: NDArray[np.float64] = field(init=False, repr=False)
    pointwise_kernel: ClassVar[Any] = _kernels.curl_noise_pointwise

    def __post_init__(self) -> None:
        if not (self.amplitude >= 0 and self.wavelength > 0 and self.coefficient >= 0
                and self.modes >= 1 and self.dim in (2, 3)):
            raise ValueError("curl noise needs amplitude ≥ 0, wavelength > 0, coefficient ≥ 0, "
                             "modes ≥ 1 and dim 2 or 3")
        rng = np.random.default_rng(self.seed)
        k = rng.normal(size=(self.modes, 3))
        if self.dim == 2:
            k[:, 2] = 0.0
        k *= (2.0 * np.pi / self.wavelength) / np.linalg.norm(k, axis=1, keepdims=True)
        if self.dim == 2:
            # Stream function ψ = a sin(k·x + φ): u = a cos(…) (k_y, −k_x).
            b = np.column_stack([k[:, 1], -k[:, 0], np.zeros(self.modes)])
            b *= rng.normal(size=(self.modes, 1))
        else:
            b = np.cross(k, rng.normal(size=(self.modes, 3)))
        # Scale so that the RMS speed of the flow is ``amplitude``.
        rms = np.sqrt(0.5 * np.sum(b**2))
        b *= self.amplitude / rms if rms > 0 else 0.0
        phase = rng.uniform(0.0, 2.0 * np.pi, self.modes)
        omega = rng.normal(0.0, self.frequency, self.modes)
        table = np.column_stack([k, b, phase, omega]).ravel()
        object.__setattr__(self, "_params", np.concatenate([[self.coefficient, self.modes],
                                                            table]))

    def velocity(self, t: float, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """The flow ``u(x, t)`` at positions (n, d)."""
        p = self._params[2:].reshape(self.modes, 8)
        points = np.zeros((position.shape[0], 3))
        points[:, : position.shape[1]] = position
        phase = points @ p[:, :3].T + p[:, 6] + p[:, 7] * t
        return np.asarray((np.cos(phase) @ p[:, 3:6])[:, : position.shape[1]])

    def pointwise_parameters(self) -> NDArray[np.float64]:
        return self._params

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        _kernels.add_curl_noise(ctx.t, ctx.position, ctx.velocity, ctx.mass, self._params, out)


@dataclass(frozen=True, kw_only=True)
class Buoyancy:
    """Hot particles rise: ``f = m g_b (1 − age/lifetime)^cooling`` (fire and smoke).

    The lift is strongest at birth and fades as a particle cools with normalised age, the
    way Reeves' Genesis fire cooled from white through red.

    Parameters
    ----------
    acceleration : sequence of float
        Lift at birth, m/s² (pointing up).
    cooling : float
        Exponent of the fade with normalised age.
    """

    acceleration: Sequence[float]
    cooling: float = 1.0

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        particles = ctx.particles
        lift = np.asarray(self.acceleration, dtype=np.float64)[: ctx.dim]
        # One compiled pass (NumPy's five passes over 10⁶ particles took 19 ms a step).
        _kernels.add_buoyancy(particles.field("age"), particles.field("lifetime"), ctx.mass,
                              np.ascontiguousarray(lift), float(self.cooling), out)


def _rows(kernel: Any, params: NDArray[np.float64], ctx: ForceContext,
          out: NDArray[np.float64]) -> None:
    """Apply a pointwise acceleration kernel row by row and add ``m a`` into ``out``."""
    acc = np.zeros(ctx.n * ctx.dim)
    _kernels.apply_pointwise(kernel, ctx.t, ctx.position.reshape(-1), ctx.velocity.reshape(-1),
                             ctx.mass, ctx.dim, params, acc)
    out += ctx.mass[:, None] * acc.reshape(ctx.n, ctx.dim)


@dataclass(frozen=True, kw_only=True)
class Vortex:
    """A swirl about an axis that particles are dragged along (Sims' Particle Dreams).

    Flow ``u = Ω (â × ρ) exp(−|ρ|²/R²)``, with ``ρ`` the offset from the axis through
    ``center``; it depends on the distance to the axis only, so ``∇·u = 0``. Particles feel
    ``f = c (u − v)``.

    Parameters
    ----------
    center, axis : sequence of float
        A point on the axis and its direction (3 components; z is ignored in 2-D).
    angular_speed : float
        Ω, rad/s, at the axis.
    radius : float
        R, m: how far the swirl reaches.
    coefficient : float
        c, kg/s.
    """

    center: Sequence[float]
    axis: Sequence[float] = (0.0, 0.0, 1.0)
    angular_speed: float = 1.0
    radius: float = 1.0
    coefficient: float = 1.0
    pointwise_kernel: ClassVar[Any] = _kernels.vortex_pointwise

    def pointwise_parameters(self) -> NDArray[np.float64]:
        center = np.zeros(3)
        center[: len(self.center)] = self.center
        axis = np.asarray(self.axis, dtype=np.float64)
        axis = axis / np.linalg.norm(axis)
        return np.array([self.coefficient, *center, *axis, self.angular_speed, self.radius])

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        _rows(type(self).pointwise_kernel, self.pointwise_parameters(), ctx, out)


@dataclass(frozen=True, kw_only=True)
class Attractor:
    """A softened point attractor (negative ``strength``: a repeller).

    ``a = s (c − x) / (|c − x|² + ε²)^{3/2}``, the field of the potential
    ``U = −m s / √(|c − x|² + ε²)``.

    Parameters
    ----------
    center : sequence of float
    strength : float
        s, m³/s².
    softening : float
        ε, m, keeps the pull finite at the centre.
    """

    center: Sequence[float]
    strength: float
    softening: float = 0.05
    pointwise_kernel: ClassVar[Any] = _kernels.attractor_pointwise

    def pointwise_parameters(self) -> NDArray[np.float64]:
        return np.array([self.strength, *self.center, self.softening], dtype=np.float64)

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        _rows(type(self).pointwise_kernel, self.pointwise_parameters(), ctx, out)

    def energy(self, ctx: ForceContext) -> float:
        """``Σ −m s / √(|c − x|² + ε²)``, J."""
        offset = ctx.position - np.asarray(self.center, dtype=np.float64)
        distance = np.sqrt(np.einsum("ij,ij->i", offset, offset) + self.softening**2)
        return float(-np.sum(ctx.mass * self.strength / distance))


@dataclass(frozen=True, kw_only=True)
class Wind:
    """Drag toward a wind that gusts: ``f = c (w(x, t) − v)``.

    ``w = ŵ (U + G g(t − x·ŵ/U))`` with ``g`` a normalised sum of ``modes`` sines of random
    periods between ``gust_period / 2`` and ``2 gust_period`` (seeded): irregular gusts of
    amplitude ``G`` that sweep downwind at the wind speed (Taylor's frozen turbulence), so
    neighbouring particles feel a gust one after another, not all at once.

    Parameters
    ----------
    direction : sequence of float
        Where the wind blows to.
    speed : float
        Mean wind speed U, m/s.
    gust : float
        Gust amplitude G, m/s (0: steady wind).
    gust_period : float
        Typical time between gusts, s.
    coefficient : float
        ``c``, kg/s: how strongly particles follow the air.
    modes : int
        Sines in ``g``.
    seed : int
    """

    direction: Sequence[float]
    speed: float
    gust: float = 0.0
    gust_period: float = 3.0
    coefficient: float = 1.0
    modes: int = 4
    seed: int = 0
    pointwise_kernel: ClassVar[Any] = _kernels.wind_pointwise
    _params: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        direction = np.zeros(3)
        direction[: len(self.direction)] = self.direction
        norm = float(np.linalg.norm(direction))
        if norm == 0:
            raise ValueError("wind direction must not be zero")
        if self.speed < 0 or self.gust < 0 or self.coefficient < 0:
            raise ValueError("wind speed, gust and coefficient must be ≥ 0")
        if not self.gust_period > 0 or self.modes < 1:
            raise ValueError("wind gust_period must be > 0 and modes ≥ 1")
        rng = np.random.default_rng(self.seed)
        periods = self.gust_period * 2.0 ** rng.uniform(-1.0, 1.0, self.modes)
        amplitudes = rng.uniform(0.5, 1.0, self.modes)
        amplitudes /= amplitudes.sum()  # |g| ≤ 1
        modes = np.column_stack([amplitudes, 2.0 * np.pi / periods,
                                 rng.uniform(0.0, 2.0 * np.pi, self.modes)])
        params = np.concatenate([direction / norm, [self.speed, self.gust, self.coefficient],
                                 modes.ravel()])
        object.__setattr__(self, "_params", params)

    def pointwise_parameters(self) -> NDArray[np.float64]:
        return self._params

    def air_velocity(self, position: NDArray[np.float64], t: float) -> NDArray[np.float64]:
        """``w(x, t)`` at positions (n, d), m/s."""
        d = position.shape[1]
        unit = self._params[:d]
        delay = position @ unit / self.speed if self.speed > 0 else np.zeros(len(position))
        modes = self._params[6:].reshape(-1, 3)
        phase = modes[:, 1][None, :] * (t - delay)[:, None] + modes[:, 2][None, :]
        gust = (modes[:, 0][None, :] * np.sin(phase)).sum(axis=1)
        return np.asarray((self.speed + self.gust * gust)[:, None] * unit[None, :])

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        _rows(type(self).pointwise_kernel, self.pointwise_parameters(), ctx, out)
