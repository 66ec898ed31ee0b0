"""The viewer page in a real headless browser (Debian's chromium through selenium).

Skipped, saying why, where chromium, chromedriver or selenium is missing.
"""

from __future__ import annotations

import base64
import io
import shutil
import time

import numpy as np
import pytest

selenium = pytest.importorskip("selenium", reason="selenium is not installed")
if shutil.which("chromium") is None or shutil.which("chromedriver") is None:
    pytest.skip("headless browser tests need Debian's chromium and chromium-driver "
                "(apt-get install chromium chromium-driver)", allow_module_level=True)

from selenium import webdriver  # noqa: E402
from selenium.common.exceptions import WebDriverException  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402

BACKGROUND = np.array([16, 18, 22])  # clear colour 0.063, 0.071, 0.086


@pytest.fixture
def browser():
    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu-sandbox",
                 "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                 "--window-size=1000,700"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    try:
        driver = webdriver.Chrome(service=Service(shutil.which("chromedriver")),
                                  options=options)
    except WebDriverException as error:  # a broken install (e.g. an interrupted apt-get)
        pytest.skip(f"chromium did not start: {str(error).splitlines()[0]}")
    yield driver
    driver.quit()


def _wait(driver, script, timeout=30.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if driver.execute_script(script):
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for: {script}")


def _canvas(driver) -> np.ndarray:
    import imageio.v3 as iio

    url = driver.execute_script("return document.getElementById('canvas').toDataURL()")
    return np.asarray(iio.imread(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))))[..., :3]


def _choose_field(driver, name: str) -> None:
    driver.execute_script(f"""
        const f = document.getElementById('field'); f.value = '{name}';
        f.dispatchEvent(new Event('change'));""")


def _console_errors(driver) -> list:
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def _drawn(image: np.ndarray) -> np.ndarray:
    return np.any(np.abs(image.astype(int) - BACKGROUND) > 8, axis=-1)


def test_page_draws_moves_with_the_timeline_and_colours_by_field(browser, viewer, tmp_path):
    browser.get(viewer.url)
    _wait(browser, "return window.motesViewer && window.motesViewer.ready")
    assert _console_errors(browser) == []
    first = _canvas(browser)
    assert _drawn(first).sum() > 200  # particles on the canvas

    browser.execute_script("""
        const s = document.getElementById('frame'); s.value = 12;
        s.dispatchEvent(new Event('input'));""")
    _wait(browser, "return window.motesViewer.frame === 12 && window.motesViewer.data.index === 12")
    time.sleep(0.2)
    later = _canvas(browser)
    assert (_drawn(first) ^ _drawn(later)).sum() > 50  # the particles moved

    _choose_field(browser, "speed")
    _wait(browser, "return window.motesViewer.data.channels === 1")
    time.sleep(0.2)
    recoloured = _canvas(browser)
    mask = _drawn(later) & _drawn(recoloured)
    assert mask.sum() > 100
    difference = np.abs(later.astype(int) - recoloured.astype(int))[mask].mean()
    assert difference > 10  # same particles, other colours
    browser.save_screenshot(str(tmp_path / "viewer.png"))
    assert _console_errors(browser) == []


def test_each_model_toggles_on_and_off_and_colours_by_its_own_fields(browser, porous_viewer):
    browser.get(porous_viewer.url)
    _wait(browser, "return window.motesViewer && window.motesViewer.ready")
    # Frame 0 of the sponge scene: no water yet, only the porous body's samples.
    assert browser.execute_script("return window.motesViewer.shown.porous.n") > 100
    both = _drawn(_canvas(browser))
    toggle = "document.querySelector('[data-model=porous]').click()"
    browser.execute_script(toggle)
    time.sleep(0.2)
    without = _drawn(_canvas(browser))
    assert both.sum() - without.sum() > 1000  # the sponge is gone (the tank stays)
    browser.execute_script(toggle)
    time.sleep(0.2)
    assert (_drawn(_canvas(browser)) ^ both).sum() == 0  # and back
    dry = _canvas(browser)
    _choose_field(browser, "water")  # the particles have no such field and keep theirs
    _wait(browser, "return window.motesViewer.shown.porous.field === 'water'")
    time.sleep(0.2)
    recoloured = _canvas(browser)
    assert np.abs(dry.astype(int) - recoloured.astype(int))[both].mean() > 10
    assert _console_errors(browser) == []


def test_a_run_still_being_written_is_followed_live(browser, growing_viewer, growing_run):
    browser.get(growing_viewer.url)
    _wait(browser, "return window.motesViewer && window.motesViewer.ready")
    assert browser.execute_script("return document.getElementById('frame').max") == "0"
    first = _canvas(browser)
    for _ in range(5):
        growing_run.add_frame()
    # The page re-reads the frame count every 2 s; the timeline grows and reaches the end.
    _wait(browser, "return document.getElementById('frame').max === '5'", timeout=10)
    browser.find_element("id", "play").click()
    _wait(browser, "return window.motesViewer.data.index === 5")
    time.sleep(0.2)
    assert (_drawn(first) ^ _drawn(_canvas(browser))).sum() > 50  # the cloud moved along x
    assert _console_errors(browser) == []


def test_keys_step_through_the_timeline(browser, viewer):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    browser.get(viewer.url)
    _wait(browser, "return window.motesViewer && window.motesViewer.ready")
    keys = ActionChains(browser)
    keys.send_keys(Keys.ARROW_RIGHT).send_keys(Keys.ARROW_RIGHT).perform()
    _wait(browser, "return window.motesViewer.data.index === 2")
    keys.send_keys(Keys.END).perform()
    _wait(browser, "return window.motesViewer.data.index === 12")
    keys.send_keys(Keys.ARROW_LEFT).perform()
    _wait(browser, "return window.motesViewer.data.index === 11")
    keys.send_keys(Keys.HOME).perform()
    _wait(browser, "return window.motesViewer.data.index === 0")


def test_the_fluid_surface_is_a_model_that_toggles(browser, fluid_viewer):
    browser.get(fluid_viewer.url)
    _wait(browser, "return window.motesViewer && window.motesViewer.ready")
    _wait(browser, "return window.motesViewer.shown.surface !== undefined")
    assert browser.execute_script("return window.motesViewer.shown.surface.triangles") > 100
    browser.execute_script("document.querySelector('[data-model=particles]').click()")
    time.sleep(0.2)
    water = _drawn(_canvas(browser))
    browser.execute_script("document.querySelector('[data-model=surface]').click()")
    time.sleep(0.2)
    nothing = _drawn(_canvas(browser))  # only the tank's edges are left
    assert water.sum() - nothing.sum() > 2000
    assert _console_errors(browser) == []
