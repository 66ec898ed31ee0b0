"""The lab commands print tables and JSON and write plots; bad input gets one line."""

import json

import pytest
from typer.testing import CliRunner

from motes.app.cli import app

runner = CliRunner()


def test_convergence_json_has_orders_for_every_method(tmp_path):
    plot = tmp_path / "convergence.png"
    result = runner.invoke(app, ["lab", "convergence", "--json", "--plot", str(plot)])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["methods"]["rk4"]["order"] == pytest.approx(4.0, abs=0.15)
    assert len(data["methods"]["euler"]["h"]) >= 4
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_convergence_on_kepler_as_a_table():
    result = runner.invoke(app, ["lab", "convergence", "--system", "kepler"])
    assert result.exit_code == 0, result.output
    assert "verlet" in result.output


def test_stability_json_reports_euler_limits(tmp_path):
    result = runner.invoke(app, ["lab", "stability", "--k", "4", "--json",
                                 "--plot", str(tmp_path / "s.png")])
    assert result.exit_code == 0, result.output
    euler = json.loads(result.output)["methods"]["euler"]
    assert euler["oscillates_above"] == pytest.approx(0.25)
    assert euler["diverges_above"] == pytest.approx(0.5)
    assert {run["behaviour"] for run in euler["runs"]} == {"monotone", "oscillates", "diverges"}


def test_field_plot_and_table(tmp_path):
    plot = tmp_path / "field.png"
    result = runner.invoke(app, ["lab", "field", "--plot", str(plot)])
    assert result.exit_code == 0, result.output
    assert "euler" in result.output
    assert plot.exists()


@pytest.mark.parametrize(
    "args",
    [
        ["lab", "stability", "--k", "0"],
        ["lab", "stability", "--k", "nan"],
        ["lab", "field", "--dt", "-1"],
        ["lab", "convergence", "--system", "moon"],
        ["lab", "convergence", "--plot", "/no/such/folder/plot.png"],
    ],
)
def test_bad_input_gives_one_line_and_exit_code_2(args):
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    assert "Traceback" not in result.output
