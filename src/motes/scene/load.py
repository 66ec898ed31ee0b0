"""Load scenes: built-in names or files, ``--set`` overrides, one-line errors."""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from motes.scene.common import ItemError, SceneBase
from motes.scene.kinds import SCENE_KINDS
from motes.scene.toml_text import dumps, locate

__all__ = ["LoadedScene", "SceneError", "apply_override", "builtin_scenes", "load_scene",
           "parse_scene", "scene"]


class SceneError(ValueError):
    """A scene cannot be loaded; the message is one line naming the file, line and key."""


@dataclass(frozen=True)
class LoadedScene:
    """A validated scene and where it came from."""

    scene: SceneBase
    origin: str

    def to_toml(self, path: str | Path | None = None) -> str:
        """The scene as TOML with every default filled in (:meth:`resolved_toml`), also
        written to ``path`` if given; it loads back into the same scene."""
        text = self.resolved_toml()
        if path is not None:
            Path(path).write_text(text, encoding="utf-8")
        return text

    def resolved_toml(self) -> str:
        """The scene with every default filled in, as TOML."""
        return dumps(self.scene.model_dump(mode="json"))


def builtin_scenes() -> dict[str, str]:
    """Built-in scene names and their one-line descriptions."""
    folder = resources.files("motes.scene") / "builtin"
    scenes = {}
    for entry in sorted(folder.iterdir(), key=lambda e: e.name):
        if entry.name.endswith(".toml"):
            data = tomllib.loads(entry.read_text(encoding="utf-8"))
            scenes[entry.name.removesuffix(".toml")] = str(data.get("description", ""))
    return scenes


def _read_source(source: str | Path) -> tuple[str, str]:
    """Text and display name of a scene file or built-in name."""
    path = Path(source)
    builtin = resources.files("motes.scene") / "builtin" / f"{source}.toml"
    # A bare built-in name wins over a folder of the same name (an output folder, say).
    shadowed = path.is_dir() and "/" not in str(source) and builtin.is_file()
    if not shadowed and (path.suffix == ".toml" or path.exists() or "/" in str(source)):
        if not path.exists():
            raise SceneError(f"{path}: no such scene file")
        if path.is_dir():
            raise SceneError(f"{path}: is a folder, not a scene file")
        try:
            return path.read_text(encoding="utf-8"), str(path)
        except (OSError, UnicodeDecodeError) as error:
            raise SceneError(f"{path}: cannot read: {error}") from None
    name = str(source)
    entry = resources.files("motes.scene") / "builtin" / f"{name}.toml"
    if not entry.is_file():
        known = ", ".join(builtin_scenes())
        raise SceneError(f"{name}: no such scene file or built-in scene (built-ins: {known})")
    return entry.read_text(encoding="utf-8"), f"{name} (built-in)"


def _parse_path(path: str) -> list[str | int]:
    parts: list[str | int] = []
    for piece in path.replace("[", ".").replace("]", "").split("."):
        if piece == "":
            raise SceneError(f"--set {path}: empty part in the key path")
        parts.append(int(piece) if piece.isdigit() else piece)
    return parts


def _parse_value(text: str) -> Any:
    try:
        return tomllib.loads(f"value = {text}")["value"]
    except tomllib.TOMLDecodeError:
        return text  # a bare word is a string: --set simulation.method=rk45


def apply_override(data: dict[str, Any], assignment: str) -> None:
    """Apply ``key.path=value`` to raw scene data (``value`` is read as TOML)."""
    key, sep, text = assignment.partition("=")
    if not sep or not key.strip():
        raise SceneError(f"--set {assignment!r}: expected key.path=value")
    parts = _parse_path(key.strip())
    target: Any = data
    for depth, part in enumerate(parts[:-1]):
        where = ".".join(str(p) for p in parts[: depth + 1])
        if isinstance(part, int):
            if not isinstance(target, list) or part >= len(target):
                raise SceneError(f"--set {key}: {where} does not exist")
            target = target[part]
        else:
            if not isinstance(target, dict):
                raise SceneError(f"--set {key}: {where} is not a table")
            target = target.setdefault(part, {})
    last = parts[-1]
    value = _parse_value(text.strip())
    if isinstance(last, int):
        if not isinstance(target, list) or last >= len(target):
            raise SceneError(f"--set {key}: index {last} does not exist")
        target[last] = value
    elif isinstance(target, dict):
        target[last] = value
    else:
        raise SceneError(f"--set {key}: parent is not a table")


