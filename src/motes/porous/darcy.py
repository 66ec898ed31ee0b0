"""Pressure-driven flow at a porous body's faces: intake from the fluid touching it and
seepage into the air, both by Darcy's law across half a sample.

A face under fluid at pressure p_f has the potential ``Φ_f = p_f − ρ_w g·x_f``; an open
face in air (one that seeps: not facing up) ``Φ_a = −ρ_w g·x_f`` (atmospheric pressure).
The flux across the half sample between a face and its sample's centre is
``2 C (Φ_face − Φ_i)`` (C the face conductance ``ρ_w K d^(dim−2)/μ``; the water on the
fluid's side is mobile, k_r = 1): into the body where the fluid pushes harder than the
pores' suction and pressure resist, out into the air only (air does not flow in). The
saturated samples' potentials come from the steady solve of
:func:`motes.porous.saturated.saturated_potential` with these faces as its boundary, so a
pond's pressure drives water through a saturated body at once, as Darcy's law says: the
flux through a saturated slab of thickness L under a pond of depth H is ``K ρ_w g (H +
L) / (μ L)`` per area (Darcy 1856; Bear 1972, §5.10), and into a dry one the wet front's
suction adds to the head (Green & Ampt 1911).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motes.porous.faces import face_normals
from motes.porous.saturated import saturated_potential

__all__ = ["FaceFlows", "face_flows"]


@dataclass(frozen=True)
class FaceFlows:
    """One transport step's potentials and face flows.

    Attributes
    ----------
    potential : ndarray, shape (n,)
        Φ with the saturated samples' steady values, Pa.
    intake : ndarray, shape (n,)
        Flow in from the fluid through each sample's wet faces, kg/s (per metre in 2-D).
    seepage : ndarray, shape (n,)
        Flow out into the air through each sample's dry seepage faces, kg/s.
    """

    potential: NDArray[np.float64]
    intake: NDArray[np.float64]
    seepage: NDArray[np.float64]


def face_flows(faces: NDArray[np.int64], position: NDArray[np.float64],
               rotation: NDArray[np.float64], spacing: float, potential: NDArray[np.float64],
               saturated: NDArray[np.bool_], wet_pressure: NDArray[np.float64],
               seeps: NDArray[np.bool_],
               gravity: NDArray[np.float64], density: float, conductance: float
               ) -> FaceFlows:
    """The steady saturated potentials and the flows through wet and dry faces.

    Parameters
    ----------
    faces : ndarray of int, shape (n, 2·dim)
    position : ndarray, shape (n, dim)
        Sample centres, m.
    rotation : ndarray, shape (dim, dim)
        The body's frame (face normals turn with it).
    spacing : float
        d, m.
    potential : ndarray, shape (n,)
        Φ now, Pa.
    saturated : ndarray of bool, shape (n,)
    wet_pressure : ndarray, shape (n, 2·dim)
        Fluid pressure on each open face under fluid, Pa; NaN where there is none.
    seeps : ndarray of bool, shape (n, 2·dim)
        Open faces that may seep into the air (not facing up).
    gravity : ndarray, shape (dim,)
    density : float
        ρ_w, kg/m³.
    conductance : float
        C, kg/(s·Pa).
    """
    dim = position.shape[1]
    wet = np.isfinite(wet_pressure)
    # Pores behind a face under water are full (the fluid keeps them so): those samples
    # belong to the saturated zone, whose steady solve sets what crosses the face.
    saturated = saturated | wet.any(axis=1)
    normals = face_normals(dim) @ rotation.T  # (2·dim, dim), world frame
    where = position[:, None, :] + 0.5 * spacing * normals[None, :, :]  # face centres
    height = density * (where @ gravity)  # ρ_w g·x_f, (n, 2·dim)
    air = seeps & ~wet & saturated[:, None]
    boundary = np.where(wet, wet_pressure - height, np.nan)
    # Seepage faces hold atmospheric pressure only while water flows out through them:
    # drop those the solve would draw air in through, and solve again.
    for _ in range(4):
        given = np.where(air, -height, boundary)
        solved = saturated_potential(faces, saturated, potential, given, conductance)
        inward = air & (solved[:, None] < -height)
        if not inward.any():
            break
        air &= ~inward
    intake = 2 * conductance * np.where(wet, np.maximum(boundary - solved[:, None], 0.0), 0.0)
    seepage = 2 * conductance * np.where(air, np.maximum(solved[:, None] + height, 0.0), 0.0)
    return FaceFlows(potential=solved, intake=intake.sum(axis=1), seepage=seepage.sum(axis=1))
