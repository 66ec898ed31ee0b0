"""Rotations of rigid bodies: unit quaternions (w, x, y, z) and 2-D angles."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["euler_quaternion", "implicit_spin", "multiply", "quaternion_matrix",
           "rotation_quaternion", "skew"]


def quaternion_matrix(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation matrix of a unit quaternion (w, x, y, z), shape (3, 3)."""
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def rotation_quaternion(rotation: NDArray[np.float64]) -> NDArray[np.float64]:
    """``exp(r/2)``: the unit quaternion of a rotation vector r (axis × angle, rad)."""
    angle = float(np.linalg.norm(rotation))
    if angle < 1e-300:
        return np.array([1.0, 0.0, 0.0, 0.0])
    axis = rotation / angle
    return np.concatenate([[np.cos(0.5 * angle)], np.sin(0.5 * angle) * axis])


def multiply(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Hamilton product a ⊗ b."""
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def euler_quaternion(degrees: ArrayLike) -> NDArray[np.float64]:
    """The quaternion of Euler angles (x, y, z) in degrees applied in that order about the
    fixed axes (Blender's default ``XYZ`` rotation mode): ``q = q_z ⊗ q_y ⊗ q_x``."""
    angles = np.radians(np.asarray(degrees, dtype=np.float64).reshape(3))
    q = np.array([1.0, 0.0, 0.0, 0.0])
    for axis in range(3):
        q = multiply(rotation_quaternion(angles[axis] * np.eye(3)[axis]), q)
    return q


def skew(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """The matrix of ``a × ·``, (3, 3)."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def implicit_spin(rotation: NDArray[np.float64], inertia: NDArray[np.float64],
                  omega: NDArray[np.float64], torque: NDArray[np.float64],
                  dt: float) -> NDArray[np.float64]:
    """World angular velocity after a step of ``I ω̇ + ω × I ω = τ``, rad/s, (3,).

    One Newton step on ``I (ω₁ − ω₀) + h ω₁ × I ω₁ = h τ`` from ω₀ in the body frame
    (Catto 2015, *Numerical methods*, GDC): the gyroscopic term taken explicitly gains
    energy and blows up a fast-spinning asymmetric body. ``rotation`` is body to world
    (3, 3), ``inertia`` the body-frame tensor (3, 3), ``omega`` and ``torque`` (3,) in
    the world frame.
    """
    spin = rotation.T @ omega
    residual = dt * (np.cross(spin, inertia @ spin) - rotation.T @ torque)
    jacobian = inertia + dt * (skew(spin) @ inertia - skew(inertia @ spin))
    return np.asarray(rotation @ (spin - np.linalg.solve(jacobian, residual)))
