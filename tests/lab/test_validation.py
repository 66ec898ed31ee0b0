"""``motes lab validation``: the quick suite passes with every case sourced; the suite
reports failures, errors and skips for what they are; the similarity solution behind the
sorptivity case agrees with an independent approximation."""

from __future__ import annotations

import json
import re

import pytest
from typer.testing import CliRunner

from motes.app.cli import app
from motes.lab import validation
from motes.lab.validation import CASES, Outcome, UnavailableError, ValidationCase
from motes.lab.validation.imbibition import parlange_sorptivity, similarity_solution
from motes.lab.validation.suite import run_suite

runner = CliRunner()


LONGEST = ("archimedes-slab", "neutral-buoyancy", "heavy-slab-rests", "soak-in-green-ampt",
           "ponded-darcy", "pond-through-slab", "hanging-chain", "capillary-rise",
           "rigid-tumbling", "rigid-incline", "terminal-velocity")
"""The quick suite's longest cases (archimedes-slab 43 s, neutral-buoyancy 28 s and
terminal-velocity 21 s of the whole suite's 143 s on 2026-12-21, in one process with its
compiles): CI runs the others; the whole quick suite is a slow test, and the full suite
makes docs/validation.md."""

CI_GROUPS = {
    "md-and-orders": ("euler-order", "midpoint-order", "rk4-order", "euler-stability",
                      "kepler-invariants", "lj-step0-32000", "lj-step0-4000",
                      "lj-step100-published", "lj-step100-lammps"),
    "fluids": ("hydrostatic", "dam-break-mps", "dam-break-martin-moyce", "vicsek-transition"),
    "porous-and-surfaces": ("sorptivity", "squeeze-release", "cloth-sag", "mesh-inertia",
                            "surface-volume"),
}
"""CI's cases in three tests, so that its two workers share them (one test of the 17 took
~150 s of one worker); cases that compile the same kernels stay together."""


def test_ci_runs_every_case_but_the_longest_and_at_least_14():
    chosen = [c for group in CI_GROUPS.values() for c in group]
    assert sorted(chosen) == sorted(c for c in CASES if c not in LONGEST)
    assert len(chosen) >= 14


def _quick_suite(tmp_path, cases):
    out = tmp_path / "report"
    chosen = [] if cases == tuple(CASES) else [f"--case={c}" for c in cases]
    result = runner.invoke(app, ["lab", "validation", "--quick", "--json", "-o", str(out),
                                 *chosen])
    data = json.loads(result.stdout[result.stdout.index("{"):])
    failed = [c for c in data["cases"] if c["status"] in ("fail", "error")]
    assert result.exit_code == 0, failed
    assert len(data["cases"]) == len(cases)
    assert all(c["source"] and c["reference"] for c in data["cases"])
    passed = [c["name"] for c in data["cases"] if c["status"] == "pass"]
    assert sorted(passed) == sorted(cases), data["counts"]
    page = (out / "validation.md").read_text()
    for case in data["cases"]:
        assert f"| {case['name']} |" in page
    figures = sorted(p.stem for p in (out / "validation").glob("*.png"))
    assert figures == sorted(cases)  # one plot a case
    assert all(f"validation/{name}.png" in page for name in figures)


@pytest.mark.slow
@pytest.mark.ci
@pytest.mark.parametrize("cases", CI_GROUPS.values(), ids=CI_GROUPS.keys())
def test_cis_quick_cases_pass_and_write_their_report(tmp_path, cases):
    _quick_suite(tmp_path, cases)


@pytest.mark.slow
def test_the_whole_quick_suite_passes_and_writes_its_report(tmp_path):
    _quick_suite(tmp_path, tuple(CASES))


def test_every_case_names_its_reference_and_source():
    for name, case in CASES.items():
        assert re.fullmatch(r"[a-z0-9]+(-[a-z0-9]+)*", name) and case.name == name
        assert case.title and case.reference and case.source, name


class _Passes(ValidationCase):
    name, title, reference, source = "passes", "t", "r", "s"

    def run(self, quick: bool) -> Outcome:
        return Outcome(measured=1.0, expected=1.0, tolerance="±0", passed=True)


class _Fails(_Passes):
    name = "fails"

    def run(self, quick: bool) -> Outcome:
        return Outcome(measured=2.0, expected=1.0, tolerance="±0", passed=False)


class _Raises(_Passes):
    name = "raises"

    def run(self, quick: bool) -> Outcome:
        raise ZeroDivisionError("broken case")


class _Missing(_Passes):
    name = "missing"

    def run(self, quick: bool) -> Outcome:
        raise UnavailableError("no lmp here")


def test_the_suite_tells_failures_errors_and_skips_apart():
    suite = run_suite([_Passes, _Fails, _Raises, _Missing], quick=True)
    assert [r.status for r in suite.results] == ["pass", "fail", "error", "skip"]
    assert suite.counts() == {"pass": 1, "fail": 1, "error": 1, "skip": 1}
    assert [r.case.name for r in suite.failed] == ["fails", "raises"]
    assert "ZeroDivisionError: broken case" in suite.results[2].message


def test_a_failing_case_exits_with_1_and_a_skipped_one_does_not(monkeypatch):
    monkeypatch.setattr(validation, "CASES", {"fails": _Fails, "missing": _Missing,
                                              "passes": _Passes})
    assert runner.invoke(app, ["lab", "validation", "--case", "fails"]).exit_code == 1
    result = runner.invoke(app, ["lab", "validation", "--case", "missing", "--case", "passes"])
    assert result.exit_code == 0, result.output
    assert "skipped: no lmp here" in result.output


def test_an_unknown_case_is_one_line_and_exit_2():
    result = runner.invoke(app, ["lab", "validation", "--case", "nope"])
    assert result.exit_code == 2
    assert "unknown --case nope" in result.output and "Traceback" not in result.output


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_similarity_sorptivity_agrees_with_parlanges_approximation(n):
    # Parlange (1975) is good to a few per cent for these diffusivities; the shooting solve
    # must also put f(0) = 1 and keep f falling to the front.
    solution = similarity_solution(n)
    assert solution.integral == pytest.approx(parlange_sorptivity(n), rel=0.03)
    assert solution.f[0] == pytest.approx(1.0, abs=1e-8)
    assert all(a >= b for a, b in zip(solution.f, solution.f[1:], strict=False))
