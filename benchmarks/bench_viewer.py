"""`motes view` in headless chromium: time to open a large run, playback rate of medium ones.

Builds runs of the `bounce` scene (its four boxes of particles scaled to ``--large`` and
each ``--medium`` count in all), serves each with the viewer, and measures in Debian's
chromium, headless, with software WebGL2 (no GPU on this machine) — Mesa's llvmpipe
through ANGLE's EGL back end, and SwiftShader: the time from navigation until the first
frame is drawn, and the frames per second reached while playing as fast as the page allows
(speed ×4, 60 fps cap × 4), once drawn and once with the camera turned away (the page's own
work per frame, without the rasteriser's).

The large run simulates 4 frames and indexes ``--large-frames`` (500) by hard-linking its
last frame file: opening reads the index, frame 0 and the diagnostics, and this shows that
it does not depend on the frame count without writing 48 GB.

Usage: ``python benchmarks/bench_viewer.py [--large 1000000] [--medium 100000 10000]``
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

import h5py
from selenium import webdriver
from selenium.webdriver.chrome.service import Service

from motes.app.runner import run_scene
from motes.scene.load import load_scene
from motes.view.server import ViewerServer


def make_run(root: Path, total: int, frames: int) -> Path:
    out = root / f"run-{total}"
    each = total // 4
    overrides = [f"particles.{k}.count={each}" for k in range(4)]
    run_scene(load_scene("bounce", (*overrides, f"simulation.frames={frames}",
                                    "simulation.checkpoint_every=1000000")), out)
    return out


def pad_frames(out: Path, frames: int) -> None:
    """Index ``frames`` frames in ``out/run.h5``, the missing ones hard links of the last
    real frame file, and as many diagnostics rows (the last one repeated)."""
    with h5py.File(out / "run.h5", "r") as file:
        attributes = dict(file.attrs)
    count = int(attributes["frame_count"])
    last = out / "frames" / f"{count - 1:06d}.h5"
    for index in range(count, frames):
        os.link(last, out / "frames" / f"{index:06d}.h5")
    attributes["frame_count"] = frames
    with h5py.File(out / "run.h5", "w") as file:
        file.attrs.update(attributes)
        group = file.create_group("frames")
        for index in range(frames):
            group[f"{index:06d}"] = h5py.ExternalLink(f"frames/{index:06d}.h5", "/frame")
    lines = (out / "diagnostics.csv").read_text().splitlines()
    rows = [*lines, *([lines[-1]] * (frames - len(lines) + 1))]
    (out / "diagnostics.csv").write_text("\n".join(rows) + "\n")


#: Chromium flags selecting each software WebGL2 implementation.
GL_FLAGS = {
    "swiftshader": ("--use-angle=swiftshader", "--enable-unsafe-swiftshader"),
    "llvmpipe": ("--use-gl=angle", "--use-angle=gl-egl", "--ignore-gpu-blocklist",
                 "--enable-gpu"),
}


def browser(gl: str) -> webdriver.Chrome:
    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    for flag in ("--headless=new", "--no-sandbox", "--window-size=1280,800", *GL_FLAGS[gl]):
        options.add_argument(flag)
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)


def wait(driver: webdriver.Chrome, script: str, timeout: float = 120.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if driver.execute_script(script):
            return
        time.sleep(0.01)
    raise TimeoutError(script)


def playback(driver: webdriver.Chrome, out: Path, frames: int, size: float,
             away: bool) -> float:
    """Frames shown per second while playing ``out`` as fast as the page allows.

    ``away`` turns the camera away from the particles first: every frame is still fetched,
    decoded, coloured, uploaded and run through the vertex shader, but no pixel is drawn —
    the page's own cost per frame, which is what a GPU leaves of it.
    """
    server = ViewerServer(out)
    server.start_background()
    try:
        driver.get(server.url)
        wait(driver, "return window.motesViewer && window.motesViewer.ready")
        driver.execute_script(
            "const s = window.motesViewer; s.speed = 4; s.size = arguments[0];"
            "if (arguments[1]) s.target = [1e6, 1e6, 1e6];"
            "document.getElementById('play').click();", size, away)
        wait(driver, "return window.motesViewer.frame >= 3")
        start_frame = driver.execute_script("return window.motesViewer.frame")
        start = time.perf_counter()
        wait(driver, f"return window.motesViewer.frame >= {frames - 2}")
        elapsed = time.perf_counter() - start
        end_frame = driver.execute_script("return window.motesViewer.frame")
        return (end_frame - start_frame) / elapsed
    finally:
        server.shutdown()
        server.server_close()


def opening(driver: webdriver.Chrome, out: Path) -> float:
    """Seconds from navigation until the page is ready with frame 0 drawn."""
    server = ViewerServer(out)
    server.start_background()
    try:
        start = time.perf_counter()
        driver.get(server.url)
        wait(driver, "return window.motesViewer && window.motesViewer.ready")
        return time.perf_counter() - start
    finally:
        server.shutdown()
        server.server_close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--large", type=int, default=1_000_000)
    parser.add_argument("--medium", type=int, nargs="+", default=[100_000, 10_000])
    parser.add_argument("--large-frames", type=int, default=500)
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--size", type=float, default=1.0, help="point size factor")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--gl", choices=sorted(GL_FLAGS), nargs="+", default=sorted(GL_FLAGS),
                        help="software WebGL2: Mesa's llvmpipe (through ANGLE's EGL back end) "
                             "and/or SwiftShader")
    args = parser.parse_args()
    root = Path(tempfile.mkdtemp(prefix="motes-bench-view-"))
    try:
        large = make_run(root, args.large, 4)
        pad_frames(large, args.large_frames)
        medium = {n: make_run(root, n, args.frames) for n in args.medium}
        for gl in args.gl:
            driver = browser(gl)
            try:
                first, *opened = [opening(driver, large) for _ in range(args.repeats + 1)]
                times = " ".join(f"{t:.2f}" for t in opened)
                print(f"{gl}: {args.large} particles × {args.large_frames} frames: page "
                      f"ready with frame 0 drawn in {statistics.median(opened):.2f} s (median "
                      f"of {args.repeats}: {times}; the browser's first opening {first:.2f} s)")
                for n, out in medium.items():
                    for away in (False, True):
                        rates = [playback(driver, out, args.frames, args.size, away)
                                 for _ in range(args.repeats)]
                        what = "page only (camera turned away)" if away else "drawn"
                        print(f"{gl}: {n} particles, {what}: playback "
                              f"{statistics.median(rates):.1f} frames/s (median; "
                              f"{' '.join(f'{r:.1f}' for r in rates)})")
            finally:
                driver.quit()
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
