"""Scene files: round trip, every built-in validates and runs, overrides, the schema."""

import json
import re

import numpy as np
import pytest

from motes.coupling import Soaking, SolidBoundary, Squeezing, WetCloth, Wetting
from motes.rigid import RigidBodies
from motes.scene import builtin_scenes, load_scene, parse_scene
from motes.scene.build import build_scene
from motes.scene.load import SceneError
from motes.scene.particles.groups import lattice_pairs

BUILTINS = sorted(builtin_scenes())


@pytest.mark.parametrize("name", BUILTINS)
def test_shown_scene_loads_back_to_the_same_scene(name):
    loaded = load_scene(name)
    again = parse_scene(loaded.resolved_toml(), "shown")
    assert again.scene == loaded.scene
    assert again.resolved_toml() == loaded.resolved_toml()


SHORT = {"particles": ("simulation.frames=3",),
         "md": ("steps=6", "thermo_every=2", "lattice.cells=4"),
         "vicsek": ("steps=6", "output_every=2"), "flock": ("simulation.frames=3",),
         "fluid": ("simulation.frames=3", "simulation.fps=1000")}
"""Overrides that make each model's built-in scenes run three frames quickly."""


ENERGY = {"bounce": "dissipated", "jelly": "dissipated", "droplets": "conserved",
          "lj-melt": "conserved", "fire": "emitting", "fountain": "emitting",
          "fireworks": "emitting", "genesis": "emitting", "vicsek": "self-driven",
          "flock": "self-driven", "cloth": "dissipated", "rope": "conserved",
          "bead-on-wire": "conserved", "dreams": "emitting",
          "dam-break-2d": "dissipated", "dam-break-3d": "dissipated",
          "double-dam-break": "dissipated", "sponge": "fed",
          "wicking": "dissipated", "faucet": "fed",
          "soak": "dissipated", "dunk": "driven", "ring-drop": "cohesive",
          "tow": "driven", "float-2d": "coupled", "floating-objects": "coupled",
          "sponge-drop": "soaking", "towel": "wet-cloth", "squeeze": "squeezed"}
"""What each built-in scene does with its total energy (a new scene must say)."""


