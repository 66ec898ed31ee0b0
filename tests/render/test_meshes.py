"""Triangle meshes in the renderer: coverage, the shared depth buffer, water's thickness
and its Beer–Lambert absorption against the analytic values, thread-count independence."""

import numba
import numpy as np
import pytest

from motes.geometry.primitives import box_mesh
from motes.render.camera import Camera
from motes.render.frames import FrameStyle, render_frame
from motes.render.meshes import MeshLayer, WaterLook

SIZE = 200
"""Image side, pixels; the orthographic view is 2 m high, so 100 px per metre."""


def _camera(projection="orthographic"):
    """Looking down −y at the origin from y = 5 m, z up: x right, z up on screen."""
    return Camera(position=np.array([0.0, 5.0, 0.0]), target=np.zeros(3),
                  up=np.array([0.0, 0.0, 1.0]), width=SIZE, height=SIZE,
                  projection=projection, view_height=2.0, fov=30.0)


def _box(size, center=(0.0, 0.0, 0.0), material="opaque", color=0.6):
    mesh = box_mesh(size)
    colors = np.full((len(mesh.vertices), 3), color)
    return MeshLayer(mesh.vertices + np.asarray(center), mesh.triangles,
                     colors=colors, gloss=np.zeros(len(mesh.vertices)), material=material)


def _none():
    return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0)


def test_an_opaque_box_covers_its_projected_area():
    # 1.0 × 0.6 m face-on at 100 px/m: 100 × 60 px = 6000 px exactly (its edges fall on
    # pixel boundaries, so there is no partial pixel to round either way).
    style = FrameStyle(background=(0.0, 0.0, 0.0))
    image = render_frame(*_none(), _camera(), style, meshes=[_box((1.0, 0.4, 0.6))])
    assert np.count_nonzero(image.max(axis=2) > 0) == 6000


def test_meshes_and_spheres_share_one_depth_buffer():
    style = FrameStyle(background=(0.0, 0.0, 0.0))
    wall = _box((1.5, 0.1, 1.5), color=0.0)  # black, at y = 0 (depth 5 m)
    near = render_frame(np.array([[0.0, 1.0, 0.0]]), np.array([[1.0, 0.0, 0.0]]),
                        np.array([0.2]), _camera(), style, meshes=[wall])
    far = render_frame(np.array([[0.0, -1.0, 0.0]]), np.array([[1.0, 0.0, 0.0]]),
                       np.array([0.2]), _camera(), style, meshes=[wall])
    centre = SIZE // 2
    assert near[centre, centre, 0] > 100  # the sphere in front of the wall is seen
    assert far[centre, centre, 0] < 30  # the one behind it is hidden


@pytest.mark.parametrize("projection", [
    pytest.param("orthographic", marks=pytest.mark.slow), "perspective"])  # 10 s each
def test_water_absorbs_by_the_thickness_it_is_crossed(projection):
    # Through d metres of water at normal incidence a pixel is, by construction of the
    # look, (1 − F0)(B e^(−σd) + T (1 − e^(−σd))) + F0 · sky; the thickness d comes only
    # from rasterising the box's front and back faces (0.5 m deep, in y).
    look = WaterLook(extinction=(2.0, 1.0, 0.5), tint=(0.0, 0.1, 0.2), fresnel0=0.02,
                     sky=((0.5, 0.5, 0.5), (0.5, 0.5, 0.5)), refraction=0.0, specular=0.0)
    background = (0.9, 0.8, 0.7)
    style = FrameStyle(background=background)
    water = _box((0.8, 0.5, 0.8), material="water")
    image = render_frame(*_none(), _camera(projection), style, meshes=[water], water=look)
    centre = image[SIZE // 2 - 5: SIZE // 2 + 5, SIZE // 2 - 5: SIZE // 2 + 5]
    keep = np.exp(-np.array(look.extinction) * 0.5)
    expected = 0.98 * (np.array(background) * keep + np.array(look.tint) * (1 - keep)) + 0.01
    assert centre.reshape(-1, 3).min(axis=0) == pytest.approx(255 * expected, abs=1.0)
    assert centre.reshape(-1, 3).max(axis=0) == pytest.approx(255 * expected, abs=1.0)


def test_water_thickness_ends_at_what_is_inside_it():
    # A black opaque plate inside the water box, 0.1 m behind its front face: only that
    # 0.1 m of water lies in front of it, which tints it to T (1 − e^(−σ · 0.1)).
    look = WaterLook(extinction=(5.0, 5.0, 5.0), tint=(0.0, 0.5, 1.0), fresnel0=0.0,
                     sky=((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), refraction=0.0, specular=0.0)
    water = _box((0.8, 0.5, 0.8), material="water")  # front face at y = 0.25
    plate = _box((0.4, 0.02, 0.4), center=(0.0, 0.16, 0.0), color=0.0)  # front at y = 0.17
    image = render_frame(*_none(), _camera(), FrameStyle(background=(1.0, 1.0, 1.0)),
                         meshes=[plate, water], water=look)
    pixel = image[SIZE // 2, SIZE // 2].astype(float)
    expected = 255 * np.array(look.tint) * (1 - np.exp(-5.0 * 0.08))
    assert pixel == pytest.approx(expected, abs=1.5)


def test_two_triangles_of_a_face_never_draw_their_shared_edge_twice():
    # Every pixel inside the water box crosses exactly one front and one back face; a
    # pixel drawn twice on a diagonal would show a different (thicker) colour.
    look = WaterLook(extinction=(3.0, 3.0, 3.0), tint=(0.0, 0.0, 0.0), fresnel0=0.0,
                     sky=((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), refraction=0.0, specular=0.0)
    image = render_frame(*_none(), _camera(), FrameStyle(background=(1.0, 1.0, 1.0)),
                         meshes=[_box((0.9, 0.5, 0.7), material="water")], water=look)
    inner = image[70:130, 60:140, 0]
    assert np.ptp(inner) == 0


def test_meshes_do_not_depend_on_the_thread_count():
    rng = np.random.default_rng(3)
    layers = [_box(rng.uniform(0.2, 0.8, 3), rng.uniform(-0.4, 0.4, 3)) for _ in range(5)]
    layers.append(_box((0.6, 0.6, 0.6), material="water"))
    camera = _camera("perspective")
    images = []
    for threads in (1, numba.config.NUMBA_NUM_THREADS):
        numba.set_num_threads(threads)
        images.append(render_frame(*_none(), camera, FrameStyle(), meshes=layers))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    assert np.array_equal(images[0], images[1])
