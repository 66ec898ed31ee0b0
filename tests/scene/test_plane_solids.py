"""A 2-D fluid run's solids in its USD stage: flat meshes in the plane that go where the
simulation puts their samples (rigid bodies by their pose, sponges by theirs)."""

from __future__ import annotations

import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.io.export import export_run
from motes.io.runfile import read_frame
from motes.scene import load_scene

pytest.importorskip("pxr", reason="usd-core is in the dev extra")


def _inside_convex(outline: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Which points lie inside a counter-clockwise convex polygon (k, 2)."""
    edge = np.roll(outline, -1, axis=0) - outline
    offset = points[:, None, :] - outline[None, :, :]
    cross = edge[None, :, 0] * offset[..., 1] - edge[None, :, 1] * offset[..., 0]
    return np.all(cross >= -1e-9, axis=1)


@pytest.mark.parametrize(("scene", "model", "prim", "overrides"), [
    # A slab tipped 30° and spinning as it falls: its outline must turn with its samples.
    ("float-2d", "slab", "slab", ("bodies[0].orientation=30", "bodies[0].angular_velocity=3.0")),
    ("sponge-drop", "porous", "porous_0", ()),
])
def test_each_solid_is_a_flat_mesh_holding_its_samples_every_frame(tmp_path, scene, model,
                                                                   prim, overrides):
    from pxr import Usd, UsdGeom

    from motes.app.cli.common import stage_props

    out = tmp_path / scene
    run_scene(load_scene(scene, ("simulation.frames=3", "simulation.fps=60", *overrides)), out)
    export_run(out, ("usd",), props=stage_props(out))
    stage = Usd.Stage.Open(str(out / "export" / "motes.usdc"))
    mesh = UsdGeom.Mesh(stage.GetPrimAtPath(f"/motes/surfaces/{prim}"))
    assert mesh
    turned = []
    for index in range(4):
        points = np.array(mesh.GetPointsAttr().Get(index), dtype=float)
        assert np.all(points[:, 2] == 0.0)  # in the run's plane
        outline = points[1:, :2]  # the fan's rim, about its centre (vertex 0)
        samples = read_frame(out, index).models[model]["position"]
        assert _inside_convex(outline, samples).all(), index
        turned.append(np.arctan2(*(outline[1] - outline[0])[::-1]))
    if scene == "float-2d":
        assert abs(turned[-1] - turned[0]) > 0.05  # it did turn (3 rad/s for 0.05 s)
