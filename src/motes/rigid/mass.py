"""Mass properties of rigid shapes: mass, centre of mass and inertia about it.

Primitives use their closed forms; a closed triangle mesh uses the polyhedral integrals
(the signed tetrahedra from the origin to each face, whose covariance is exact: Blow &
Binstock 2004, *How to find the inertia tensor of a 3D solid body represented by a
triangle mesh*; the same result as Mirtich 1996's surface integrals), never its samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.geometry.mesh import TriangleMesh

__all__ = ["MassProperties", "box", "cylinder", "mesh", "sphere"]


@dataclass(frozen=True)
class MassProperties:
    """Mass, centre of mass and inertia of one body at unit orientation.

    Attributes
    ----------
    mass : float
        kg (kg/m in 2-D).
    center : ndarray, shape (d,)
        Centre of mass in the shape's own frame, m.
    inertia : ndarray, shape (3, 3), or a float in 2-D
        Inertia tensor about the centre of mass in the body frame, kg m² (kg m in 2-D:
        the polar moment about z).
    volume : float
        m³ (m² in 2-D).
    """

    mass: float
    center: NDArray[np.float64]
    inertia: NDArray[np.float64] | float
    volume: float

    def scaled_to(self, mass: float) -> MassProperties:
        """The same shape with another total mass (uniform density)."""
        factor = mass / self.mass
        return MassProperties(mass=mass, center=self.center, inertia=self.inertia * factor,
                              volume=self.volume)


def _check(density: float) -> None:
    if not density > 0:
        raise ValueError(f"density must be > 0, got {density}")


def box(size: ArrayLike, density: float) -> MassProperties:
    """A box of edge lengths ``size`` (2 or 3), centred at the origin.

    3-D: ``I = m/12 diag(b² + c², a² + c², a² + b²)``; 2-D: ``I_z = m (a² + b²)/12``.
    """
    _check(density)
    edges = np.asarray(size, dtype=np.float64)
    if edges.shape not in ((2,), (3,)) or np.any(edges <= 0):
        raise ValueError(f"box size needs 2 or 3 positive lengths, got {edges.tolist()}")
    volume = float(np.prod(edges))
    mass = density * volume
    squares = edges**2
    if edges.shape == (2,):
        return MassProperties(mass=mass, center=np.zeros(2), volume=volume,
                              inertia=mass * float(squares.sum()) / 12.0)
    inertia = mass / 12.0 * np.diag([squares[1] + squares[2], squares[0] + squares[2],
                                     squares[0] + squares[1]])
    return MassProperties(mass=mass, center=np.zeros(3), inertia=inertia, volume=volume)


def sphere(radius: float, density: float, dim: int = 3) -> MassProperties:
    """A ball (3-D: ``I = 2/5 m r²``) or a disc (2-D: ``I_z = m r²/2``)."""
    _check(density)
    if not radius > 0:
        raise ValueError(f"radius must be > 0, got {radius}")
    if dim == 2:
        area = math.pi * radius**2
        mass = density * area
        return MassProperties(mass=mass, center=np.zeros(2), inertia=0.5 * mass * radius**2,
                              volume=area)
    volume = 4.0 / 3.0 * math.pi * radius**3
    mass = density * volume
    return MassProperties(mass=mass, center=np.zeros(3), volume=volume,
                          inertia=0.4 * mass * radius**2 * np.eye(3))


def cylinder(radius: float, height: float, density: float) -> MassProperties:
    """A solid cylinder along z, centred at the origin:
    ``I_xx = I_yy = m (3 r² + h²)/12``, ``I_zz = m r²/2``."""
    _check(density)
    if not (radius > 0 and height > 0):
        raise ValueError("cylinder radius and height must be > 0")
    volume = math.pi * radius**2 * height
    mass = density * volume
    across = mass * (3.0 * radius**2 + height**2) / 12.0
    return MassProperties(mass=mass, center=np.zeros(3), volume=volume,
                          inertia=np.diag([across, across, 0.5 * mass * radius**2]))


def mesh(shape: TriangleMesh, density: float) -> MassProperties:
    """A closed, outward-oriented triangle mesh of uniform density.

    Each face ``(a, b, c)`` and the origin span a tetrahedron of signed volume
    ``v = a·(b × c)/6`` and second-moment (covariance) ``C = v/20 (a aᵀ + b bᵀ + c cᵀ +
    s sᵀ)``, ``s = a + b + c``; summed over faces they give the solid's volume, first moment
    ``Σ v s/4`` and covariance exactly. The inertia about the centre of mass is
    ``ρ (tr(C') E − C')`` with ``C' = C − V x̄ x̄ᵀ`` (Blow & Binstock 2004).
    """
    _check(density)
    v = shape.vertices
    a, b, c = (v[shape.triangles[:, k]] for k in range(3))
    signed = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    volume = float(signed.sum())
    if not volume > 0:
        raise ValueError("mesh encloses no volume (open, or faces oriented inwards)")
    total = a + b + c
    center = (signed[:, None] * total).sum(axis=0) / (4.0 * volume)
    covariance = np.einsum("f,fi,fj->ij", signed / 20.0, a, a)
    covariance += np.einsum("f,fi,fj->ij", signed / 20.0, b, b)
    covariance += np.einsum("f,fi,fj->ij", signed / 20.0, c, c)
    covariance += np.einsum("f,fi,fj->ij", signed / 20.0, total, total)
    covariance -= volume * np.outer(center, center)  # about the centre of mass
    inertia = density * (np.trace(covariance) * np.eye(3) - covariance)
    return MassProperties(mass=density * volume, center=center, inertia=inertia,
                          volume=volume)
