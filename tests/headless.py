"""A headless chromium driven by selenium, for the tests that look at a page: the viewer's
(tests/view/test_browser.py) and JupyterLab's (tests/app/test_jupyterlab.py, which also
starts a JupyterLab server here; tools/notebook_screenshot.py uses both).

Those modules call :func:`require_chromium` first: it skips them, saying why, where
Debian's chromium, its chromedriver or selenium is missing (``tools/install-test-browser``
puts them on a machine that can).
"""

from __future__ import annotations

import base64
import io
import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pytest

VIEWER_BACKGROUND = np.array([16, 18, 22])
"""The viewer canvas's clear colour (0.063, 0.071, 0.086) in 8-bit sRGB."""


def require_chromium() -> None:
    """Skip the calling test module, saying why, where the headless browser is missing."""
    pytest.importorskip("selenium", reason="selenium is not installed")
    if shutil.which("chromium") is None or shutil.which("chromedriver") is None:
        pytest.skip("headless browser tests need Debian's chromium and chromium-driver "
                    "(apt-get install chromium chromium-driver)", allow_module_level=True)


def chromium(width: int = 1000, height: int = 700) -> Iterator[Any]:
    """Yield a headless chromium (WebGL by SwiftShader) and quit it afterwards; a body for
    a pytest fixture. Skips the test if chromium does not start."""
    from selenium import webdriver
    from selenium.common.exceptions import WebDriverException
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu-sandbox",
                 "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                 f"--window-size={width},{height}"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    try:
        driver = webdriver.Chrome(service=Service(shutil.which("chromedriver")),
                                  options=options)
    except WebDriverException as error:  # a broken install (e.g. an interrupted apt-get)
        pytest.skip(f"chromium did not start: {str(error).splitlines()[0]}")
    yield driver
    driver.quit()


def wait_for(driver: Any, script: str, timeout: float = 30.0) -> Any:
    """Poll ``script`` (JavaScript returning a value) until it is truthy; that value."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = driver.execute_script(script)
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout:.0f} s waiting for: {script}")


def canvas_pixels(driver: Any, element_id: str = "canvas") -> np.ndarray:
    """The RGB pixels of a canvas of the current page (or frame), shape (h, w, 3)."""
    import imageio.v3 as iio

    url = driver.execute_script(f"return document.getElementById('{element_id}').toDataURL()")
    image = iio.imread(io.BytesIO(base64.b64decode(url.split(",", 1)[1])))
    return np.asarray(image)[..., :3]


def drawn(image: np.ndarray, background: np.ndarray = VIEWER_BACKGROUND) -> np.ndarray:
    """Which pixels differ from the background by more than 8 levels in a channel."""
    return np.any(np.abs(image.astype(int) - background) > 8, axis=-1)


def console_errors(driver: Any) -> list[dict[str, Any]]:
    """The page's SEVERE console entries since the last call."""
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


KERNEL_IDLE = """const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
const kernel = w && w.sessionContext && w.sessionContext.session
               && w.sessionContext.session.kernel;
return kernel && kernel.status === 'idle';"""
"""JavaScript: true once the JupyterLab page's current notebook has an idle kernel."""


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@contextmanager
def jupyterlab(root: Path, home: Path, token: str) -> Iterator[str]:
    """A JupyterLab server on loopback serving ``root``, its Jupyter home (config, runtime,
    settings, workspaces) a scratch folder ``home`` and its page free of news and update
    prompts; yields its base URL and stops it afterwards. The page exposes
    ``window.jupyterapp``, so a test can run the notebook's commands."""
    settings = home / "settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True, exist_ok=True)
    (settings / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False}))
    env = {**os.environ, "JUPYTER_CONFIG_DIR": str(home / "config"),
           "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
           "JUPYTERLAB_SETTINGS_DIR": str(home / "settings"),
           "JUPYTERLAB_WORKSPACES_DIR": str(home / "workspaces")}
    port, log = _free_port(), home / "lab.log"
    server = subprocess.Popen(
        [sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root",
         "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
         "--ServerApp.port_retries=0", f"--IdentityProvider.token={token}",
         f"--ServerApp.root_dir={root}", "--LabApp.expose_app_in_browser=True",
         "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"],
        env=env, cwd=root, stdout=subprocess.DEVNULL, stderr=log.open("w"))
    url = f"http://127.0.0.1:{port}"
    try:
        end = time.monotonic() + 60
        while True:
            try:
                urllib.request.urlopen(f"{url}/api/status?token={token}", timeout=2).close()
                break
            except (urllib.error.URLError, ConnectionError):
                if server.poll() is not None or time.monotonic() > end:
                    raise AssertionError("JupyterLab did not start:\n"
                                         + log.read_text()[-2000:]) from None
                time.sleep(0.25)
        yield url
    finally:
        server.terminate()
        server.wait(timeout=30)
