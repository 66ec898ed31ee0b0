"""Write scene data back as TOML (the subset scenes use), and find keys in TOML text."""

from __future__ import annotations

import json
import re
from typing import Any

__all__ = ["dumps", "locate"]


def _scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list):
        return "[" + ", ".join(_scalar(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_scalar(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"cannot write {type(value).__name__} as TOML")


def _is_table_list(value: Any) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def _table(prefix: str, data: dict[str, Any], lines: list[str]) -> None:
    plain = {k: v for k, v in data.items()
             if v is not None and not isinstance(v, dict) and not _is_table_list(v)}
    for key, value in plain.items():
        lines.append(f"{key} = {_scalar(value)}")
    for key, value in data.items():
        name = f"{prefix}.{key}" if prefix else key
        if isinstance(value, dict):
            lines.extend(["", f"[{name}]"])
            _table(name, value, lines)
        elif _is_table_list(value):
            for item in value:
                lines.extend(["", f"[[{name}]]"])
                _table(name, item, lines)


def dumps(data: dict[str, Any]) -> str:
    """TOML text for nested dicts, lists, strings, numbers and booleans (None is left out)."""
    lines: list[str] = []
    _table("", data, lines)
    return "\n".join(lines).lstrip("\n") + "\n"


_HEADER = re.compile(r"^\s*(\[\[?)\s*([A-Za-z0-9_.\-]+)\s*\]\]?")
_KEY = re.compile(r"^\s*([A-Za-z0-9_\-]+)\s*=")


def locate(text: str, path: tuple[str | int, ...]) -> int | None:
    """1-based line of the key at ``path`` (as pydantic reports it) in TOML ``text``.

    Tracks table headers and array-of-table counters; returns the line of the deepest
    part of the path that is found (the table header when the key itself is missing).
    """
    table: tuple[str | int, ...] = ()
    counters: dict[str, int] = {}
    best: tuple[int, int] | None = None  # (matched length, line)
    for number, line in enumerate(text.splitlines(), start=1):
        header = _HEADER.match(line)
        if header:
            name = header.group(2)
            if header.group(1) == "[[":
                counters[name] = counters.get(name, -1) + 1
                table = (*name.split("."), counters[name])
            else:
                table = tuple(name.split("."))
            depth = _prefix_length(table, path)
            if depth == len(table) and (best is None or depth > best[0]):
                best = (depth, number)
            continue
        key = _KEY.match(line)
        if key:
            full = (*table, key.group(1))
            depth = _prefix_length(full, path)
            if depth == len(full) and (best is None or depth > best[0]):
                best = (depth, number)
    return None if best is None else best[1]


def _prefix_length(candidate: tuple[str | int, ...], path: tuple[str | int, ...]) -> int:
    length = 0
    for a, b in zip(candidate, path, strict=False):
        if a != b:
            break
        length += 1
    return length
