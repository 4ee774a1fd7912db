"""The horizon lab page in real Chromium against a live uvicorn: it opens on a preview without running,
a run's progress, its result, Cancel (after a reload too), a new run in place of the earlier one, a photo."""

import math
import re
from pathlib import Path

import cv2
import pytest

from app.models.camera import PinholeCamera
from app.services.lab.core import LabPlan, render
from tests.browser.helpers import wait_for_plots

pytestmark = pytest.mark.browser

FC220 = PinholeCamera("DJI FC220", 6.16, 4.62, 4000, 3000, 5.0)


def _image_loaded(page, selector: str) -> bool:
    return page.evaluate(
        "s => { const img = document.querySelector(s); return !!img && img.complete && img.naturalWidth > 0; }", selector
    )


def _job_requests(page) -> list[str]:
    seen = []
    page.on("request", lambda r: seen.append(f"{r.method} {r.url}") if "/lab/jobs" in r.url or "/lab/results" in r.url else None)
    return seen


def _run(page) -> None:
    page.click("[data-run]")


def _job_status(live_server, page, job_id: str) -> dict:
    return page.evaluate("url => fetch(url).then(r => r.json())", f"{live_server}/api/v1/lab/jobs/{job_id}")


def test_the_page_opens_on_a_preview_without_running_and_runs_when_asked(live_server, page):
    requests = _job_requests(page)
    page.goto(live_server + "/lab?n=60&scale=0.1&seed=10")
    page.wait_for_function("() => document.querySelector('#lab-preview-image')?.complete")
    assert _image_loaded(page, "#lab-preview-image") and page.locator("#lab-preview").is_visible()
    assert "Not run yet" in page.locator("#lab-preview").inner_text()
    page.wait_for_timeout(1500)  # a job started by the page itself would have been asked for by now
    assert requests == [] and page.locator("#lab-progress").count() == 0
    _run(page)
    page.locator("#lab-progress").wait_for()
    assert any(r.startswith("POST") and r.endswith("/lab/jobs") for r in requests)
    page.click("#lab-cancel")
    page.locator("#lab-job[data-job-status=cancelled], [data-key=cancelled]").first.wait_for(timeout=60_000)
    assert page.problems == []


def test_a_second_run_cancels_the_first_instead_of_queueing_behind_it(live_server, page):
    page.goto(live_server + "/lab?n=2000&scale=0.1&seed=14")
    _run(page)
    page.locator("#lab-job[data-job-token]").wait_for()
    first = page.locator("#lab-job").get_attribute("data-job-id")
    _run(page)
    other_job = "first => { const j = document.querySelector('#lab-job[data-job-token]'); return j && j.dataset.jobId != first; }"
    page.wait_for_function(other_job, arg=first)
    second = page.locator("#lab-job").get_attribute("data-job-id")
    page.wait_for_function("() => Number(document.querySelector('#lab-progress')?.value || 0) > 0", timeout=60_000)
    first_now, second_now = _job_status(live_server, page, first), _job_status(live_server, page, second)
    assert first_now["cancel_requested"] and first_now["status"] in ("running", "cancelled")
    assert second_now["status"] == "running" and not second_now["cancel_requested"] and second_now["done"] > 0
    assert page.locator("#lab-cancel").is_visible()
    page.click("#lab-cancel")
    page.locator("[data-key=cancelled]").wait_for(timeout=60_000)
    assert page.problems == []


def test_after_a_reload_the_page_can_still_cancel_its_job(live_server, page):
    page.goto(live_server + "/lab?n=2000&scale=0.1&seed=15")
    _run(page)
    page.locator("#lab-job[data-job-token]").wait_for()
    job_id = page.locator("#lab-job").get_attribute("data-job-id")
    page.reload()
    page.locator(f"#lab-job[data-job-id='{job_id}'] #lab-cancel").wait_for(timeout=30_000)
    page.click("#lab-cancel")
    page.locator("[data-key=cancelled]").wait_for(timeout=60_000)
    assert _job_status(live_server, page, job_id)["status"] == "cancelled"
    assert page.problems == []


def test_a_background_run_shows_its_progress_then_the_result_and_the_overlay(live_server, page):
    # 60 images at a tenth of the FC220's pixels: more than a run answered at once, so a job
    page.goto(live_server + "/lab?n=60&scale=0.1&seed=11")
    _run(page)
    page.locator("#lab-progress").wait_for()
    assert page.locator("#lab-cancel").is_visible()
    page.locator("#lab-methods").wait_for(timeout=120_000)
    page.wait_for_function(
        "() => { const i = document.querySelector('#lab-overlay'); return i && i.complete && i.naturalWidth > 0; }"
    )
    assert _image_loaded(page, "#lab-overlay")
    assert page.locator("#lab-progress").count() == 0
    assert page.locator("#lab-methods tr[data-method]").count() == 4
    line_fit = float(page.locator("[data-key=std_line_fit] .angle").get_attribute("data-deg"))
    two_point = float(page.locator("[data-key=std_two_point] .angle").get_attribute("data-deg"))
    assert 0 < line_fit < two_point
    assert "eq. (3)" in page.locator("[data-key=findings]").inner_text()
    wait_for_plots(page, minimum=6)
    assert "seed=11" in page.url
    assert page.problems == []


