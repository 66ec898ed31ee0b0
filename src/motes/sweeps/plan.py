"""What a sweep runs: parameter axes, their product (or zip) and seeds, as named run specs."""

from __future__ import annotations

import hashlib
import itertools
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from motes.scene.load import apply_override

__all__ = ["RunSpec", "parse_axis", "plan_runs"]

Value = int | float | bool | str


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep.

    Attributes
    ----------
    index : int
        Position in the sweep (rows of sweep.csv are in this order).
    run_id : str
        Folder name under the sweep's OUT: index, parameters and seed, readable and stable.
    values : dict
        Parameter key path → value.
    seed : int
    """

    index: int
    run_id: str
    values: dict[str, Value]
    seed: int

    @property
    def overrides(self) -> tuple[str, ...]:
        """The run as ``--set`` assignments."""
        return (*(f"{key}={_literal(value)}" for key, value in self.values.items()),
                f"seed={self.seed}")


def _literal(value: Value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(value)


def _parse_value(text: str) -> Value:
    """A number, boolean or (quoted or bare) string, as ``--set`` reads it."""
    data: dict[str, Any] = {}
    apply_override(data, f"value={text}")
    value = data["value"]
    if not isinstance(value, int | float | bool | str):
        raise ValueError(f"sweep values must be numbers, booleans or strings, got {text!r}")
    return value


def parse_axis(text: str) -> tuple[str, list[Value]]:
    """``key.path=v1,v2,v3`` or ``key.path=start:stop:count`` (inclusive, evenly spaced).

    Raises
    ------
    ValueError
        With a one-line message naming the malformed part.
    """
    key, sep, spec = text.partition("=")
    key = key.strip()
    if not sep or not key or not spec.strip():
        raise ValueError(f"--param {text!r}: expected KEY=v1,v2,... or KEY=start:stop:count")
    if spec.count(":") == 2 and "," not in spec:
        start_text, stop_text, count_text = spec.split(":")
        try:
            start, stop, count = float(start_text), float(stop_text), int(count_text)
        except ValueError:
            raise ValueError(f"--param {text!r}: start:stop:count needs two numbers and an "
                             "integer count") from None
        if not 1 <= count <= MAX_RUNS:
            raise ValueError(f"--param {text!r}: count must be between 1 and {MAX_RUNS:,}")
        return key, [float(v) for v in np.linspace(start, stop, count)]
    values = [_parse_value(part.strip()) for part in spec.split(",") if part.strip()]
    if not values:
        raise ValueError(f"--param {text!r}: no values")
    return key, values


def _slug(values: dict[str, Value], seed: int) -> str:
    parts = [f"{key}-{value:.6g}" if isinstance(value, float) else f"{key}-{value}"
             for key, value in values.items()]
    text = "_".join([*parts, f"seed-{seed}"])
    text = re.sub(r"[^A-Za-z0-9.\-_]+", "", text)
    if len(text) > 100:
        digest = hashlib.sha1(text.encode()).hexdigest()[:10]
        text = f"{text[:88]}_{digest}"
    return text


MAX_RUNS = 100_000
"""Most runs a sweep may plan: its plan (and its folder of run folders) is built before any
run starts, and a typo such as ``0:1:10000`` twice asked for 10⁸ (8 GB in 30 s)."""


def plan_runs(axes: list[tuple[str, list[Value]]], *, zipped: bool = False, seeds: int = 1,
              base_seed: int = 0) -> list[RunSpec]:
    """Every run of a sweep: the product of the axes (or their zip) times ``seeds`` seeds.

    Seeds are ``base_seed, base_seed + 1, …``; the seed varies fastest. More than
    :data:`MAX_RUNS` runs are refused before any is planned.
    """
    if seeds < 1:
        raise ValueError(f"--seeds must be ≥ 1, got {seeds}")
    lengths = [len(values) for _, values in axes]
    count = (min(lengths, default=1) if zipped else math.prod(lengths)) * seeds
    if count > MAX_RUNS:
        raise ValueError(f"the sweep has {count:,} runs, more than {MAX_RUNS:,}; sweep fewer "
                         "values or seeds")
    keys = [key for key, _ in axes]
    if len(set(keys)) != len(keys):
        raise ValueError("a parameter is swept twice: " + ", ".join(
            sorted({k for k in keys if keys.count(k) > 1})))
    lists = [values for _, values in axes]
    if zipped:
        if len({len(values) for values in lists}) > 1:
            raise ValueError("--zip needs every --param to have the same number of values, "
                             f"got {', '.join(str(len(v)) for v in lists)}")
        combos = list(zip(*lists, strict=True)) if lists else [()]
    else:
        combos = list(itertools.product(*lists))
    runs: list[RunSpec] = []
    for combo in combos:
        values = dict(zip(keys, combo, strict=True))
        for offset in range(seeds):
            seed = base_seed + offset
            index = len(runs)
            runs.append(RunSpec(index=index, run_id=f"r{index:04d}_{_slug(values, seed)}",
                                values=values, seed=seed))
    return runs
