"""Fluid surfaces against geometry: a resting block's mesh encloses its particles' volume
(count × s³) within 3 % (the issue's band) and is closed and manifold with Euler
characteristic 2; so is a drop in free space; dam-break-3d's frame-0 block meshes to a closed
box of the block's volume; meshes are canonical, byte-identical on a rerun and independent
of the thread count; anisotropic kernels keep lone particles small and a pool's top flat."""

from __future__ import annotations

import numba
import numpy as np
import pytest

from motes.scene.build import build_scene
from motes.scene.load import load_scene
from motes.sph import fluid_block
from motes.surface import KERNELS, SurfaceMesh, SurfaceSettings, reconstruct

S = 0.02


def _closed(mesh: SurfaceMesh, pieces: int = 1) -> None:
    report = mesh.edge_report()
    assert report["boundary"] == 0 and report["non_manifold"] == 0, report
    assert report["euler"] == 2 * pieces, report
    assert mesh.components() == pieces


@pytest.mark.parametrize("kernel", KERNELS)
def test_a_resting_block_encloses_its_particles_volume(kernel):
    block = fluid_block([0.0, 0.0, 0.0], [0.4, 0.2, 0.3], S)
    mesh = reconstruct(block, S, SurfaceSettings(kernel=kernel))
    _closed(mesh)
    assert mesh.volume() == pytest.approx(len(block) * S**3, rel=0.03)


@pytest.mark.parametrize("kernel", KERNELS)
def test_a_drop_in_free_space_is_one_closed_manifold(kernel):
    rng = np.random.default_rng(3)
    lattice = fluid_block([-0.1, -0.1, -0.1], [0.1, 0.1, 0.1], S)
    drop = lattice[np.linalg.norm(lattice, axis=1) < 0.1]
    drop = drop + rng.normal(0.0, 0.05 * S, drop.shape)  # not a perfect lattice
    velocity = np.tile([0.0, 0.0, -2.0], (len(drop), 1))
    mesh = reconstruct(drop, S, SurfaceSettings(kernel=kernel), velocity=velocity)
    _closed(mesh)
    if kernel == "isotropic":
        assert mesh.volume() == pytest.approx(len(drop) * S**3, rel=0.05)
    # (Anisotropic kernels inflate a small convex drop: the flattened kernels of its surface
    # stretch along the tangent plane, which lies outside the sphere — +9 % at a radius of
    # 5 spacings, +5 % at 8; docs/surface.md.)
    # Every vertex of a uniformly falling drop moves at its velocity.
    np.testing.assert_allclose(mesh.attributes["velocity"],
                               np.broadcast_to([0.0, 0.0, -2.0], mesh.vertices.shape), atol=1e-9)


@pytest.mark.parametrize("kernel", KERNELS)
def test_the_dam_break_block_at_frame_zero_is_a_closed_box(kernel):
    built = build_scene(load_scene("dam-break-3d").scene)
    position = built.world.primary.particles.position  # type: ignore[attr-defined]
    spacing = load_scene("dam-break-3d").scene.fluid.spacing  # type: ignore[attr-defined]
    mesh = reconstruct(position, spacing, SurfaceSettings(kernel=kernel))
    _closed(mesh)
    assert mesh.volume() == pytest.approx(0.95**3, rel=0.03)  # the block, 19 spacings a side


def test_meshes_are_canonical_and_do_not_depend_on_the_thread_count(tmp_path):
    block = fluid_block([0.0, 0.0, 0.0], [0.2, 0.2, 0.16], S)
    block[:, 2] += 0.3 * S * np.sin(block[:, 0] * 40)  # a wavy top
    previous = numba.get_num_threads()
    paths = []
    try:
        for threads in (min(2, numba.config.NUMBA_NUM_THREADS), 1):
            numba.set_num_threads(threads)
            for kernel in KERNELS:
                path = tmp_path / f"{kernel}-{threads}.ply"
                reconstruct(block, S, SurfaceSettings(kernel=kernel)).write_ply(path)
                paths.append(path)
    finally:
        numba.set_num_threads(previous)
    assert paths[0].read_bytes() == paths[2].read_bytes()
    assert paths[1].read_bytes() == paths[3].read_bytes()
    mesh = reconstruct(block, S, SurfaceSettings())
    assert mesh.canonical().vertices.tobytes() == mesh.vertices.tobytes()
    assert np.all(np.diff(mesh.vertices[:, 0]) >= 0)


def test_lone_particles_make_small_drops_not_blobs_with_anisotropic_kernels():
    """Two lone particles above a pool: splashsurf's spheres give each a blob (its low
    density swells m/ρ); Yu & Turk's sparse kernels (k_n h, rest volume) a smaller drop —
    measured 0.71 s³ against 0.45 s³ a particle. Both keep the pool one closed piece."""
    block = fluid_block([0.0, 0.0, 0.0], [0.3, 0.3, 0.1], S)
    spray = np.array([[0.15, 0.15, 0.3], [0.05, 0.25, 0.25]])
    drops = {}
    for kernel in KERNELS:
        settings = SurfaceSettings(kernel=kernel)
        mesh = reconstruct(np.vstack([block, spray]), S, settings)
        _closed(mesh, pieces=3)
        drops[kernel] = (mesh.volume() - reconstruct(block, S, settings).volume()) / 2
    assert drops["anisotropic"] < 0.75 * drops["isotropic"], drops
    assert drops["anisotropic"] < 0.5 * S**3, drops  # smaller than the particle's own volume


def test_bad_settings_are_refused_by_name():
    with pytest.raises(ValueError, match="kernel must be one of"):
        SurfaceSettings(kernel="blobby")
    with pytest.raises(ValueError, match="cube_size"):
        SurfaceSettings(cube_size=0.0)
    with pytest.raises(ValueError, match="3-D fluids"):
        reconstruct(np.zeros((4, 2)), S, SurfaceSettings())
    with pytest.raises(ValueError, match="cells"):
        reconstruct(np.array([[0.0, 0, 0], [100.0, 100, 100]]), S,
                    SurfaceSettings(max_cells=10_000))


def test_anisotropic_kernels_give_a_jittered_pool_a_flatter_top_and_keep_its_volume():
    """A pool whose particles are jittered by σ = 0.1 s: its true top is flat. With their
    feature-weighted smoothing anisotropic kernels leave a top at least 15 % flatter (rms
    height of the top's vertices) than splashsurf's spheres — measured 0.71 against
    1.03 mm — while both keep the volume within the issue's 3 %."""
    rng = np.random.default_rng(0)
    block = fluid_block([0.0, 0.0, 0.0], [0.4, 0.4, 0.1], S)
    block = block + rng.normal(0.0, 0.1 * S, block.shape)
    lower, upper = block.min(axis=0), block.max(axis=0)
    spread = {}
    for kernel in KERNELS:
        mesh = reconstruct(block, S, SurfaceSettings(kernel=kernel))
        _closed(mesh)
        assert mesh.volume() == pytest.approx(len(block) * S**3, rel=0.03), kernel
        v = mesh.vertices
        top = ((v[:, :2] > lower[:2] + 3 * S).all(axis=1)
               & (v[:, :2] < upper[:2] - 3 * S).all(axis=1)
               & (v[:, 2] > 0.5 * (lower[2] + upper[2])))
        spread[kernel] = float(v[top, 2].std())
    assert spread["anisotropic"] < 0.85 * spread["isotropic"], spread
