"""Rigid bodies alone against analytic mechanics.

* Torque-free tumbling: kinetic energy and angular momentum are invariants of Euler's
  equations; motes' step is first order, so their drift must halve with the step; and
  spin about the intermediate principal axis is unstable (Dzhanibekov; Landau & Lifshitz,
  *Mechanics*, §37).
* A box sliding down an incline with Coulomb friction accelerates at g (sin α − μ cos α)
  (any mechanics text; Coulomb 1785).
* A closed triangle mesh of a box has the box's mass and inertia: ``m (b² + c²)/12`` …
  (the polyhedral integrals of Mirtich, J. Graphics Tools 1, 1996, against the closed
  form).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

__all__ = ["IncLineFriction", "MeshInertia", "TorqueFreeTumbling"]

G = 9.81


class TorqueFreeTumbling(ValidationCase):
    name = "rigid-tumbling"
    title = "A free body keeps E and L (first order in the step); the middle axis flips"
    reference = "E and L invariant under Euler's equations; intermediate axis unstable"
    source = "Landau & Lifshitz, Mechanics (1976), §37"
    band: ClassVar[float] = 0.25
    """Band on the fitted order of the drift (first order: 1 ± 0.25)."""
    inertia = np.diag([1.0, 2.0, 3.0])

    def _top(self, omega: np.ndarray, dt: float, seconds: float):  # type: ignore[no-untyped-def]
        from motes.rigid import Body, RigidBodies
        from motes.rigid import mass as shapes
        from motes.world import World

        properties = shapes.MassProperties(mass=1.0, center=np.zeros(3), inertia=self.inertia,
                                           volume=1.0)
        bodies = RigidBodies([Body(properties=properties)], [[0.0, 0.0, 0.0]],
                             angular_velocity=[omega], max_step=dt)
        return bodies, World([bodies], fps=1.0 / seconds)

    def run(self, quick: bool) -> Outcome:
        from motes.rigid.rotation import quaternion_matrix

        omega = np.array([0.3, 1.0, 0.2])
        energy0 = 0.5 * omega @ self.inertia @ omega
        momentum0 = self.inertia @ omega
        steps = (4e-3, 2e-3, 1e-3)
        drifts = []
        for dt in steps:
            bodies, world = self._top(omega, dt, 10.0)
            world.run(frames=1)
            drifts.append((abs(bodies.kinetic_energy() / energy0 - 1.0),
                           float(np.linalg.norm(bodies.angular_momentum() - momentum0)
                                 / np.linalg.norm(momentum0))))
        drift = np.array(drifts)
        orders = np.log2(drift[:-1] / drift[1:])
        flips = []
        # The flip takes 30 s of 1 ms steps per axis; the quick suite checks the drift only
        # (tests/rigid runs the flips in CI).
        for axis in () if quick else range(3):
            spin = np.full(3, 1e-3)
            spin[axis] = 2.0
            bodies, world = self._top(spin, 1e-3, 0.1)
            along = []
            for _ in range(300):  # 30 s
                world.advance_frame()
                body_frame = (quaternion_matrix(bodies.orientation[0]).T
                              @ bodies.angular_velocity[0])
                along.append(body_frame[axis] / 2.0)
            flips.append(bool(min(along) < -0.9))
        ok = bool(np.all(np.abs(orders - 1.0) <= self.band)
                  and (quick or flips == [False, True, False]))
        return Outcome(
            measured=float(orders.mean()), expected=1.0,
            tolerance=f"drift order 1 ± {self.band}; only the middle axis flips",
            passed=ok, summary=f"10 s at dt = 4, 2, 1 ms; flips about axes 1, 2, 3: "
                               f"{flips if flips else 'not run (quick)'}",
            rows=[("energy drift at 1 ms", f"{drift[-1, 0]:.2e}"),
                  ("angular momentum drift at 1 ms", f"{drift[-1, 1]:.2e}"),
                  ("fitted orders (E, L)", ", ".join(f"{o:.2f}" for o in orders.ravel()))],
            figure=Figure("step (s)", "relative drift after 10 s", [
                Series.of("energy", steps, drift[:, 0], "points"),
                Series.of("angular momentum", steps, drift[:, 1], "points"),
                Series.of("first order", steps, drift[-1, 0] * np.array(steps) / steps[-1],
                          "dashed")], log_x=True, log_y=True))


class IncLineFriction(ValidationCase):
    name = "rigid-incline"
    title = "A box slides down a 30° incline at g (sin α − μ cos α)"
    reference = "Coulomb friction on an incline"
    source = "Coulomb (1785); any mechanics text"
    band: ClassVar[float] = 0.02
    """Relative band on the speed after 1 s (a 1 ms step)."""

    def run(self, quick: bool) -> Outcome:
        from motes.rigid import Body, Box, RigidBodies, Wall
        from motes.world import World

        alpha, results = math.radians(30.0), []
        for mu in (0.0, 0.2, 0.4):
            normal = np.array([-math.sin(alpha), math.cos(alpha)])
            box = RigidBodies([Body.of(Box((0.2, 0.1)), density=500.0)], [normal * 0.05],
                              orientation=[alpha], gravity=[0.0, -G],
                              walls=[Wall.make([0.0, 0.0], normal, friction=mu)], max_step=1e-3)
            World([box], fps=10.0).run(frames=10)
            speed = float(box.velocity[0] @ -np.array([math.cos(alpha), math.sin(alpha)]))
            results.append((mu, speed, G * (math.sin(alpha) - mu * math.cos(alpha))))
        errors = [abs(s / e - 1) for _, s, e in results]
        return Outcome(
            measured=max(errors), expected=0.0, tolerance=f"±{self.band:.0%} at every μ",
            passed=max(errors) <= self.band,
            summary=", ".join(f"μ = {m}: {s:.4f} m/s ({e:.4f})" for m, s, e in results),
            figure=Figure("friction μ", "speed after 1 s (m/s)", [
                Series.of("motes", [r[0] for r in results], [r[1] for r in results], "points"),
                Series.of("g (sin α − μ cos α) · 1 s", [0, 0.4],
                          [G * math.sin(alpha), G * (math.sin(alpha) - 0.4 * math.cos(alpha))],
                          "dashed")]))


class MeshInertia(ValidationCase):
    name = "mesh-inertia"
    title = "A triangle-mesh box has the closed-form box's mass and inertia"
    reference = "box inertia m (b² + c²)/12 about each principal axis"
    source = "closed form; Mirtich, J. Graphics Tools 1 (1996) for the mesh integrals"
    band: ClassVar[float] = 1e-12

    def run(self, quick: bool) -> Outcome:
        from motes.geometry.mesh import TriangleMesh
        from motes.rigid import mass as shapes

        size, density, angle = np.array([0.3, 0.2, 0.1]), 700.0, 0.4
        corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5)
                            for z in (-0.5, 0.5)]) * size
        faces = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                 [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
        turn = np.array([[math.cos(angle), -math.sin(angle), 0.0],
                         [math.sin(angle), math.cos(angle), 0.0], [0.0, 0.0, 1.0]])
        offset = np.array([1.0, -2.0, 0.5])
        mesh = TriangleMesh(vertices=corners @ turn.T + offset,
                            triangles=np.array(faces, dtype=np.int64))
        meshed = shapes.mesh(mesh, density)
        mass = density * float(np.prod(size))
        a, b, c = size
        exact = turn @ np.diag([mass * (b * b + c * c), mass * (a * a + c * c),
                                mass * (a * a + b * b)]) @ turn.T / 12.0
        error = max(abs(meshed.mass / mass - 1),
                    float(np.abs(meshed.inertia - exact).max() / np.abs(exact).max()),
                    float(np.abs(meshed.center - offset).max()))
        return Outcome(
            measured=error, expected=0.0, tolerance=f"≤ {self.band:.0e} relative",
            passed=error <= self.band, summary="0.3 × 0.2 × 0.1 m box, turned 0.4 rad, "
                                               "off the origin",
            figure=Figure("inertia tensor entry (row-major)", "kg m²", [
                Series.of("mesh integrals", range(1, 10), meshed.inertia, "points"),
                Series.of("closed form", range(1, 10), exact, "dashed")]))
