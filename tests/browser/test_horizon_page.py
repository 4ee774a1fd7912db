"""The horizon page in real Chromium against a live uvicorn: what a person sees."""

import re

import pytest

from tests.browser.helpers import drawn_marker, wait_for_plots

pytestmark = pytest.mark.browser


def _key(page, name: str) -> str:
    return page.locator(f"[data-key={name}]").inner_text()


def test_default_plan_shows_numbers_and_plots(live_server, page):
    page.goto(live_server + "/horizon")
    wait_for_plots(page)
    assert _key(page, "fov_h_deg") == "24.81°"  # FC350 at 14 mm, Naus 2019 Table 2
    assert page.locator("[data-plot]").count() >= 12
    # every plot has real traces drawn, with axis titles
    assert page.locator("[data-plot=real_resolution] .scatterlayer .trace").count() >= 4
    assert "Camera height h [m]" in page.locator("[data-plot=real_resolution]").inner_text()
    assert page.problems == []


def test_changing_camera_and_sea_state_updates_without_reload(live_server, page):
    page.goto(live_server + "/horizon")
    wait_for_plots(page)
    page.evaluate("window.__marker = 'same-document'")
    before_threshold = _key(page, "threshold_height_m")
    before_title = page.locator("[data-plot=real_resolution] .gtitle").text_content()

    marker = drawn_marker(page)  # the drawn plots stay until they are redrawn: wait for the redraw
    page.select_option("#f-sea_state", "2")
    page.wait_for_function("t => document.querySelector('[data-key=threshold_height_m]').innerText !== t", arg=before_threshold)
    wait_for_plots(page, after=marker)
    assert page.locator("[data-plot=real_resolution] .gtitle").text_content() != before_title

    page.select_option("#f-camera", "sony-ilce-7rm2")
    page.wait_for_function("() => document.querySelector('[data-key=fov_h_deg]').innerText === '54.30°'")
    assert _key(page, "r_beta_deg") == "0.0081°"  # Table 2
    assert page.evaluate("window.__marker") == "same-document"
    assert "camera=sony-ilce-7rm2" in page.url and "sea_state=2" in page.url
    assert page.problems == []


def test_reloading_the_url_reproduces_the_plan(live_server, page):
    page.goto(live_server + "/horizon")
    wait_for_plots(page)
    page.select_option("#f-camera", "dji-fc550raw")
    page.fill("#f-beta_deg", "10")
    page.wait_for_function("() => location.search.includes('beta_deg=10') && location.search.includes('dji-fc550raw')")
    shown = _key(page, "m_beta_deg")
    url = page.url
    page.goto(url)
    wait_for_plots(page)
    assert page.locator("#f-camera").input_value() == "dji-fc550raw"
    assert page.locator("#f-beta_deg").input_value() == "10"
    assert _key(page, "m_beta_deg") == shown
    assert page.problems == []


def test_bad_input_shows_message_beside_field(live_server, page):
    page.goto(live_server + "/horizon")
    wait_for_plots(page)
    page.fill("#f-height_max_m", "20000")
    msg = page.locator("#err-height_max_m")
    msg.wait_for(state="visible")
    assert re.search(r"10000", msg.inner_text())
    # the last good results stay on screen
    assert page.locator("[data-key=fov_h_deg]").is_visible()
    assert page.problems == []


def test_custom_camera_inline(live_server, page):
    page.goto(
        live_server + "/horizon?camera=custom&custom_sensor_width_mm=6.16&custom_sensor_height_mm=4.62"
        "&custom_image_width_px=4000&custom_image_height_px=3000&custom_focal_length_mm=5&custom_name=Probe"
    )
    wait_for_plots(page)
    assert page.locator("[data-custom-camera]").is_visible()
    assert _key(page, "fov_h_deg") == "63.27°"  # same matrix as the FC220
    assert "Probe" in page.locator(".result-head h2").inner_text()
