"""Body: what one rigid body is — its mass properties, shape, material and whether it moves
by itself."""

from __future__ import annotations

from dataclasses import dataclass

from motes.geometry.keyframes import Keyframes
from motes.rigid.mass import MassProperties
from motes.rigid.shapes import Shape

__all__ = ["Body"]


@dataclass(frozen=True, kw_only=True)
class Body:
    """One rigid body of :class:`motes.rigid.RigidBodies`.

    Parameters
    ----------
    properties : MassProperties
        Mass and inertia about the centre of mass (:mod:`motes.rigid.mass`).
    shape : Shape or None
        Its shape (:mod:`motes.rigid.shapes`), for contacts and samples; None: no contacts.
    name : str or None
        Its name in ``run.h5`` and ``diagnostics.csv`` (default ``body<k>``).
    restitution : float
        Coefficient of restitution in [0, 1].
    friction : float
        Coulomb friction coefficient ≥ 0.
    dynamic : bool
        False: the body is moved, not pushed — fixed where it is placed, or carried along
        ``path``, turning at its constant angular velocity; it pushes fluid and other bodies
        and nothing pushes it (infinite mass in contacts).
    release : float
        A dynamic body is held where it is placed (as if not dynamic) until this time, s.
    path : Keyframes or None
        For a body that is not dynamic: its centre's offset over time from where it is
        placed, m.
    color : tuple of float
        RGB in [0, 1], for drawing its samples.
    """

    properties: MassProperties
    shape: Shape | None = None
    name: str | None = None
    restitution: float = 0.0
    friction: float = 0.5
    dynamic: bool = True
    release: float = 0.0
    path: Keyframes | None = None
    color: tuple[float, float, float] = (0.6, 0.42, 0.25)

    def __post_init__(self) -> None:
        if not 0.0 <= self.restitution <= 1.0 or self.friction < 0:
            raise ValueError(f"body {self.name}: restitution must be in [0, 1] and "
                             "friction ≥ 0")
        if self.path is not None and self.dynamic:
            raise ValueError(f"body {self.name}: a path moves a body that is not dynamic")
        if self.release < 0 or (self.release > 0 and not self.dynamic):
            raise ValueError(f"body {self.name}: release is a time ≥ 0 at which a dynamic "
                             "body is let go")

    @classmethod
    def of(cls, shape: Shape, *, density: float | None = None, mass: float | None = None,
           **options: object) -> Body:
        """A body of ``shape`` with uniform ``density`` (kg/m^d) or total ``mass`` (kg)."""
        if (density is None) == (mass is None):
            raise ValueError("give a body's density or its mass, one of them")
        properties = (shape.properties(density) if density is not None
                      else shape.properties(1.0).scaled_to(float(mass)))  # type: ignore[arg-type]
        return cls(properties=properties, shape=shape, **options)  # type: ignore[arg-type]
