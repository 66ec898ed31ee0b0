"""The world of models: two models that could not share a run before, run side by side,
each exactly as alone; a world's state round-trips; bad worlds are refused."""

from __future__ import annotations

import numpy as np
import pytest

from motes.particles import ParticleModel
from motes.scene import load_scene
from motes.scene.build import build_scene
from motes.world import Coupling, World

FOUNTAIN = ("simulation.frames=4", "simulation.fps=50", "simulation.method=rk4",
            "emitters[0].rate=2000")
POOL = ("simulation.frames=4", "simulation.fps=50", "fluid.spacing=0.0146")


def _model(scene: str, overrides: tuple[str, ...]) -> ParticleModel:
    model = build_scene(load_scene(scene, overrides).scene).world.primary
    assert isinstance(model, ParticleModel)
    return model


def _alone(scene: str, overrides: tuple[str, ...], frames: int) -> ParticleModel:
    built = build_scene(load_scene(scene, overrides).scene)
    built.world.run(frames=frames)
    model = built.world.primary
    assert isinstance(model, ParticleModel)
    return model


def test_a_fountain_and_an_sph_fluid_in_one_world_each_run_exactly_as_alone():
    fountain, fluid = _model("fountain", FOUNTAIN), _model("dam-break-2d", POOL)
    assert fountain.stepper.name == "rk4" and fluid.stepper.name == "sph"
    world = World([fluid, fountain], fps=50.0)
    world.run(frames=4)
    assert world.steps == fluid.steps
    # Their own integrators and their own steps: the SPH CFL step is much shorter.
    assert fluid.steps > 2 * fountain.steps > 0
    for together, alone in ((fountain, _alone("fountain", FOUNTAIN, 4)),
                            (fluid, _alone("dam-break-2d", POOL, 4))):
        assert together.steps == alone.steps
        a, b = together.frame_arrays(), alone.frame_arrays()
        assert a.keys() == b.keys()
        for name in a:
            assert np.array_equal(a[name], b[name]), (together.name, name)


def test_a_two_model_world_resumes_from_its_state_bit_for_bit():
    def world() -> World:
        return World([_model("dam-break-2d", POOL), _model("fountain", FOUNTAIN)], fps=50.0)

    straight = world()
    straight.run(frames=4)
    first = world()
    first.run(frames=2)
    resumed = world()
    resumed.load_state_dict(first.state_dict())
    resumed.run(frames=2)
    assert resumed.t == straight.t and resumed.frame == straight.frame == 4
    for name, model in straight.models.items():
        a, b = model.frame_arrays(), resumed.model(name).frame_arrays()
        for key in a:
            assert np.array_equal(a[key], b[key]), (name, key)


def test_a_coupling_that_does_nothing_steps_the_models_in_lockstep():
    """With a coupling the world takes the smallest stable step of its models for all."""
    fountain, fluid = _model("fountain", FOUNTAIN), _model("dam-break-2d", POOL)
    world = World([fluid, fountain], [Coupling()], fps=50.0)
    world.run(frames=2)
    assert fountain.steps == fluid.steps == world.coupled_steps > 0
    assert np.all(np.isfinite(fountain.particles.position))


@pytest.mark.parametrize(("models", "message"), [
    ((), "at least one model"),
    (("fountain", "fountain"), "model names must be unique"),
])
def test_bad_worlds_are_refused(models, message):
    with pytest.raises(ValueError, match=message):
        World([_model(name, FOUNTAIN) for name in models])


def test_an_unknown_model_is_named_with_the_ones_there_are():
    world = World([_model("fountain", FOUNTAIN)])
    with pytest.raises(KeyError, match="no model 'fluid'; the world has"):
        world.model("fluid")


def test_a_checkpoint_of_other_models_is_refused():
    state = World([_model("fountain", FOUNTAIN)]).state_dict()
    with pytest.raises(ValueError, match="the checkpoint holds models"):
        World([_model("dam-break-2d", POOL)]).load_state_dict(state)