@pytest.mark.parametrize("name", BUILTINS)
def test_every_builtin_runs_three_frames_and_stays_physical(name):
    model = load_scene(name).scene.model
    built = build_scene(load_scene(name, SHORT[model]).scene)
    system = built.world.primary.system
    energy = system.kinetic_energy() + system.potential_energy()
    wetting = [c for c in built.world.couplings if isinstance(c, Wetting)]
    water = wetting[0].water()["total_water"] if wetting else None
    fluid_at_start = system.particles.mass.sum()
    start_total = sum(m.kinetic_energy() + m.potential_energy()
                      for m in built.world.models.values())
    built.world.run(frames=built.frames)
    assert built.world.frame == 3
    position = system.particles.position
    lower, upper = built.bounds[0, : position.shape[1]], built.bounds[1, : position.shape[1]]
    # Inside the container (or, for periodic boxes, wrapped into it).
    assert np.all(position >= lower - 1e-12)
    assert np.all(position <= upper + 1e-12)
    if model == "fluid":
        # That holds by construction: a fluid tank has a restitution-0 box behind its
        # boundary samples (its only collider). The samples must hold the water on their
        # own, so the net never fires.
        assert len(system.colliders) <= 1
        assert system.collider_contacts() == [0] * len(system.colliders), name
    final = system.kinetic_energy() + system.potential_energy()
    if ENERGY[name] == "emitting":
        # Emitters add particles (and energy): check births happened and lives are honoured.
        particles = system.particles
        assert particles.n > 0
        assert np.all(particles.field("age") <= particles.field("lifetime"))
    elif ENERGY[name] == "driven":
        # A keyframed body does work on the fluid (energy may grow): it is where its keys
        # put it, and a porous one's water books hold.
        # The fluid's samples where the keys put the keyframed bodies (the fluid's own
        # record, not the bodies' model's).
        fluid = built.world.primary.fluid
        movers = [(model, k) for model in built.world.models.values()
                  if isinstance(model, RigidBodies)
                  for k, body in enumerate(model.bodies) if body.path is not None]
        boundary = next(c for c in built.world.couplings if isinstance(c, SolidBoundary))
        for model, k in movers:
            start = next(starts[k] for provider, starts in boundary.solids
                         if getattr(provider, "__self__", None) is model)
            rest = model.samples[k]
            samples = fluid.boundary_samples[start:start + len(rest)]
            keyed = rest + model.placed[k] + model.bodies[k].path.at(built.world.t)
            np.testing.assert_allclose(samples, keyed, atol=1e-12)
        if wetting:
            total = wetting[0].water()["total_water"]
            assert water is not None and abs(total - water) <= 1e-12 * water
        assert movers or (wetting and any(body.moving for body in wetting[0].bodies))
    elif ENERGY[name] == "cohesive":
        # Surface tension turns surface energy (not in potential_energy) into motion, but
        # it is internal, like pressure and viscosity: falling free, the fluid's centre of
        # mass takes gravity's −g t (to the viscosity's small asymmetry at a free surface).
        particles = system.particles
        momentum = (particles.mass[:, None] * particles.velocity).sum(axis=0)
        expected = particles.mass.sum() * built.world.t * np.array(
            [0.0] * (particles.dim - 1) + [-9.81])
        np.testing.assert_allclose(momentum, expected, atol=1e-4 * np.abs(expected).max())
    elif ENERGY[name] == "coupled":
        # Fluid and free bodies trade energy through pressure; together, with viscosity
        # and inelastic contacts, their energy cannot grow.
        models = list(built.world.models.values())
        assert len(models) > 1
        total = sum(m.kinetic_energy() + m.potential_energy() for m in models)
        assert total <= start_total + 1e-9 * abs(start_total)
    elif ENERGY[name] == "soaking":
        # Capillary suction lifts water into a free porous body (surface energy, not in
        # the books of energy): its water books hold instead, and it weighs its dry mass
        # plus the water it holds.
        total = wetting[0].water()["total_water"]
        assert water is not None and abs(total - water) <= 1e-12 * water
        soaking = next(c for c in built.world.couplings if isinstance(c, Soaking))
        for pair, (j, k) in enumerate(soaking.pairs):
            held = soaking.porous.bodies[j].total_water()
            weight = soaking.bodies.mass_of[k]
            assert abs(weight - soaking.dry_mass(pair) - held) <= 1e-12 * weight
    elif ENERGY[name] == "wet-cloth":
        # A porous cloth takes water from the pool (surface energy again): free water
        # plus what the cloth holds is the water at the start, and every node weighs its
        # dry mass plus its water and drop.
        cloth = next(c for c in built.world.couplings if isinstance(c, WetCloth))
        free = system.particles.mass.sum()
        held = sum(sheet.total_water() for sheet in cloth.water.sheets)
        assert abs(free + held - fluid_at_start) <= 1e-12 * fluid_at_start
        nodes = cloth.cloth.particles
        for wet, sheet in zip(cloth.sheets, cloth.water.sheets, strict=True):
            mass = nodes.mass[wet.first:wet.first + sheet.n]
            np.testing.assert_allclose(mass - wet.dry_mass, sheet.water + sheet.drip,
                                       rtol=0, atol=1e-12 * mass.max())
    elif ENERGY[name] == "squeezed":
        # A plate does work on a soft sponge: its water books hold, each node weighs its
        # skeleton plus its sample's water, and the pressed face is where the plate is.
        total = wetting[0].water()["total_water"]
        assert water is not None and abs(total - water) <= 1e-12 * water
        squeezing = next(c for c in built.world.couplings if isinstance(c, Squeezing))
        sponge = squeezing.porous.bodies[squeezing.index]
        held = sponge.water + sponge.buffer + sponge.drip
        np.testing.assert_allclose(squeezing.nodes.particles.mass - squeezing.dry_mass, held,
                                   rtol=0, atol=1e-12 * held.max())
        np.testing.assert_array_equal(sponge.position, squeezing.nodes.particles.position)
    elif ENERGY[name] == "fed":
        # A tap feeds fluid in (the water books are checked in tests/porous).
        assert system.particles.n > 0
    elif ENERGY[name] == "self-driven":
        # Agents hold their own speed: within the speed limits whatever the energy does.
        speed = np.linalg.norm(system.particles.velocity, axis=1)
        limits = [p for p in system.projections if hasattr(p, "minimum")]
        low = limits[0].minimum if limits else speed.min()
        high = limits[0].maximum if limits else speed.max()
        assert np.all((speed >= low * (1 - 1e-12)) & (speed <= high * (1 + 1e-12)))
        if not limits:  # Vicsek: one constant speed
            np.testing.assert_allclose(speed, speed[0], rtol=1e-12)
    elif ENERGY[name] == "conserved":
        # Conservative forces, elastic walls, velocity Verlet: energy kept to O(dt²).
        assert abs(final - energy) <= 1e-4 * abs(energy)
    else:
        # Dissipative forces and inelastic colliders only: energy cannot grow.
        assert final <= energy + 1e-9 * abs(energy)


