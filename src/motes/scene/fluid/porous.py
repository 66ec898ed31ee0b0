"""The porous parts of ``model = "fluid"`` scenes: bodies, their output and their books."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.geometry.keyframes import Keyframes
from motes.geometry.mesh import lattice_inside, load_mesh
from motes.porous import MATERIALS, PorousBody
from motes.porous.model import sample_arrays
from motes.scene.fluid.porous_spec import PorousSpec
from motes.scene.fluid.schema import FluidScene
from motes.sph import fluid_block

__all__ = ["porous_bodies", "porous_columns", "porous_models"]

_OVERRIDES = ("porosity", "permeability", "suction", "absorption_rate")


def _body(spec: PorousSpec, spacing: float, gravity: NDArray[np.float64]) -> PorousBody:
    changes = {name: getattr(spec, name) for name in _OVERRIDES
               if getattr(spec, name) is not None}
    if spec.density is not None:
        changes["solid_density"] = spec.density
    material = MATERIALS[spec.material].with_(**changes)
    step = spec.spacing if spec.spacing is not None else spacing
    if spec.mesh is not None:
        mesh = load_mesh(spec.mesh).placed(spec.scale, spec.offset)
        samples = lattice_inside(mesh, step)
        if len(samples) == 0:
            raise ValueError(f"porous mesh {spec.mesh} holds no lattice cell of spacing {step}")
    else:
        assert spec.lower is not None and spec.upper is not None
        samples = fluid_block(spec.lower, spec.upper, step)
    soft = spec.soft
    squeeze = 0.0 if soft is None else (soft.squeeze_modulus if soft.squeeze_modulus
                                        is not None else soft.stiffness / step)
    body = PorousBody(position=samples, spacing=step, material=material, gravity=gravity,
                      initial_saturation=spec.saturation, carried=spec.dynamic,
                      deforming=soft is not None, squeeze_modulus=squeeze,
                      pressure_faces=spec.intake == "darcy",
                      path=Keyframes(spec.motion) if spec.motion is not None else None)
    body.move_to(0.0)  # a motion may start away from where the body is placed
    return body


def porous_bodies(scene: FluidScene, gravity: NDArray[np.float64]) -> list[PorousBody]:
    """One body per ``[[porous]]`` entry, sampled on its lattice (a dynamic one is
    carried by its rigid body: :func:`motes.scene.fluid.bodies.scene_bodies`)."""
    return [_body(spec, scene.fluid.spacing, gravity) for spec in scene.porous]


def porous_models(bodies: list[PorousBody]) -> dict[str, dict[str, NDArray[Any]]]:
    """The bodies' samples as ``run.h5`` stores them (``models/porous``), all bodies
    together (:func:`motes.porous.model.sample_arrays`)."""
    return {"porous": sample_arrays(bodies)} if bodies else {}


def porous_columns(bodies: list[PorousBody], specs: list[PorousSpec]
                   ) -> dict[str, float]:
    """``wetted_volume`` (samples with S ≥ 0.5, m³ or m² in 2-D) and ``wet_front``.

    The wet front is the first body's lowest wet sample height for ``front = "down"`` and
    its highest for ``"up"`` (along −g; NaN while nothing is wet).
    """
    wetted = sum(float(np.count_nonzero(b.saturation >= 0.5)) * b.volume for b in bodies)
    row: dict[str, float] = {"wetted_volume": wetted}
    if bodies:
        body, spec = bodies[0], specs[0]
        g = body.gravity
        up = -g / np.linalg.norm(g) if np.any(g) else np.eye(body.dim)[-1]
        height = body.position @ up
        wet = body.saturation >= 0.5
        if not wet.any():
            row["wet_front"] = float("nan")
        else:
            row["wet_front"] = float(height[wet].min() if spec.front == "down"
                                     else height[wet].max())
    return row
