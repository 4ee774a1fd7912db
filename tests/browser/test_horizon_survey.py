"""The Survey impact section of the horizon page in real Chromium: what a survey engineer sees."""

import re

import httpx
import pytest

from tests.browser.helpers import drawn_marker, wait_for_plots

pytestmark = pytest.mark.browser

SURVEY_PLOTS = ("survey_tvu_depth", "survey_thu_depth", "survey_sensors")


def _survey(page, name: str) -> str:
    return page.locator(f"[data-survey={name}]").inner_text()


def _metres(text: str) -> float:
    return float(re.match(r"([0-9.]+) m", text).group(1))


def test_default_plan_shows_the_survey_section(live_server, page):
    page.goto(live_server + "/horizon")
    wait_for_plots(page)
    section = page.locator("#survey-impact")
    assert section.locator("h2").inner_text() == "Survey impact"
    # FC350 at 14 mm, m_beta at beta = 5 deg; D = 20 m, theta = 45 deg: TVU = 1.96 * 20 * m_beta [rad]
    sigma = float(_survey(page, "sigma_deg").rstrip("°"))
    assert _metres(_survey(page, "tvu_attitude_m")) == pytest.approx(1.96 * 20 * sigma * 3.14159265 / 180, rel=0.01)
    assert _survey(page, "depth_m") == "20 m"
    rows = section.locator("table.survey-orders tbody tr")
    assert rows.count() == 5
    assert section.locator("tr.selected[data-order='1a']").count() == 1
    assert "Order 1a" in section.locator("tr.selected[data-order='1a']").inner_text()
    sensors = section.locator("table.survey-sensors tbody tr")
    assert sensors.count() == 7 and "SBG Ekinox" in section.locator("table.survey-sensors").inner_text()
    for pid in SURVEY_PLOTS:
        plot = section.locator(f"[data-plot={pid}]")
        assert plot.count() == 1  # drawn once, in this section, not in the main grid too
        assert plot.locator(".trace").count() >= 3
    assert section.locator("[data-plot=survey_sensors] .barlayer .trace").count() == 2
    assert "Depth D [m]" in section.locator("[data-plot=survey_tvu_depth]").inner_text()
    assert page.problems == []


def test_changing_depth_and_order_updates_the_section(live_server, page):
    page.goto(live_server + "/horizon")
    wait_for_plots(page)
    before = _metres(_survey(page, "tvu_attitude_m"))
    bars = "() => document.querySelector('[data-plot=survey_sensors]').data[0].y"
    before_bars = page.evaluate(bars)
    # the drawn plots stay on the page until they are redrawn: wait for the redraw, not for plots
    marker = drawn_marker(page)
    page.fill("#f-depth_m", "60")
    page.wait_for_function("() => document.querySelector('[data-survey=depth_m]').innerText === '60 m'")
    wait_for_plots(page, after=marker)
    after = _metres(_survey(page, "tvu_attitude_m"))
    assert after == pytest.approx(3 * before, rel=0.01)  # linear in depth
    # the drawn TVU-share bars grew, to the JSON twin's numbers, and the captions name the new depth
    drawn = page.evaluate(bars)
    assert all(a > b for a, b in zip(drawn, before_bars))
    twin = httpx.get(live_server + "/horizon.json?depth_m=60").json()["survey"]["sensors"]
    # plot values carry 7 significant digits of the plot's largest value (app.schemas.plots.plot_values)
    largest = max(s["tvu_share_pct"] for s in twin)
    assert sorted(drawn) == pytest.approx(sorted(s["tvu_share_pct"] for s in twin), abs=1e-6 * largest)
    assert "D = 60 m" in page.locator("#card-survey_sensors figcaption").inner_text()
    assert "depth_m=60" in page.url

    page.select_option("#f-survey_order", "exclusive")
    page.wait_for_selector("#survey-impact tr.selected[data-order='exclusive']")
    assert "survey_order=exclusive" in page.url
    assert page.problems == []


def test_bad_beam_angle_shows_message_beside_field(live_server, page):
    page.goto(live_server + "/horizon")
    wait_for_plots(page)
    page.fill("#f-beam_angle_deg", "95")
    msg = page.locator("#err-beam_angle_deg")
    msg.wait_for(state="visible")
    assert "90" in msg.inner_text()
    assert page.locator("#survey-impact").is_visible()  # the last good results stay
    assert page.problems == []