def _describe(error: dict[str, Any]) -> str:
    message = str(error["msg"]).removeprefix("Value error, ")
    if error["type"] == "extra_forbidden":
        return "unknown key"
    if error["type"] == "union_tag_invalid":
        expected = error.get("ctx", {}).get("expected_tags", "")
        return f"unknown type {error.get('input')!r}; allowed: {expected}"
    if error["type"] == "literal_error":
        return f"{message} (got {error.get('input')!r})"
    if "input" in error and not isinstance(error["input"], dict | list):
        return f"{message} (got {error['input']!r})"
    return message


def _allowed_keys(model: type[SceneBase], path: tuple[str | int, ...]) -> list[str]:
    """Keys allowed in the table containing ``path`` (best effort, for unknown-key errors)."""
    current: Any = model
    for part in path[:-1]:
        if isinstance(part, int):
            continue
        fields = getattr(current, "model_fields", {})
        if part not in fields:
            return []
        annotation = fields[part].annotation
        current = getattr(annotation, "__args__", (annotation,))[0] if not hasattr(
            annotation, "model_fields") else annotation
        if not hasattr(current, "model_fields"):
            return []
    return sorted(getattr(current, "model_fields", {}))


def _item_at(data: Any, loc: tuple[str | int, ...]) -> Any:
    """The raw TOML value at ``loc``, or None."""
    for part in loc:
        if isinstance(data, dict) and isinstance(part, str):
            data = data.get(part)
        elif isinstance(data, list) and isinstance(part, int) and 0 <= part < len(data):
            data = data[part]
        else:
            return None
    return data


def _tag_of(data: Any, loc: tuple[str | int, ...]) -> str | None:
    """The tag (``kind`` or ``type``) of the list item at ``loc``, if it has one."""
    item = _item_at(data, loc)
    if isinstance(item, dict):
        tag = item.get("kind", item.get("type"))
        return tag if isinstance(tag, str) else None
    return None


def _key_path(data: dict[str, Any], loc: tuple[str | int, ...]
              ) -> tuple[tuple[str | int, ...], str]:
    """The TOML key path of an error location and its text.

    Pydantic puts the variant of a tagged union after the list index ((particles, 0, box,
    count)); it is not a key of the file, so it leaves the path (which stays what
    ``--set`` takes) and is named after it: ``particles[0].count (box)``.
    """
    kept: list[str | int] = []
    tags: list[str] = []
    for index, part in enumerate(loc):
        if index and isinstance(loc[index - 1], int) and isinstance(part, str) \
                and part == _tag_of(data, tuple(kept)):
            tags.append(part)
            continue
        kept.append(part)
    path = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in kept).lstrip(".")
    if not tags:  # a check of the whole item: name the tag of the innermost list item
        for end in range(len(kept), 0, -1):
            if isinstance(kept[end - 1], int):
                tag = _tag_of(data, tuple(kept[:end]))
                tags = [tag] if tag else []
                break
    return tuple(kept), path + (f" ({tags[-1]})" if tags and path else "")


_KEY_AT_START = re.compile(r"^([A-Za-z_]\w*)((?:\[\d+\]|\.[A-Za-z_]\w*)*)(:?\s+)(.*)$", re.S)


def _named_key(data: dict[str, Any], message: str
               ) -> tuple[tuple[str | int, ...], str] | None:
    """A scene-level check's message that starts with the key it is about (``blocks[0]
    reaches outside the container``, ``inflows[1].width must …``): that key's location,
    if the scene has it, and the rest of the message — so the error names its line."""
    match = _KEY_AT_START.match(message)
    if match is None or match.group(1) not in data:
        return None
    loc: list[str | int] = [match.group(1)]
    for part in re.findall(r"\[(\d+)\]|\.([A-Za-z_]\w*)", match.group(2)):
        loc.append(int(part[0]) if part[0] else part[1])
    item: Any = data
    for part in loc:  # only keys the file (or its defaults) really has
        try:
            item = item[part]
        except (KeyError, IndexError, TypeError):
            return None
    return tuple(loc), match.group(4)


_FILE_KEYS = (("meshes", "path"), ("porous", "mesh"), ("blocks", "mesh"), ("bodies", "mesh"))
"""List tables whose entries name files (meshes), resolved against the scene's folder."""


def _resolve_files(data: dict[str, Any], base: Path) -> None:
    """Make relative mesh paths absolute from ``base`` (the scene file's folder)."""
    for table, key in _FILE_KEYS:
        entries = data.get(table)
        if not isinstance(entries, list):
            continue
        for entry in entries:
            value = entry.get(key) if isinstance(entry, dict) else None
            if isinstance(value, str) and value and not Path(value).is_absolute():
                entry[key] = str(base / value)


