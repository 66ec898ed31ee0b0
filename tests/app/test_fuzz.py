"""Fuzzing what users hand motes (issue 22): scene values and mesh files.

* Any value (extreme, non-finite, wrong type) put at any key of a built-in scene either
  loads and builds, or is refused with a :class:`SceneError` or a ``ValueError`` (one
  line, what the command line shows) — never another exception, and in bounded time.
* Any bytes as an OBJ or PLY file either read as a mesh or are refused with a
  ``ValueError`` naming the file — never another exception, and in bounded time.

The examples are derandomized (CI sees the same 300 each run); it found a list as the
scene's ``model`` (a TypeError), spacing 5e-324 (an OverflowError in the count) and
faces without area (an error that named no file).
"""

from __future__ import annotations

import tomllib
from datetime import timedelta
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motes.geometry.mesh import load_mesh
from motes.scene.build import build_scene
from motes.scene.load import SceneError, load_scene

SCENES = ("bounce", "jelly", "fire", "dam-break-2d", "flock", "lj-melt", "sponge-drop")


def _keys(data: object, prefix: str = "") -> list[str]:
    """Every scalar key path of a resolved scene (``a.b.0.c``)."""
    if isinstance(data, dict):
        return [key for name, value in data.items()
                for key in _keys(value, f"{prefix}{name}.")]
    if isinstance(data, list) and data and isinstance(data[0], dict):
        return [key for k, value in enumerate(data) for key in _keys(value, f"{prefix}{k}.")]
    return [prefix.rstrip(".")]


KEYS = {name: _keys(tomllib.loads(load_scene(name).resolved_toml())) for name in SCENES}

VALUES = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "0", "-1", "1e308", "-1e308", "5e-324", "1e-300",
                     "1e15", "2147483648", "9223372036854775807", '""', '"../.."', "true",
                     "[]", "[1e308, 1e308, 1e308]", "[nan, 0.0]", "{}"]),
    st.integers(min_value=-10**12, max_value=10**12).map(str),
    st.floats(allow_nan=False, allow_infinity=False, width=64).map(repr),
)


@settings(max_examples=300, deadline=timedelta(seconds=20), derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(scene=st.sampled_from(SCENES), data=st.data(), value=VALUES)
def test_any_value_at_any_key_loads_or_is_refused_cleanly(scene, data, value):
    key = data.draw(st.sampled_from(KEYS[scene]))
    try:
        loaded = load_scene(scene, (f"{key}={value}",))
        build_scene(loaded.scene)
    except (SceneError, ValueError):
        pass  # what the command line turns into one line and exit code 2


BYTES = st.one_of(
    st.binary(max_size=2000),
    st.lists(st.sampled_from([b"v 0 0 0", b"v 1 0 0", b"v 0 1 0", b"v nan 0 0",
                              b"v 1e309 0 0", b"f 1 2 3", b"f 1 2 99", b"f -1 -2 -3",
                              b"f 0 0 0", b"f 1/1/1 2//2 3", b"# comment", b"vt 0 0", b""]),
             max_size=40).map(b"\n".join),
    st.builds(lambda n, body: b"ply\nformat ascii 1.0\nelement vertex " + str(n).encode()
              + b"\nproperty float x\nproperty float y\nproperty float z\n"
              + b"element face 1\nproperty list uchar int vertex_indices\nend_header\n"
              + body, st.integers(min_value=-5, max_value=10**12), st.binary(max_size=300)),
)


@settings(max_examples=300, deadline=timedelta(seconds=5), derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(content=BYTES, suffix=st.sampled_from([".obj", ".ply"]))
def test_any_bytes_as_a_mesh_read_or_are_refused_naming_the_file(content, suffix,
                                                                  tmp_path: Path):
    path = tmp_path / f"mesh{suffix}"
    path.write_bytes(content)
    try:
        load_mesh(path)
    except ValueError as error:
        assert str(path) in str(error)


@pytest.mark.parametrize("scene", SCENES)
def test_every_fuzzed_scene_has_keys(scene):
    assert len(KEYS[scene]) > 10
