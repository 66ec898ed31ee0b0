"""``motes mesh``: a 3-D fluid run's frames to OUT/surface/NNNNNN.ply, byte-identical on a
rerun; a 2-D or non-fluid run, bad frames and bad options get one line and exit code 2."""

from __future__ import annotations

from plyfile import PlyData
from typer.testing import CliRunner

from motes.app.cli import app
from motes.app.runner import run_scene
from motes.scene.load import load_scene

runner = CliRunner()
COARSE = ("fluid.spacing=0.1", "simulation.frames=2")


def test_mesh_writes_one_closed_surface_per_frame_and_reruns_byte_identical(tmp_path):
    run_scene(load_scene("dam-break-3d", COARSE), tmp_path)
    result = runner.invoke(app, ["mesh", str(tmp_path), "-q"])
    assert result.exit_code == 0, result.output
    files = sorted((tmp_path / "surface").glob("*.ply"))
    assert [f.name for f in files] == ["000000.ply", "000001.ply", "000002.ply"]
    first = [f.read_bytes() for f in files]
    ply = PlyData.read(str(files[0]))
    assert ply["vertex"].count > 100 and ply["face"].count > 200
    assert {"x", "y", "z", "velocity_x"} <= {p.name for p in ply["vertex"].properties}
    again = runner.invoke(app, ["mesh", str(tmp_path), "-q", "--frames", "1:3",
                                "--anisotropic"])
    assert again.exit_code == 0, again.output
    assert [f.read_bytes() for f in files][1:] == first[1:]
    iso = runner.invoke(app, ["mesh", str(tmp_path), "-q", "--frames", "0", "--isotropic"])
    assert iso.exit_code == 0 and (tmp_path / "surface" / "000000.ply").read_bytes() != first[0]
    assert not list((tmp_path / "surface").glob("*.partial"))


def test_what_cannot_be_meshed_is_one_line(tmp_path):
    flat = tmp_path / "flat"
    run_scene(load_scene("dam-break-2d", ("simulation.frames=1",)), flat)
    cases = {
        ("mesh", str(flat)): "3-D fluids",
        ("mesh", str(tmp_path / "nothing")): "no run.h5",
        ("mesh", str(flat), "--frames", "3:1"): "--frames",
        ("mesh", str(flat), "--resolution", "0"): "cube_size",
    }
    for args, message in cases.items():
        result = runner.invoke(app, list(args))
        assert result.exit_code == 2, (args, result.output)
        assert message in result.output and "Traceback" not in result.output, result.output
    bounce = tmp_path / "bounce"
    run_scene(load_scene("bounce", ("simulation.frames=1",)), bounce)
    result = runner.invoke(app, ["mesh", str(bounce)])
    assert result.exit_code == 2 and "no fluid to mesh" in result.output, result.output


def test_surface_while_running_writes_what_motes_mesh_would_and_resumes_identically(tmp_path):
    from motes.app.runner import resume_run

    scene = load_scene("dam-break-3d", (*COARSE, 'surface.kernel="anisotropic"'))
    straight, part = tmp_path / "straight", tmp_path / "part"
    run_scene(scene, straight)
    run_scene(scene, part, frames=1)
    resume_run(part, frames=2)
    meshed = sorted((straight / "surface").glob("*.ply"))
    assert [f.name for f in meshed] == ["000000.ply", "000001.ply", "000002.ply"]
    during = [f.read_bytes() for f in meshed]
    assert [(part / "surface" / f.name).read_bytes() for f in meshed] == during
    result = runner.invoke(app, ["mesh", str(straight), "-q"])
    assert result.exit_code == 0, result.output
    assert [f.read_bytes() for f in meshed] == during  # motes mesh writes the same bytes


def test_surface_is_refused_for_a_two_dimensional_fluid():
    import pytest

    from motes.scene.load import SceneError

    with pytest.raises(SceneError, match="surface"):
        load_scene("dam-break-2d", ('surface.kernel="isotropic"',))
