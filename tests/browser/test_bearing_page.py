"""The horizontal-angle page in real Chromium against a live uvicorn: what a person sees."""

import re

import pytest

from tests.browser.helpers import drawn_marker, wait_for_plots

pytestmark = pytest.mark.browser

PLOTS = ["plan_view", "fix_ellipse", "heading_sweep", "track", "focal_length", "resolution", "accuracy_map", "mean_error_x1x2"]


def _key(page, name: str) -> str:
    return page.locator(f"[data-key={name}]").inner_text()


def test_default_plan_shows_numbers_and_every_plot(live_server, page):
    page.goto(live_server + "/bearing")
    wait_for_plots(page)
    assert _key(page, "alpha_deg") == "41.112°"  # 2 atan(750 / 2000)
    assert _key(page, "fov_h_deg") == "57.09°"  # 54.4 mm matrix at 50 mm
    assert _key(page, "m_alpha_deg") == "0.0109°"
    assert "-8.0° … 8.0°" in _key(page, "band_deg")
    drawn = page.eval_on_selector_all("[data-plot]", "els => els.map(e => e.dataset.plot)")
    assert drawn == PLOTS
    assert page.locator("[data-plot=accuracy_map] .hm, [data-plot=accuracy_map] .heatmaplayer image").count() >= 1
    assert page.locator("[data-plot=heading_sweep] .scatterlayer .trace").count() >= 3
    assert "IHO S-44 angle 0.5°" in page.locator("[data-plot=heading_sweep]").inner_text()
    assert "Heading θ [deg]" in page.locator("[data-plot=heading_sweep]").inner_text()
    assert page.locator(".recommendations li").count() >= 4
    assert page.problems == []


def test_heading_and_focal_length_update_without_reload(live_server, page):
    page.goto(live_server + "/bearing")
    wait_for_plots(page)
    page.evaluate("window.__marker = 'same-document'")
    before = _key(page, "m_alpha_deg")
    page.fill("#f-heading_deg", "-7.9")
    page.wait_for_function("t => document.querySelector('[data-key=m_alpha_deg]').innerText !== t", arg=before)
    assert _key(page, "m_alpha_deg") == "0.0108°"  # one mark near the matrix edge: below the centred 0.0109°
    assert "heading_deg=-7.9" in page.url
    page.fill("#f-focal_length_mm", "40")  # below the catalog's 50-500 mm
    page.locator("#err-focal_length_mm").wait_for(state="visible")
    assert "50-500" in page.locator("#err-focal_length_mm").inner_text()
    marker = drawn_marker(page)  # the drawn plots stay until they are redrawn: wait for the redraw
    page.fill("#f-focal_length_mm", "55")
    page.wait_for_function("() => document.querySelector('[data-key=fov_h_deg]').innerText === '52.63°'")
    wait_for_plots(page, after=marker)
    assert "f = 55 mm" in page.locator("[data-plot=resolution]").inner_text()
    assert page.evaluate("window.__marker") == "same-document"
    assert page.problems == []


def test_clicking_the_plan_view_moves_the_camera(live_server, page):
    page.goto(live_server + "/bearing")
    wait_for_plots(page)
    before = _key(page, "m_alpha_deg")
    area = page.locator("[data-plot=plan_view] .nsewdrag").first
    area.scroll_into_view_if_needed()
    box = area.bounding_box()
    page.mouse.click(box["x"] + 0.5 * box["width"], box["y"] + 0.8 * box["height"])
    page.wait_for_function("() => location.search.includes('observer_y_m=')")
    y = float(page.locator("#f-observer_y_m").input_value())
    assert y < -500  # the lower part of the plan lies south of the marks' line
    page.wait_for_function("t => document.querySelector('[data-key=m_alpha_deg]').innerText !== t", arg=before)
    assert page.problems == []


def test_reloading_the_url_reproduces_the_plan(live_server, page):
    page.goto(live_server + "/bearing")
    wait_for_plots(page)
    drms = _key(page, "drms_m")
    page.fill("#f-z3_x_m", "2600")
    page.fill("#f-heading_deg", "4")
    page.wait_for_function("() => location.search.includes('z3_x_m=2600') && location.search.includes('heading_deg=4')")
    page.wait_for_function("t => document.querySelector('[data-key=drms_m]').innerText !== t", arg=drms)
    shown = {k: _key(page, k) for k in ("m_alpha_deg", "drms_m", "best_heading_deg")}
    page.goto(page.url)
    wait_for_plots(page)
    assert page.locator("#f-z3_x_m").input_value() == "2600"
    assert {k: _key(page, k) for k in shown} == shown
    assert page.problems == []


def test_bad_input_shows_message_beside_field(live_server, page):
    page.goto(live_server + "/bearing")
    wait_for_plots(page)
    page.fill("#f-z2_x_m", "-750")  # Z2 onto Z1
    msg = page.locator("#err-z2_x_m")
    msg.wait_for(state="visible")
    assert re.search(r"coincide", msg.inner_text())
    assert page.locator("[data-key=alpha_deg]").is_visible()  # the last good results stay
    page.locator("details.advanced summary").click()
    page.fill("#f-map_points", "5000")
    page.locator("#err-map_points").wait_for(state="visible")
    assert "300" in page.locator("#err-map_points").inner_text()
    assert page.problems == []


def test_a_fixed_lens_camera_brings_its_own_focal_length_and_no_other_is_advised(live_server, page):
    page.goto(live_server + "/bearing?focal_length_mm=50")
    wait_for_plots(page)
    marker = drawn_marker(page)
    page.select_option("#f-camera", "sony-ilce-7rm2")
    page.wait_for_function(
        "() => document.querySelector('[data-key=fov_h_deg]') "
        "&& !document.querySelector('[data-key=fov_h_deg]').innerText.startsWith('57.09')"
    )
    wait_for_plots(page, after=marker)
    assert page.locator("#f-focal_length_mm").input_value() == ""
    assert _key(page, "fov_h_deg").startswith("54.")  # 35.9 mm matrix at the Samyang's 35 mm
    advice = page.locator("main").inner_text()
    assert "Fixed lens at 35 mm" in advice
    assert "Smallest m_α over the focal lengths" not in advice
    assert page.problems == []
