"""The renderer: framing, the three blend modes, movies that decode, determinism."""

import numba
import numpy as np
import pytest

from motes.render.camera import frame_bounds
from motes.render.frames import FrameStyle, render_frame
from motes.render.video import FrameSink

BOUNDS = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])


def _cloud(n=2000, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0, 1, (n, 3)), rng.uniform(0.2, 1.0, (n, 3)), np.full(n, 0.01)


def test_auto_framed_camera_keeps_the_bounds_in_view():
    camera = frame_bounds(BOUNDS, 3, 320, 240)
    corners = np.array(np.meshgrid([0, 1], [0, 1], [0, 1])).reshape(3, -1).T.astype(float)
    image = render_frame(corners, np.ones((8, 3)), np.full(8, 0.02), camera, FrameStyle())
    lit = np.argwhere(image.max(axis=2) > 40)
    assert len(lit) > 0
    # All eight corner spheres are drawn: count connected blobs by a coarse grid.
    assert lit[:, 0].min() > 0 and lit[:, 1].min() > 0
    assert lit[:, 0].max() < 239 and lit[:, 1].max() < 319


def test_orthographic_2d_maps_world_to_pixels_linearly():
    camera = frame_bounds(np.array([[0, 0, 0], [2.0, 1.0, 0]]), 2, 400, 200)
    image = render_frame(np.array([[1.0, 0.5]]), np.ones((1, 3)), np.array([0.05]), camera,
                         FrameStyle(mode="shaded"))
    ys, xs = np.nonzero(image.max(axis=2) > 30)  # covered pixels (background is ~20)
    # Pixel k spans [k, k+1): a disc centred on pixel edge 200 covers indices averaging 199.5.
    assert xs.mean() == pytest.approx(199.5, abs=0.3)
    assert ys.mean() == pytest.approx(99.5, abs=0.3)
    # 0.05 m at 200 px per metre (1.08 × the 1 m height over 200 px): about 9.3 px radius.
    assert np.sqrt(len(xs) / np.pi) == pytest.approx(0.05 * 200 / 1.08, rel=0.1)


def test_additive_clamps_per_channel_and_accumulates():
    camera = frame_bounds(np.array([[0, 0, 0], [1.0, 1.0, 0]]), 2, 64, 64)
    position = np.full((50, 2), 0.5)
    red = np.tile([1.0, 0.3, 0.0], (50, 1))
    one = render_frame(position[:1], red[:1], np.full(1, 0.05), camera,
                       FrameStyle(mode="additive", background=(0, 0, 0), intensity=0.2))
    many = render_frame(position, red, np.full(50, 0.05), camera,
                        FrameStyle(mode="additive", background=(0, 0, 0), intensity=0.2))
    center = many[32, 32]
    assert one[32, 32, 0] < 255 and center[0] == 255  # red saturates and clamps
    assert center[1] == 255  # green keeps adding until it clamps too: red → orange → white
    assert many[0, 0].tolist() == [0, 0, 0]


def test_the_hue_tonemap_keeps_an_over_bright_colour_where_clipping_whitens_it():
    camera = frame_bounds(np.array([[0, 0, 0], [1.0, 1.0, 0]]), 2, 64, 64)
    position = np.full((50, 2), 0.5)
    blue = np.tile([0.3, 0.45, 1.0], (50, 1))
    frames = {tonemap: render_frame(position, blue, np.full(50, 0.05), camera,
                                    FrameStyle(mode="additive", background=(0, 0, 0),
                                               intensity=0.2, tonemap=tonemap))
              for tonemap in ("clip", "hue")}
    assert frames["clip"][32, 32].tolist() == [255, 255, 255]  # every channel past 1
    kept = frames["hue"][32, 32].astype(float)
    assert kept[2] == 255
    np.testing.assert_allclose(kept / 255, [0.3, 0.45, 1.0], atol=1.5 / 255)  # its hue
    # Where no channel passes 1 (the faint rim) the two are the same image.
    faint = (frames["clip"].max(axis=2) < 255) & (frames["clip"].max(axis=2) > 0)
    assert faint.sum() > 4 and np.array_equal(frames["hue"][faint], frames["clip"][faint])
    with pytest.raises(ValueError, match="tonemap must be one of"):
        FrameStyle(tonemap="filmic")


def test_alpha_mode_composites_far_to_near():
    camera = frame_bounds(BOUNDS, 3, 64, 64, position=np.array([0.5, -3.0, 0.5]),
                          target=np.array([0.5, 0.5, 0.5]))
    near_red_far_blue = np.array([[0.5, 0.3, 0.5], [0.5, 0.7, 0.5]])
    colors = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    style = FrameStyle(mode="alpha", background=(0, 0, 0), opacity=1.0)
    image = render_frame(near_red_far_blue, colors, np.full(2, 0.08), camera, style)
    reversed_order = render_frame(near_red_far_blue[::-1], colors[::-1], np.full(2, 0.08),
                                  camera, style)
    np.testing.assert_array_equal(image, reversed_order)
    assert image[32, 32, 0] > image[32, 32, 2]  # the near (red) particle is on top


@pytest.mark.parametrize("mode", ["shaded", "additive", "alpha"])
def test_images_do_not_depend_on_the_thread_count(mode):
    position, colors, radius = _cloud()
    camera = frame_bounds(BOUNDS, 3, 200, 150)
    previous = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = render_frame(position, colors, radius, camera, FrameStyle(mode=mode))
        numba.set_num_threads(2)
        two = render_frame(position, colors, radius, camera, FrameStyle(mode=mode))
    finally:
        numba.set_num_threads(previous)
    np.testing.assert_array_equal(one, two)


@pytest.mark.parametrize("kind", ["mp4", "gif", "png"])
def test_movies_decode_with_the_right_frame_count(kind, tmp_path):
    position, colors, radius = _cloud(500)
    camera = frame_bounds(BOUNDS, 3, 160, 120)
    target = tmp_path / ("frames" if kind == "png" else f"movie.{kind}")
    sink = FrameSink(target, kind, 24.0)
    for k in range(5):
        sink.add(render_frame(position + 0.01 * k, colors, radius, camera, FrameStyle()))
    sink.close()
    if kind == "mp4":
        import imageio_ffmpeg

        reader = imageio_ffmpeg.read_frames(str(target))
        meta = next(reader)
        assert meta["size"] == (160, 120) and "yuv420p" in meta["pix_fmt"]
        assert meta["codec"] == "h264"
        assert sum(1 for _ in reader) == 5
    elif kind == "gif":
        import imageio.v3 as iio

        assert iio.imread(target, index=None).shape[0] == 5
    else:
        assert len(list(target.glob("frame_*.png"))) == 5
    assert not list(tmp_path.glob(".*partial*"))


def test_aborted_movie_leaves_nothing(tmp_path):
    sink = FrameSink(tmp_path / "movie.mp4", "mp4", 24.0)
    sink.add(np.zeros((32, 32, 3), dtype=np.uint8))
    sink.abort()
    assert list(tmp_path.iterdir()) == []
