"""Run validation cases and collect what each one found."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from motes.lab.validation.case import Outcome, UnavailableError, ValidationCase

__all__ = ["CaseResult", "SuiteResult", "run_suite"]


@dataclass(frozen=True)
class CaseResult:
    """One case's verdict: ``status`` is "pass", "fail", "skip" (cannot run here) or
    "error" (it raised: counted as a failure)."""

    case: ValidationCase
    status: str
    seconds: float
    outcome: Outcome | None = None
    message: str = ""

    def to_json(self) -> dict[str, Any]:
        case, outcome = self.case, self.outcome
        data: dict[str, Any] = {"name": case.name, "title": case.title,
                                "reference": case.reference, "source": case.source,
                                "status": self.status, "seconds": round(self.seconds, 3)}
        if outcome is not None:
            data |= {"measured": outcome.measured, "expected": outcome.expected,
                     "tolerance": outcome.tolerance, "summary": outcome.summary,
                     "details": dict(outcome.rows)}
        if self.message:
            data["message"] = self.message
        return data


@dataclass(frozen=True)
class SuiteResult:
    """Every case's result, in registry order, and whether this was the quick suite."""

    results: list[CaseResult]
    quick: bool

    @property
    def failed(self) -> list[CaseResult]:
        return [r for r in self.results if r.status in ("fail", "error")]

    def counts(self) -> dict[str, int]:
        return {status: sum(r.status == status for r in self.results)
                for status in ("pass", "fail", "error", "skip")}

    def to_json(self) -> dict[str, Any]:
        return {"quick": self.quick, "counts": self.counts(),
                "cases": [r.to_json() for r in self.results]}


def run_suite(cases: Sequence[type[ValidationCase]], quick: bool,
              progress: Callable[[str, int], None] | None = None) -> SuiteResult:
    """Run ``cases`` one after another; ``progress(name, index)`` is called before each.

    A case that raises is reported as an error with its message (the suite goes on); one
    that raises :class:`UnavailableError` is skipped, saying why.
    """
    results = []
    for index, cls in enumerate(cases):
        case = cls()
        if progress is not None:
            progress(case.name, index)
        started = time.perf_counter()
        try:
            outcome = case.run(quick)
        except UnavailableError as why:
            results.append(CaseResult(case, "skip", time.perf_counter() - started,
                                      message=str(why)))
            continue
        except Exception as error:  # one broken case must not hide the rest
            results.append(CaseResult(case, "error", time.perf_counter() - started,
                                      message=f"{type(error).__name__}: {error}"))
            continue
        results.append(CaseResult(case, "pass" if outcome.passed else "fail",
                                  time.perf_counter() - started, outcome))
    return SuiteResult(results, quick)
