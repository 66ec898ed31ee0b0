"""An executed notebook opened in JupyterLab shows motes' embedded viewer drawing frames,
and the viewer goes with the notebook's kernel.

JupyterLab (a server of its own, on loopback, in a scratch Jupyter home) opens a
notebook in headless chromium and runs it itself: outputs made in the page are trusted,
whereas a stored notebook's HTML is sanitised (its iframes dropped) until the user trusts
it. Skipped, saying why, where JupyterLab (the ``notebook`` extra) or the browser is
missing; a slow test (CI's time budget), run with ``pytest -m slow``.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import nbformat
import pytest

from tests.headless import canvas_pixels, chromium, drawn, require_chromium, wait_for

require_chromium()
pytest.importorskip("jupyterlab", reason="JupyterLab is in the notebook extra "
                                         "(pip install -e '.[notebook]')")

TOKEN = "motes-test"
FRAMES = 12
CELL = f"""import motes

run = motes.run("jelly", frames={FRAMES}, output="jelly", movie="none", progress=False)
viewer = run.view()
viewer"""

KERNEL_IDLE = """const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
const kernel = w && w.sessionContext && w.sessionContext.session
               && w.sessionContext.session.kernel;
return kernel && kernel.status === 'idle';"""


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@pytest.fixture
def lab(tmp_path: Path):
    """A JupyterLab server whose root holds ``viewer.ipynb``; its base URL."""
    root, home = tmp_path / "root", tmp_path / "jupyter"
    root.mkdir()
    book = nbformat.v4.new_notebook()
    book.metadata = {"kernelspec": {"name": "python3", "display_name": "Python 3",
                                    "language": "python"}}
    book.cells = [nbformat.v4.new_code_cell(CELL)]
    nbformat.write(book, root / "viewer.ipynb")
    # No news or update prompts over the notebook (and no network asked for).
    settings = home / "settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True)
    (settings / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False}))
    env = {**os.environ, "JUPYTER_CONFIG_DIR": str(home / "config"),
           "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
           "JUPYTERLAB_SETTINGS_DIR": str(home / "settings"),
           "JUPYTERLAB_WORKSPACES_DIR": str(home / "workspaces")}
    port = _free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root",
         "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
         "--ServerApp.port_retries=0", f"--IdentityProvider.token={TOKEN}",
         f"--ServerApp.root_dir={root}", "--LabApp.expose_app_in_browser=True",
         "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"],
        env=env, cwd=root, stdout=subprocess.DEVNULL, stderr=(tmp_path / "lab.log").open("w"))
    url = f"http://127.0.0.1:{port}"
    try:
        end = time.monotonic() + 60
        while True:
            try:
                urllib.request.urlopen(f"{url}/api/status?token={TOKEN}", timeout=2)
                break
            except (urllib.error.URLError, ConnectionError):
                if server.poll() is not None or time.monotonic() > end:
                    raise AssertionError("JupyterLab did not start:\n"
                                         + (tmp_path / "lab.log").read_text()[-2000:]) from None
                time.sleep(0.25)
        yield url
    finally:
        server.terminate()
        server.wait(timeout=30)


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
