"""`motes view` in headless chromium: time to open a large run, playback rate of a medium one.

Builds two runs of the `bounce` scene (its four boxes of particles scaled to ``--large`` and
``--medium`` particles in all), serves each with the viewer, and measures in Debian's
chromium (headless, software WebGL through SwiftShader — no GPU on this machine):
the time from navigation until the first frame is drawn, and the frames per second
reached while playing as fast as the page allows (speed ×4, 60 fps cap × 4).

Usage: ``python benchmarks/bench_viewer.py [--large 1000000] [--medium 100000]``
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

from motes.runner import run_scene
from motes.scene.load import load_scene
from motes.view.server import ViewerServer


def make_run(root: Path, total: int, frames: int) -> Path:
    out = root / f"run-{total}"
    each = total // 4
    overrides = [f"particles.{k}.count={each}" for k in range(4)]
    run_scene(load_scene("bounce", (*overrides, f"simulation.frames={frames}",
                                    "simulation.checkpoint_every=1000000")), out)
    return out


def browser() -> webdriver.Chrome:
    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    for flag in ("--headless=new", "--no-sandbox", "--use-angle=swiftshader",
                 "--enable-unsafe-swiftshader", "--window-size=1280,800"):
        options.add_argument(flag)
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)


def wait(driver: webdriver.Chrome, script: str, timeout: float = 120.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if driver.execute_script(script):
            return
        time.sleep(0.01)
    raise TimeoutError(script)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--large", type=int, default=1_000_000)
    parser.add_argument("--medium", type=int, default=100_000)
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--size", type=float, default=1.0, help="point size factor")
    args = parser.parse_args()
    root = Path(tempfile.mkdtemp(prefix="motes-bench-view-"))
    try:
        large = make_run(root, args.large, 4)
        medium = make_run(root, args.medium, args.frames)
        driver = browser()
        try:
            for out in (large, large):  # the second opening has warm caches
                server = ViewerServer(out)
                server.start_background()
                start = time.perf_counter()
                driver.get(server.url)
                wait(driver, "return window.motesViewer && window.motesViewer.ready")
                opened = time.perf_counter() - start
                server.shutdown()
                server.server_close()
                print(f"{args.large} particles: page ready with frame 0 drawn in {opened:.2f} s")
            server = ViewerServer(medium)
            server.start_background()
            driver.get(server.url)
            wait(driver, "return window.motesViewer && window.motesViewer.ready")
            driver.execute_script(
                "const s = window.motesViewer; s.speed = 4; s.size = arguments[0];"
                "document.getElementById('play').click();", args.size)
            wait(driver, "return window.motesViewer.frame >= 3")
            start_frame = driver.execute_script("return window.motesViewer.frame")
            start = time.perf_counter()
            wait(driver, f"return window.motesViewer.frame >= {args.frames - 2}")
            elapsed = time.perf_counter() - start
            end_frame = driver.execute_script("return window.motesViewer.frame")
            shown = end_frame - start_frame
            print(f"{args.medium} particles, point size ×{args.size}: playback "
                  f"{shown / elapsed:.1f} frames/s ({shown} frames in {elapsed:.2f} s)")
            server.shutdown()
            server.server_close()
        finally:
            driver.quit()
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
