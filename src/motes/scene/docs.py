"""Generate ``docs/scenes.md`` from the scene JSON Schema: ``python -m motes.scene.docs``."""

from __future__ import annotations

import json
import sys
from typing import Any

from motes.scene.kinds import SCENE_KINDS

__all__ = ["scene_reference"]


def _type(spec: dict[str, Any], defs: dict[str, Any]) -> str:
    if "$ref" in spec:
        return f"table `{spec['$ref'].split('/')[-1]}`"
    if "const" in spec:
        return f"`{json.dumps(spec['const'])}`"
    if "enum" in spec:
        return " \\| ".join(f"`{json.dumps(v)}`" for v in spec["enum"])
    if "anyOf" in spec:
        return " or ".join(_type(s, defs) for s in spec["anyOf"] if s.get("type") != "null")
    if "oneOf" in spec:
        return " or ".join(_type(s, defs) for s in spec["oneOf"])
    kind = spec.get("type", "any")
    if kind == "array":
        inner = _type(spec.get("items", {}), defs)
        size = ""
        if "minItems" in spec or "maxItems" in spec:
            size = f" ({spec.get('minItems', 0)}–{spec.get('maxItems', '∞')} items)"
        return f"array of {inner}{size}"
    limits = [f"{op} {spec[key]}" for key, op in (("exclusiveMinimum", ">"), ("minimum", "≥"),
                                                   ("exclusiveMaximum", "<"), ("maximum", "≤"))
              if key in spec]
    return kind + (f" ({', '.join(limits)})" if limits else "")


def _table(name: str, spec: dict[str, Any], defs: dict[str, Any], lines: list[str]) -> None:
    lines += [f"### `{name}`", ""]
    if spec.get("description"):
        lines += [spec["description"].strip().splitlines()[0], ""]
    lines += ["| key | type | default | description |", "|---|---|---|---|"]
    required = set(spec.get("required", []))
    for key, field in spec.get("properties", {}).items():
        default = "required" if key in required else (
            f"`{json.dumps(field['default'])}`" if "default" in field else "")
        description = field.get("description", "").replace("|", "\\|")
        lines.append(f"| `{key}` | {_type(field, defs)} | {default} | {description} |")
    lines.append("")


def scene_reference() -> str:
    """Markdown reference of every scene model's keys."""
    lines = ["# Scene files", "",
             "Generated from the JSON Schema by `python -m motes.scene.docs`; "
             "`motes schema` prints the schema itself.", "",
             "A scene is a TOML file. Unknown keys are errors; numbers must be finite. "
             "Arrays of tables (`[[particles]]`, `[[forces]]`, `[[colliders]]`) pick their "
             "variant with `kind` or `type`. Any value can be overridden from the command "
             "line with `--set key.path=value` (list items by index: `colliders.0.friction`).",
             ""]
    for model_name, model in SCENE_KINDS.items():
        schema = model.model_json_schema()
        defs = schema.get("$defs", {})
        lines += [f"## `model = \"{model_name}\"`", ""]
        _table("top level", schema, defs, lines)
        for name in sorted(defs):
            _table(name, defs[name], defs, lines)
    return "\n".join(lines)


if __name__ == "__main__":
    sys.stdout.write(scene_reference())