def test_cancel_stops_a_job(live_server, page):
    page.goto(live_server + "/lab?n=2000&scale=0.1&seed=12")
    _run(page)
    page.locator("#lab-progress").wait_for()
    page.wait_for_function("() => Number(document.querySelector('#lab-progress')?.value || 0) > 0", timeout=60_000)
    page.click("#lab-cancel")
    page.locator("[data-key=cancelled]").wait_for(timeout=60_000)
    done = int(re.search(r"the (\d+) of 2000 images", page.locator("[data-key=cancelled]").inner_text()).group(1))
    assert 0 < done < 2000
    assert page.locator("#lab-progress").count() == 0
    assert page.problems == []


def test_a_photo_upload_draws_the_horizon_found(live_server, page, tmp_path):
    shot = render(LabPlan(camera=FC220, height_m=10.0, roll_deg=3.0, scale=0.1, jpeg_quality=90), seed=4)
    photo = tmp_path / "horizon.jpg"
    photo.write_bytes(shot.jpeg)
    page.goto(live_server + "/lab?n=20&scale=0.1&height_m=10")
    page.locator("#lab-preview").wait_for()
    page.set_input_files("#f-photo-file", str(photo))
    page.click("#photo-form button[type=submit]")
    page.locator("#photo-overlay").wait_for()
    page.wait_for_function("() => document.querySelector('#photo-overlay').naturalWidth > 0")
    roll = float(page.locator("[data-key=photo_roll_deg] .angle").get_attribute("data-deg"))
    assert roll == pytest.approx(3.0, abs=0.05)
    assert page.problems == []


def test_running_a_changed_plan_from_the_form_starts_its_job_in_the_same_page(live_server, page):
    page.goto(live_server + "/lab?n=20&scale=0.1&seed=13")
    _run(page)
    page.locator("#lab-methods").wait_for()
    page.evaluate("window.__marker = 'same-document'")
    page.fill("#f-n", "60")
    page.uncheck("[data-method=robust]")
    page.click("[data-run]")
    page.locator("#lab-progress").wait_for()
    page.wait_for_function(
        "() => document.querySelector('#lab-methods caption')?.innerText.includes('over 60 images')", timeout=120_000
    )
    assert page.locator("#lab-methods tr[data-method]").count() == 3
    assert page.evaluate("window.__marker") == "same-document"
    assert "n=60" in page.url and "methods=two_point%2Cline_fit%2Ccurve_fit" in page.url
    assert page.problems == []


SHORE_PHOTOS = Path("/work/shared/horizon-photos")
# the shore camera of the shared photos (1280 x 720, square pixels), as a custom camera in the plan's URL
SHORE_PLAN = (
    "/lab?n=20&scale=0.1&camera=custom&custom_name=Shore+camera&custom_sensor_width_mm=5.6&custom_sensor_height_mm=3.15"
    "&custom_image_width_px=1280&custom_image_height_px=720&custom_focal_length_mm=4"
)


def _choose_photo(page, live_server, photo) -> None:
    """The lab page of the shore camera's plan, with ``photo`` chosen in its upload form."""
    page.goto(live_server + SHORE_PLAN)
    page.locator("#lab-preview").wait_for()
    page.set_input_files("#f-photo-file", str(photo))


def _number(text: str) -> float:
    return float(re.search(r"-?\d+(\.\d+)?", text.replace("−", "-")).group(0))


