"""Scenes made in Python (motes.scene.scene): checked as scene files are, with one-line
errors naming the key, and written back as TOML that loads into the same scene."""

from __future__ import annotations

import pytest

from motes.scene import SceneError, load_scene, scene

DROP = {"name": "drop", "dim": 3,
        "simulation": {"method": "rk4", "dt": 1e-3, "fps": 30, "frames": 3},
        "particles": [{"kind": "box", "count": 50, "lower": [0, 0, 1], "upper": [1, 1, 2]}],
        "forces": [{"type": "gravity", "acceleration": [0.0, 0.0, -9.81]}]}


def test_a_scene_from_keywords_is_the_scene_its_toml_loads(tmp_path):
    made = scene("particles", **DROP)
    path = tmp_path / "drop.toml"
    text = made.to_toml(path)
    assert path.read_text() == text
    assert load_scene(path).scene == made.scene
    assert made.scene.particles[0].count == 50


def test_a_bad_value_names_its_key_in_one_line():
    bad = {**DROP, "particles": [{**DROP["particles"][0], "count": -5}]}
    with pytest.raises(SceneError, match=r"^scene\(\): particles\[0\]\.count \(box\): .*"
                                         r"greater than or equal to 1 \(got -5\)$") as error:
        scene("particles", **bad)
    assert "\n" not in str(error.value)


def test_an_unknown_key_and_an_unknown_model_are_refused():
    with pytest.raises(SceneError, match=r"scene\(\): particles\[0\]\.colour \(box\): unknown key"):
        scene("particles", **{**DROP, "particles": [{**DROP["particles"][0], "colour": 1}]})
    with pytest.raises(SceneError, match=r"scene\(\): model: unknown model 'gas'"):
        scene("gas", name="x")
    with pytest.raises(SceneError, match=r"scene\(\): cannot write object as TOML"):
        scene("particles", **{**DROP, "name": object()})