def parse_scene(text: str, origin: str, overrides: tuple[str, ...] = (),
                base: Path | None = None) -> LoadedScene:
    """Validate scene TOML text (with overrides applied) into its scene model.

    ``base`` is the folder relative mesh paths start from (the scene file's; the
    built-in scenes' for a built-in); the resolved scene holds absolute paths, so a run
    resumes from anywhere.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise SceneError(f"{origin}: malformed TOML: {error}") from None
    for assignment in overrides:
        apply_override(data, assignment)
    if base is not None:
        _resolve_files(data, base)
    return _validated(data, text, origin)


def scene(model: str = "particles", **keys: Any) -> LoadedScene:
    """A scene from keyword arguments, checked as a scene file is (one-line errors that
    name the key), e.g. ``scene("particles", name="drop", particles=[{"kind": "box", …}],
    forces=[{"type": "gravity", "acceleration": [0, 0, -9.81]}])``; its
    :meth:`LoadedScene.to_toml` is the same scene as a file. Relative mesh paths start
    from the current folder."""
    try:
        data = tomllib.loads(dumps({"model": model, **keys}))  # plain TOML values only
    except (TypeError, tomllib.TOMLDecodeError) as error:
        raise SceneError(f"scene(): {error}") from None
    _resolve_files(data, Path.cwd())
    return _validated(data, "", "scene()")


def _validated(data: dict[str, Any], text: str, origin: str) -> LoadedScene:
    """The scene model of ``data``; errors name ``origin``, and the line in ``text`` where
    the text has the key."""
    model_name = data.get("model", "particles")
    if not isinstance(model_name, str) or model_name not in SCENE_KINDS:
        line = locate(text, ("model",))
        where = f"{origin}:{line}" if line else origin
        raise SceneError(f"{where}: model: unknown model {model_name!r}; allowed: "
                         f"{', '.join(SCENE_KINDS)}")
    model = SCENE_KINDS[model_name]
    try:
        scene = model.model_validate(data)
    except ValidationError as error:
        first = error.errors()[0]
        raw_loc = tuple(first["loc"])
        cause = first.get("ctx", {}).get("error")
        named = None
        if isinstance(cause, ItemError):  # a scene-level check that names its item
            raw_loc = raw_loc + cause.loc
        elif isinstance(cause, ValueError) and not raw_loc:
            named = _named_key(data, str(cause))  # "blocks[0] reaches outside …"
        loc, path = _key_path(data, raw_loc if named is None else named[0])
        line = locate(text, loc)
        where = f"{origin}:{line}" if line else origin
        detail = (str(cause) if isinstance(cause, ItemError) else named[1]
                  if named is not None else _describe(dict(first)))
        if first["type"] == "extra_forbidden":
            allowed = _allowed_keys(model, loc)
            if allowed:
                detail += f"; allowed: {', '.join(allowed)}"
        more = error.error_count() - 1
        suffix = f" (and {more} more problem{'s' if more > 1 else ''})" if more else ""
        raise SceneError(f"{where}: {path or 'scene'}: {detail}{suffix}") from None
    _check_meshes(data, text, origin)
    return LoadedScene(scene=scene, origin=origin)


def _named_files(data: dict[str, Any]) -> list[tuple[str, int, str, str]]:
    """(table, index, key, path) of every file a scene's data names."""
    found = []
    for table, key in (*_FILE_KEYS, ("emitters", "mesh")):
        entries = data.get(table)
        for index, entry in enumerate(entries if isinstance(entries, list) else []):
            value = entry.get(key) if isinstance(entry, dict) else None
            if isinstance(value, str):
                found.append((table, index, key, value))
    return found


def input_files(text: str) -> list[str]:
    """The files a resolved scene reads (its meshes), as it names them."""
    return sorted({path for *_, path in _named_files(tomllib.loads(text))})


def _check_meshes(data: dict[str, Any], text: str, origin: str) -> None:
    """Read every mesh file a scene names, so that ``motes validate`` finds a missing,
    truncated or malformed one (with the key naming it) before any run does."""
    from motes.geometry.mesh import load_mesh

    for table, index, key, value in _named_files(data):
        try:
            load_mesh(value)
        except (ValueError, OSError, IndexError) as error:
            line = locate(text, (table, index, key))
            where = f"{origin}:{line}" if line else origin
            raise SceneError(f"{where}: {table}[{index}].{key}: "
                             f"{str(error).strip(chr(39))}") from None


def load_scene(source: str | Path, overrides: tuple[str, ...] = (),
               seed: int | None = None) -> LoadedScene:
    """Load a scene file or built-in scene by name, apply ``--set`` overrides and a seed."""
    text, origin = _read_source(source)
    extra = (*overrides, f"seed={seed}") if seed is not None else overrides
    if origin.endswith(" (built-in)"):
        base = Path(str(resources.files("motes.scene") / "builtin"))
    else:
        base = Path(origin).resolve().parent
    return parse_scene(text, origin, tuple(extra), base)
