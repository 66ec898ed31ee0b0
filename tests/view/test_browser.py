"""The viewer page in a real headless browser (Debian's chromium through selenium).

Skipped, saying why, where chromium, chromedriver or selenium is missing.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from tests.headless import (
    canvas_pixels,
    chromium,
    console_errors,
    drawn,
    require_chromium,
    wait_for,
)

require_chromium()


@pytest.fixture
def browser():
    yield from chromium()


def _choose_field(driver, name: str) -> None:
    driver.execute_script(f"""
        const f = document.getElementById('field'); f.value = '{name}';
        f.dispatchEvent(new Event('change'));""")


def test_page_draws_moves_with_the_timeline_and_colours_by_field(browser, viewer, tmp_path):
    browser.get(viewer.url)
    wait_for(browser, "return window.motesViewer && window.motesViewer.ready")
    assert console_errors(browser) == []
    first = canvas_pixels(browser)
    assert drawn(first).sum() > 200  # particles on the canvas

    browser.execute_script("""
        const s = document.getElementById('frame'); s.value = 12;
        s.dispatchEvent(new Event('input'));""")
    wait_for(browser,
             "return window.motesViewer.frame === 12 && window.motesViewer.data.index === 12")
    time.sleep(0.2)
    later = canvas_pixels(browser)
    assert (drawn(first) ^ drawn(later)).sum() > 50  # the particles moved

    _choose_field(browser, "speed")
    wait_for(browser, "return window.motesViewer.data.channels === 1")
    time.sleep(0.2)
    recoloured = canvas_pixels(browser)
    mask = drawn(later) & drawn(recoloured)
    assert mask.sum() > 100
    difference = np.abs(later.astype(int) - recoloured.astype(int))[mask].mean()
    assert difference > 10  # same particles, other colours
    browser.save_screenshot(str(tmp_path / "viewer.png"))
    assert console_errors(browser) == []


def test_each_model_toggles_on_and_off_and_colours_by_its_own_fields(browser, porous_viewer):
    browser.get(porous_viewer.url)
    wait_for(browser, "return window.motesViewer && window.motesViewer.ready")
    # Frame 0 of the sponge scene: no water yet, only the porous body's samples.
    assert browser.execute_script("return window.motesViewer.shown.porous.n") > 100
    both = drawn(canvas_pixels(browser))
    toggle = "document.querySelector('[data-model=porous]').click()"
    browser.execute_script(toggle)
    time.sleep(0.2)
    without = drawn(canvas_pixels(browser))
    assert both.sum() - without.sum() > 1000  # the sponge is gone (the tank stays)
    browser.execute_script(toggle)
    time.sleep(0.2)
    assert (drawn(canvas_pixels(browser)) ^ both).sum() == 0  # and back
    dry = canvas_pixels(browser)
    _choose_field(browser, "water")  # the particles have no such field and keep theirs
    wait_for(browser, "return window.motesViewer.shown.porous.field === 'water'")
    time.sleep(0.2)
    recoloured = canvas_pixels(browser)
    assert np.abs(dry.astype(int) - recoloured.astype(int))[both].mean() > 10
    assert console_errors(browser) == []


def test_a_run_still_being_written_is_followed_live(browser, growing_viewer, growing_run):
    browser.get(growing_viewer.url)
    wait_for(browser, "return window.motesViewer && window.motesViewer.ready")
    assert browser.execute_script("return document.getElementById('frame').max") == "0"
    first = canvas_pixels(browser)
    for _ in range(5):
        growing_run.add_frame()
    # The page re-reads the frame count every 2 s; the timeline grows and reaches the end.
    wait_for(browser, "return document.getElementById('frame').max === '5'", timeout=10)
    browser.find_element("id", "play").click()
    wait_for(browser, "return window.motesViewer.data.index === 5")
    time.sleep(0.2)
    assert (drawn(first) ^ drawn(canvas_pixels(browser))).sum() > 50  # the cloud moved along x
    # The status counts the frame on screen, not the first: 400 + 5 × 100 born.
    status = browser.execute_script("return document.getElementById('status').textContent")
    assert status == "900 particles, 6 frames"
    assert console_errors(browser) == []


def test_keys_step_through_the_timeline(browser, viewer):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    browser.get(viewer.url)
    wait_for(browser, "return window.motesViewer && window.motesViewer.ready")
    keys = ActionChains(browser)
    keys.send_keys(Keys.ARROW_RIGHT).send_keys(Keys.ARROW_RIGHT).perform()
    wait_for(browser, "return window.motesViewer.data.index === 2")
    keys.send_keys(Keys.END).perform()
    wait_for(browser, "return window.motesViewer.data.index === 12")
    keys.send_keys(Keys.ARROW_LEFT).perform()
    wait_for(browser, "return window.motesViewer.data.index === 11")
    keys.send_keys(Keys.HOME).perform()
    wait_for(browser, "return window.motesViewer.data.index === 0")


def test_the_fluid_surface_is_a_model_that_toggles(browser, fluid_viewer):
    browser.get(fluid_viewer.url)
    wait_for(browser, "return window.motesViewer && window.motesViewer.ready")
    wait_for(browser, "return window.motesViewer.shown.surface !== undefined")
    assert browser.execute_script("return window.motesViewer.shown.surface.triangles") > 100
    browser.execute_script("document.querySelector('[data-model=particles]').click()")
    time.sleep(0.2)
    water = drawn(canvas_pixels(browser))
    browser.execute_script("document.querySelector('[data-model=surface]').click()")
    time.sleep(0.2)
    nothing = drawn(canvas_pixels(browser))  # only the tank's edges are left
    assert water.sum() - nothing.sum() > 2000
    assert console_errors(browser) == []
