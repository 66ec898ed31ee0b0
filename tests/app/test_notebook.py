"""motes in Jupyter: a Run's rich display is valid HTML with the movie and the plot, its
viewer serves the run on loopback until closed, and lab studies show inline."""

from __future__ import annotations

import base64
import time
import urllib.error
import urllib.request
from html.parser import HTMLParser

import pytest

import motes
from motes.lab import run_stability


class _Tags(HTMLParser):
    """Every start tag with its attributes; fails on a tag closed that was never opened."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.open: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        if tag not in ("img", "br"):
            self.open.append(tag)

    def handle_startendtag(self, tag, attrs):  # <img …/>
        self.tags.append((tag, dict(attrs)))

    def handle_endtag(self, tag):
        assert self.open and self.open.pop() == tag, f"</{tag}> closes nothing open"


def _parsed(text: str) -> _Tags:
    parser = _Tags()
    parser.feed(text)
    parser.close()
    assert parser.open == [], f"unclosed {parser.open}"
    return parser


@pytest.fixture(scope="module")
def fountain(tmp_path_factory):
    out = tmp_path_factory.mktemp("nb") / "fountain"
    return motes.run("fountain", output=out, frames=4, progress=False)


def test_a_run_shows_its_movie_its_diagnostics_and_its_scene(fountain):
    parsed = _parsed(fountain._repr_html_())
    videos = [a for t, a in parsed.tags if t == "video"]
    assert len(videos) == 1 and videos[0]["src"].startswith("data:video/mp4;base64,")
    movie = base64.b64decode(videos[0]["src"].split(",", 1)[1])
    assert movie == (fountain.folder / "movie.mp4").read_bytes()
    images = [a for t, a in parsed.tags if t == "img"]
    assert len(images) == 1 and base64.b64decode(
        images[0]["src"].split(",", 1)[1]).startswith(b"\x89PNG")
    assert ("table", {}) in parsed.tags
    assert "motes run: fountain" in fountain._repr_html_()
    import imageio.v3 as iio

    # Embedded in the notebook, the movie is at most 640 px wide (the scene's is 960 × 720).
    assert iio.improps(fountain.folder / "movie.mp4", index=0).shape[:2] == (480, 640)


def test_open_reads_a_run_and_refuses_a_folder_without_one(fountain, tmp_path):
    again = motes.open(fountain.folder)
    assert again.info["frame_count"] == 5  # the initial frame and four more
    assert again.frame(-1).index == 4
    assert len(again.diagnostics["time"]) == 5
    with pytest.raises(FileNotFoundError, match=r"no run\.h5 here"):
        motes.open(tmp_path)
    with pytest.raises(IndexError, match="not in this run's 5 frames"):
        again.frame(5)


def test_the_embedded_viewer_serves_on_loopback_until_closed(fountain):
    viewer = fountain.view()
    try:
        assert viewer.url.startswith("http://127.0.0.1:")
        frame = [a for t, a in _parsed(viewer._repr_html_()).tags if t == "iframe"]
        assert frame == [{"src": viewer.url, "width": "100%", "height": "540",
                          "style": "border:0"}]
        with urllib.request.urlopen(viewer.url, timeout=10) as reply:
            assert reply.status == 200
    finally:
        viewer.close()
    with pytest.raises(urllib.error.URLError):
        urllib.request.urlopen(viewer.url, timeout=2)


def test_a_lab_study_shows_its_tables_and_its_figure():
    parsed = _parsed(run_stability(methods=["euler"], steps=20)._repr_html_())
    assert sum(t == "table" for t, _ in parsed.tags) >= 1
    assert any(t == "img" and a["src"].startswith("data:image/png;base64,")
               for t, a in parsed.tags)


def test_showing_a_run_or_a_study_leaves_the_notebooks_plotting_backend_alone(fountain):
    """Their figures are drawn off pyplot: switching pyplot to Agg would silence the
    notebook's own inline plots (``plt.show()`` drawing nothing)."""
    import matplotlib as mpl

    before = mpl.get_backend()
    mpl.use("svg")  # a stand-in for the notebook's inline backend
    try:
        fountain._repr_html_()
        run_stability(methods=["euler"], steps=20)._repr_html_()
        assert mpl.get_backend() == "svg"
    finally:
        mpl.use(before)


def test_a_bad_movie_format_is_refused_before_running(tmp_path):
    with pytest.raises(ValueError, match="movie must be mp4, gif or none"):
        motes.run("fountain", output=tmp_path / "x", movie="avi")
    assert not (tmp_path / "x").exists()


def test_a_scene_made_in_python_runs_as_a_file_does(tmp_path):
    from motes.scene import scene

    drop = scene("particles", name="drop", dim=3,
                 simulation={"method": "rk4", "dt": 1e-3, "fps": 30, "frames": 3},
                 particles=[{"kind": "box", "count": 20, "lower": [0, 0, 1],
                             "upper": [1, 1, 2]}],
                 forces=[{"type": "gravity", "acceleration": [0.0, 0.0, -9.81]}])
    run = motes.run(drop, output=tmp_path / "drop", movie="none", progress=False, seed=7)
    assert run.info["frame_count"] == 4 and run.info["seed"] == 7
    assert run.movie is None and "<video" not in run._repr_html_()


@pytest.mark.slow  # 19 s (a subprocess and its start-up); motes.run's tests stay in CI
def test_a_background_run_is_followed_live_and_waited_for(tmp_path, capsys):
    run = motes.start("bounce", output=tmp_path / "bounce", frames=3, movie="none",
                      overrides=["particles[0].count=200", "particles[1].count=7"])
    viewer = None
    try:
        while not (run.folder / "run.h5").exists() and run.running:
            time.sleep(0.1)
        viewer = run.view()  # the viewer opens on a run still being written
        with urllib.request.urlopen(viewer.url + "api/info", timeout=10) as reply:
            assert reply.status == 200
    finally:
        if viewer is not None:
            viewer.close()
    assert run.wait(timeout=300).info["frame_count"] == 4 and not run.running
    # Outside IPython, wait's progress is plain lines, from the run's own log, to the end.
    assert capsys.readouterr().out.strip().splitlines()[-1].startswith("frame 3/3  t=")
    failed = motes.start("bounce", output=tmp_path / "bounce", frames=3, force=False)
    with pytest.raises(RuntimeError, match="holds a run already"):
        failed.wait(timeout=300)