@pytest.mark.skipif(not SHORE_PHOTOS.is_dir(), reason="the shared photos are not on this machine")
def test_a_shared_sea_photo_shows_its_horizon_and_what_the_line_rests_on(live_server, page, tmp_path):
    _choose_photo(page, live_server, SHORE_PHOTOS / "shore_v7.jpeg")
    # the sky-sea detector is offered and chosen by default
    assert page.locator("#f-photo-method").input_value() == "sea_sky"
    page.click("#photo-form button[type=submit]")
    page.locator("#photo-overlay").wait_for()
    page.wait_for_function("() => document.querySelector('#photo-overlay').naturalWidth > 0")
    # the annotated horizon of v7 runs from row 276 at column 100 to 254.5 at column 1180: roll atan(21.5 / 1080)
    roll = float(page.locator("[data-key=photo_roll_deg] .angle").get_attribute("data-deg"))
    assert roll == pytest.approx(math.degrees(math.atan(21.5 / 1080)), abs=0.15)
    figures = {
        key: page.locator(f"[data-key={key}]")
        for key in (
            "photo_n_inliers",
            "photo_inlier_fraction",
            "photo_open_sea_px",
            "photo_open_span",
            "photo_residual_rms_px",
            "photo_residual_parts",
            "photo_sigma_roll_deg",
            "photo_sigma_roll_correlated_deg",
            "photo_sigma_pitch_deg",
            "photo_sigma_pitch_correlated_deg",
            "photo_separation",
            "photo_method",
        )
    }
    for key, locator in figures.items():
        assert locator.is_visible(), key
    assert 640 <= _number(figures["photo_n_inliers"].inner_text()) <= 1280
    assert "of 1280" in figures["photo_n_inliers"].inner_text()
    assert "at least 50 %" in figures["photo_inlier_fraction"].inner_text()
    first, last = (float(v) for v in re.findall(r"\d+", figures["photo_open_sea_px"].inner_text())[:2])
    assert last - first >= 0.6 * 1279
    assert 0 < _number(figures["photo_residual_rms_px"].inner_text()) <= 2.0
    sigma = float(figures["photo_sigma_roll_deg"].locator(".angle").first.get_attribute("data-deg"))
    correlated = float(figures["photo_sigma_roll_correlated_deg"].locator(".angle").get_attribute("data-deg"))
    assert 0 < correlated <= sigma < 0.5
    assert "Sky-sea boundary" in figures["photo_method"].inner_text()
    # a clean horizon: no systematic for glitter
    assert page.locator("[data-key=photo_glitter]").count() == 0
    page.locator("#photo").screenshot(path=str(tmp_path / "photo-found.png"))
    assert page.problems == []


@pytest.mark.skipif(not SHORE_PHOTOS.is_dir(), reason="the shared photos are not on this machine")
def test_a_photo_with_glitter_up_to_the_horizon_shows_what_the_glitter_adds_to_sigma(live_server, page):
    _choose_photo(page, live_server, SHORE_PHOTOS / "shore_v23.jpeg")
    page.click("#photo-form button[type=submit]")
    page.locator("#photo-overlay").wait_for()
    glitter = page.locator("[data-key=photo_glitter]")
    assert glitter.is_visible()
    assert "Glitter up to the horizon" in glitter.inner_text() and "clean horizon" in glitter.inner_text()
    added = float(glitter.locator(".angle").first.get_attribute("data-deg"))
    sigma = float(page.locator("[data-key=photo_sigma_roll_deg] .angle").first.get_attribute("data-deg"))
    assert added == pytest.approx(0.17) and added <= sigma < 0.2
    assert page.problems == []


@pytest.mark.skipif(not SHORE_PHOTOS.is_dir(), reason="the shared photos are not on this machine")
def test_a_photo_without_sky_is_refused_with_its_reason_on_the_page(live_server, page, tmp_path):
    # the sea and the beach of a shared photo, with no sky: the reason the line is refused is shown
    image = cv2.imread(str(SHORE_PHOTOS / "shore_v7.jpeg"))
    photo = tmp_path / "sea-only.jpg"
    cv2.imwrite(str(photo), cv2.resize(image[380:], (1280, 720)))
    _choose_photo(page, live_server, photo)
    page.click("#photo-form button[type=submit]")
    reason = page.locator("[data-key=photo_refusal]")
    reason.wait_for()
    assert reason.is_visible()
    assert "sky above and sea below" in reason.inner_text()
    assert "No horizon measured" in page.locator("[data-key=photo_error]").inner_text()
    assert page.locator("#photo-overlay").count() == 0
    page.locator("#photo").screenshot(path=str(tmp_path / "photo-refused.png"))
    assert page.problems == []


@pytest.mark.skipif(not SHORE_PHOTOS.is_dir(), reason="the shared photos are not on this machine")
def test_a_photo_is_measured_with_the_lens_distortion_given_on_the_page(live_server, page):
    # the shore camera's plumb-line k1 (bench/horizon_photos.json) straightens the bowed horizon
    _choose_photo(page, live_server, SHORE_PHOTOS / "shore_v7.jpeg")
    page.click(".photo-distortion summary")
    page.fill("#f-photo-k1", "0.054")
    page.click("#photo-form button[type=submit]")
    page.locator("#photo-overlay").wait_for()
    rms = _number(page.locator("[data-key=photo_residual_rms_px]").inner_text())
    # 0.85 px about a straight line without it, the lens's bow included
    assert 0 < rms < 0.7
    assert page.problems == []