def test_overrides_reach_nested_keys_and_list_items():
    loaded = load_scene("jelly", ("simulation.method=rk45", "colliders[0].restitution=0.9",
                                  "particles.1.mass=0.5", "seed=12"))
    scene = loaded.scene
    assert scene.simulation.method == "rk45"
    assert scene.colliders[0].restitution == 0.9
    assert scene.particles[1].mass == 0.5
    assert scene.seed == 12


def test_same_seed_builds_the_same_particles_and_another_seed_does_not():
    a = build_scene(load_scene("bounce", seed=5).scene).world.primary.system.particles
    b = build_scene(load_scene("bounce", seed=5).scene).world.primary.system.particles
    c = build_scene(load_scene("bounce", seed=6).scene).world.primary.system.particles
    np.testing.assert_array_equal(a.position, b.position)
    assert not np.array_equal(a.position, c.position)


def test_lattice_pairs_are_axis_neighbours_and_face_diagonals():
    pairs = lattice_pairs((3, 3, 3))
    # 3 axes × 18 axis neighbours + 3 planes × 3 layers × 8 diagonals
    assert len(pairs) == 54 + 72
    assert len({tuple(sorted(p)) for p in pairs.tolist()}) == len(pairs)


def test_schema_is_json_schema_with_descriptions():
    from motes.scene.particles import ParticleScene

    schema = ParticleScene.model_json_schema()
    json.dumps(schema)
    assert {"particles", "emitters", "forces", "colliders"} <= set(schema["properties"])
    assert "additionalProperties" in json.dumps(schema)


def test_error_names_the_file_line_and_key(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('name = "x"\n[simulation]\ndt = 0.01\n\n[[particles]]\nkind = "box"\n'
                    'count = 10\nlower = [0, 0, 0]\nupper = [1, 1, 1]\nmass = -2\n')
    with pytest.raises(SceneError) as error:
        load_scene(path)
    message = str(error.value)
    assert f"{path}:10: particles[0].mass" in message
    assert "\n" not in message


def test_docs_scenes_md_is_generated_from_the_current_schema():
    from pathlib import Path

    from motes.scene.docs import scene_reference

    committed = Path(__file__).parents[2] / "docs" / "scenes.md"
    assert committed.read_text() == scene_reference(), (
        "regenerate with: python -m motes.scene.docs > docs/scenes.md")


def test_a_folder_named_like_a_builtin_does_not_shadow_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bounce").mkdir()  # e.g. an output folder
    assert load_scene("bounce").origin == "bounce (built-in)"
    (tmp_path / "notascene").mkdir()
    with pytest.raises(SceneError, match="is a folder, not a scene file"):
        load_scene("notascene")


@pytest.mark.parametrize(("scene", "override", "expected"), [
    ("dreams", "forces[1].direction=[0.0, 0.0, 0.0]", ":54: forces[1] (wind): direction must not"),
    ("rope", "particles[0].direction=[0.0, 0.0]", ":11: particles[0] (chain): direction must not"),
    ("bead-on-wire", "constraints[0].particle=5",
     ":23: constraints[0] (circle): particle index out of range for 1 particles"),
    ("cloth", "particles[0].counts=[0, 3]", ":14: particles[0].counts[0] (cloth): Input should"),
    ("bounce", "particles[0].lower=[0.0, 0.0]",
     ":15: particles[0].lower (box): must have 3 components"),
    # 10⁵ trail sparks a second, each bursting into 2,500: refused before any is emitted.
    ("fireworks", "emitters[1].rate=100000", ":50: life.burst: emits up to 6.01e+08 particles"),
])
def test_errors_name_the_line_the_key_path_and_the_items_tag(scene, override, expected):
    with pytest.raises(SceneError, match=re.escape(expected)):
        load_scene(scene, (override,))


@pytest.mark.parametrize("name", BUILTINS)
def test_every_scene_kind_counts_its_starting_particles(name):
    """``motes validate`` reports the particles a run starts with (a Vicsek scene said 0);
    a fluid's count is its blocks' lattices before the cells at solids are cut away."""
    scene = load_scene(name).scene
    started = build_scene(scene).world.primary.count()
    if scene.model == "fluid":
        assert started <= scene.particle_count() <= 1.1 * started
    else:
        assert scene.particle_count() == started
