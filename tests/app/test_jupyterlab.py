"""An executed notebook opened in JupyterLab shows motes' embedded viewer drawing frames,
and the viewer goes with the notebook's kernel.

JupyterLab (a server of its own, on loopback, in a scratch Jupyter home) opens a
notebook in headless chromium and runs it itself: outputs made in the page are trusted,
whereas a stored notebook's HTML is sanitised (its iframes dropped) until the user trusts
it. Skipped, saying why, where JupyterLab (the ``notebook`` extra) or the browser is
missing; a slow test (CI's time budget), run with ``pytest -m slow``.
"""

from __future__ import annotations

import time
import urllib.error
import urllib.request
from pathlib import Path

import nbformat
import pytest

from tests.headless import (
    KERNEL_IDLE,
    canvas_pixels,
    chromium,
    drawn,
    jupyterlab,
    require_chromium,
    wait_for,
)

require_chromium()
pytest.importorskip("jupyterlab", reason="JupyterLab is in the notebook extra "
                                         "(pip install -e '.[notebook]')")

TOKEN = "motes-test"
FRAMES = 12
CELL = f"""import motes

run = motes.run("jelly", frames={FRAMES}, output="jelly", movie="none", progress=False)
viewer = run.view()
viewer"""


@pytest.fixture
def lab(tmp_path: Path):
    """A JupyterLab server whose root holds ``viewer.ipynb``; its base URL."""
    root = tmp_path / "root"
    root.mkdir()
    book = nbformat.v4.new_notebook()
    book.metadata = {"kernelspec": {"name": "python3", "display_name": "Python 3",
                                    "language": "python"}}
    book.cells = [nbformat.v4.new_code_cell(CELL)]
    nbformat.write(book, root / "viewer.ipynb")
    with jupyterlab(root, tmp_path / "jupyter", TOKEN) as url:
        yield url


@pytest.fixture
def browser():
    yield from chromium(1200, 900)


@pytest.mark.slow  # ~30 s: a JupyterLab server, a kernel and a run (over CI's time budget)
def test_jupyterlab_shows_the_embedded_viewer_drawing_frames(lab, browser, tmp_path):
    browser.get(f"{lab}/lab/tree/viewer.ipynb?token={TOKEN}")
    wait_for(browser, KERNEL_IDLE, timeout=60)
    browser.execute_script("window.jupyterapp.commands.execute('notebook:run-all-cells')")
    frame = wait_for(browser, "return document.querySelector('.jp-OutputArea-output iframe')",
                     timeout=120)
    viewer_url = frame.get_attribute("src")
    assert viewer_url.startswith("http://127.0.0.1:")

    browser.switch_to.frame(frame)
    wait_for(browser, "return window.motesViewer && window.motesViewer.ready")
    first = canvas_pixels(browser)
    assert drawn(first).sum() > 200  # the jelly blocks of frame 0
    browser.execute_script(f"""
        const s = document.getElementById('frame'); s.value = {FRAMES};
        s.dispatchEvent(new Event('input'));""")
    wait_for(browser, f"return window.motesViewer.data.index === {FRAMES}")
    time.sleep(0.3)
    last = canvas_pixels(browser)
    assert (drawn(first) ^ drawn(last)).sum() > 50  # they moved: another frame, drawn
    browser.switch_to.default_content()
    browser.save_screenshot(str(tmp_path / "jupyterlab.png"))

    # The viewer lives in the kernel: shut the kernel down and it stops answering.
    browser.execute_script(
        "window.jupyterapp.shell.currentWidget.sessionContext.session.shutdown()")
    end = time.monotonic() + 30
    while True:
        try:
            urllib.request.urlopen(viewer_url, timeout=2).close()
        except (urllib.error.URLError, ConnectionError):
            break
        assert time.monotonic() < end, "the viewer still answers after the kernel shut down"
        time.sleep(0.25)
