"""The lab's API: a small run at once, background jobs, the photo measurement, and every bad input refused."""

import io
import math
import re
import struct
import time
import zlib
from pathlib import Path

import cv2
import numpy as np
import pytest
from pypdf import PdfReader

from app.models.camera import PinholeCamera
from app.schemas.lab import LabRequest
from app.services import lab
from app.services.lab.core import LabPlan, render
from app.services.lab.jobs import JobsBusy

API = "/api/v1/lab"
SMALL = {"n": 30, "scale": 0.1}
"""400 x 300 px images of the FC220 (the default camera)."""
CLEAN = {**SMALL, "sea_state": 0, "photon_noise": False, "read_noise_e": 0.0, "seed": 1}
FC220 = PinholeCamera("DJI FC220", 6.16, 4.62, 4000, 3000, 5.0)
AS_RENDERED = {
    "name": "FC220 at a tenth",
    "sensor_width_mm": 6.16,
    "sensor_height_mm": 4.62,
    "image_width_px": 400,
    "image_height_px": 300,
    "focal_length_mm": 5.0,
}


def _run(client, body: dict, query: str = "") -> dict:
    r = client.post(f"{API}/analysis{query}", json=body)
    assert r.status_code == 200, r.text
    return r.json()


def _by_method(result: dict) -> dict:
    return {m["method"]: m for m in result["methods"]}


def _wait_for(client, job_id: str, timeout_s: float = 180.0) -> dict:
    deadline = time.monotonic() + timeout_s
    while True:
        status = client.get(f"{API}/jobs/{job_id}").json()
        if status["status"] in ("done", "cancelled", "failed") or time.monotonic() > deadline:
            return status
        time.sleep(0.2)


# --- a small run -------------------------------------------------------------------------------------


def test_a_clean_small_run_beats_two_points_with_a_line_fit(client):
    out = _run(client, CLEAN)
    methods = _by_method(out)
    assert out["n_done"] == 30 and (out["width_px"], out["height_px"]) == (400, 300)
    assert all(m["n_ok"] == 30 for m in methods.values())
    assert 0 < methods["line_fit"]["std_deg"] < methods["two_point"]["std_deg"]
    assert 0 < methods["curve_fit"]["std_deg"] < methods["two_point"]["std_deg"]
    # unbiased: the mean error within 4 standard errors of zero
    for m in methods.values():
        assert abs(m["bias_deg"]) < 4 * m["std_deg"] / np.sqrt(30)
    # sub-pixel edge points: the paper's one-pixel m_beta is far above what two edge points achieve
    assert methods["two_point"]["std_deg"] < out["analytic_m_beta_deg"]
    assert out["plots"] == [] and out["headline"] and out["findings"]


def test_eq3_and_the_operating_point_are_the_planners_own_for_the_pixels_rendered(client):
    out = _run(client, CLEAN)
    mean_error = client.post("/api/v1/horizon/mean-error", json={"camera": AS_RENDERED, "beta_deg": 2.0}).json()
    assert out["analytic_m_beta_deg"] == pytest.approx(mean_error["m_beta_deg"], rel=1e-9)
    operating = client.post(
        "/api/v1/horizon/operating-point",
        json={"camera": AS_RENDERED, "height_m": 50.0, "wave_height_m": 0.0, "beta_deg": 2.0, "budget": "paper"},
    ).json()  # the renderer draws none of the field terms
    assert out["operating_point_sigma_deg"] == pytest.approx(operating["roll_sigma_deg"], rel=1e-9)


def test_plots_come_with_include_plots(client):
    out = _run(client, CLEAN, "?include=plots")
    ids = {p["id"] for p in out["plots"]}
    assert {"errors_two_point", "errors_line_fit", "sigma_vs_sea", "sigma_vs_height"} <= ids
    histogram = next(p for p in out["plots"] if p["id"] == "errors_line_fit")
    assert sum(histogram["series"][0]["values"]) == 30


def test_the_json_twin_and_the_overlay_of_a_small_plan(client):
    r = client.get("/lab.json?n=30&scale=0.1&sea_state=0&photon_noise=False&read_noise_e=0&seed=1")
    assert r.status_code == 200 and 'rel="alternate"' in r.headers["link"]
    png = client.get("/lab/overlay.png?n=30&scale=0.1&seed=1")
    assert png.status_code == 200 and png.headers["content-type"] == "image/png"
    image = cv2.imdecode(np.frombuffer(png.content, np.uint8), cv2.IMREAD_COLOR)
    assert image.shape[1] == 960
    assert client.get("/lab/overlay.png?scale=7").status_code == 422


def test_the_pdf_report_embeds_the_overlay_picture(client):
    r = client.get("/lab/report.pdf?n=20&scale=0.1&seed=2")
    assert r.status_code == 200 and r.headers["content-type"] == "application/pdf"
    reader = PdfReader(io.BytesIO(r.content))
    pictures = [
        (int(x["/Width"]), int(x["/Height"]))
        for page in reader.pages
        for x in (v.get_object() for v in page.get("/Resources", {}).get("/XObject", {}).values())
        if x.get("/Subtype") == "/Image"
    ]
    assert (960, 720 + 266) in pictures  # the 4:3 frame at 960 px, its magnified ends and legend
    assert "delivers" in "".join(page.extract_text() for page in reader.pages)


# --- bad input -----------------------------------------------------------------------------------------

BAD_PLANS = [
    ({"n": 2001}, "n", "less than or equal to 2000"),
    ({"n": 1}, "n", "greater than or equal to 2"),
    ({"n": 2000, "scale": 1.0}, "n", "at most 83 images"),
    ({"n": 200, "scale": 0.25}, "n", "background job"),
    ({"scale": 0.01}, "scale", "0.05"),
    (
        {
            "scale": 0.6,
            "n": 2,
            "camera": {
                "sensor_width_mm": 36,
                "sensor_height_mm": 24,
                "image_width_px": 12000,
                "image_height_px": 8000,
                "focal_length_mm": 35,
            },
        },
        "scale",
        "at most 0.51",
    ),
    ({"k1": 2}, "k1", "1"),
    ({"p1": 0.1}, "p1", "0.05"),
    ({"roll_deg": 40}, "roll_deg", "30"),
    ({"rotation_deg": 50}, "rotation_deg", "45"),
    ({"pitch_deg": 28, **SMALL}, "pitch_deg", "inside the frame"),
    ({"roll_deg": 30, "rotation_deg": 45, **SMALL}, "roll_deg", "left and right edges"),
    ({"height_m": 0}, "height_m", "0.1"),
    ({"visibility_m": 10}, "visibility_m", "500"),
    ({"jpeg_quality": 5}, "jpeg_quality", "10"),
    ({"psf_sigma_px": -1}, "psf_sigma_px", "0"),
    ({"methods": "hough"}, "methods", "two_point"),
    ({"methods": ["line_fit", "line_fit"]}, "methods", "each detector once"),
    ({"methods": []}, "methods", "at least 1"),
    ({"seed": -1}, "seed", "0"),
    ({"sea_state": 12}, "sea_state", "9"),
    ({"wave_height_m": 30}, "wave_height_m", "14"),
    ({"camera": "no-such-camera"}, "camera", "unknown camera"),
    ({"camera": "dji-fc350", "focal_length_mm": 99}, "focal_length_mm", "zoom range"),
    ({"n": True}, "n", "not true or false"),
    ({"colour": "blue"}, "colour", "Extra inputs"),
]


@pytest.mark.parametrize("body, field, words", BAD_PLANS, ids=[f"{f}-{i}" for i, (_, f, _) in enumerate(BAD_PLANS)])
def test_a_bad_plan_is_a_422_naming_the_field_and_its_bound(client, body, field, words):
    r = client.post(f"{API}/analysis", json=body)
    assert r.status_code == 422, r.text
    detail = r.json()["detail"]
    assert any(field in map(str, d["loc"]) and words in d["msg"] for d in detail), detail


def test_a_job_is_refused_for_a_bad_plan_before_it_exists(client):
    for body, field in (({"n": 2001}, "n"), ({"n": 2000, "scale": 1.0}, "n"), ({"pitch_deg": 28, **SMALL}, "pitch_deg")):
        r = client.post(f"{API}/jobs", json=body)
        assert r.status_code == 422 and r.json()["detail"][0]["loc"][-1] == field


# --- jobs -------------------------------------------------------------------------------------------------


def test_a_job_runs_to_its_result_and_the_same_plan_then_returns_at_once(client):
    plan = {**SMALL, "n": 60, "seed": 31}
    r = client.post(f"{API}/jobs", json=plan)
    assert r.status_code in (200, 202), r.text
    job = r.json()
    assert r.headers["location"] == f"{API}/jobs/{job['id']}" and len(job["id"]) >= 20
    status = _wait_for(client, job["id"])
    assert status["status"] == "done" and status["done"] == status["total"] and status["progress"] == 1.0
    assert status["result"]["n_done"] == 60 and status["result"]["plots"] == []
    again = client.post(f"{API}/jobs?include=plots", json=plan)
    assert again.status_code == 200 and again.json()["status"] == "done" and again.json()["id"] != job["id"]
    assert again.json()["result"]["methods"] == status["result"]["methods"] and again.json()["result"]["plots"]
    # the registry's run and the page now answer the plan from the cache, though it is above their size
    assert client.post(f"{API}/analysis", json=plan).json()["methods"] == status["result"]["methods"]


def test_a_job_can_be_cancelled(client):
    r = client.post(f"{API}/jobs", json={**SMALL, "n": 2000, "seed": 32})
    job_id, token = r.json()["id"], r.json()["cancel_token"]
    # a client that posts the same plan joins the job: it reads it, it cannot cancel it
    joined = client.post(f"{API}/jobs", json={**SMALL, "n": 2000, "seed": 32})
    assert joined.json()["id"] == job_id and joined.json()["cancel_token"] is None and token
    assert client.get(f"{API}/jobs/{job_id}").json()["cancel_token"] is None
    deadline = time.monotonic() + 60
    while client.get(f"{API}/jobs/{job_id}").json()["done"] == 0 and time.monotonic() < deadline:
        time.sleep(0.1)
    for refused in (
        client.delete(f"{API}/jobs/{job_id}"),
        client.delete(f"{API}/jobs/{job_id}", headers={"X-Job-Token": "x" * 32}),
    ):
        assert refused.status_code == 403 and "started" in refused.json()["detail"]
    cancel = client.delete(f"{API}/jobs/{job_id}", headers={"X-Job-Token": token})
    assert cancel.status_code == 200 and cancel.json()["cancel_requested"]
    status = _wait_for(client, job_id)
    assert status["status"] == "cancelled"
    assert 0 < status["result"]["n_done"] < 2000 and status["result"]["cancelled"]


def test_unknown_jobs_are_404(client):
    for method in ("get", "delete"):
        assert getattr(client, method)(f"{API}/jobs/not-a-job").status_code == 404
    assert client.get(f"{API}/jobs/..%2F..%2Fetc%2Fpasswd").status_code == 404


def test_a_full_job_store_is_a_503_with_retry_after(client, monkeypatch):
    def full(catalog, req):
        raise JobsBusy("the lab runs 1 job(s) and 3 wait: try again in a moment", 5)

    monkeypatch.setattr(lab, "start_job", full)
    r = client.post(f"{API}/jobs", json=SMALL)
    assert r.status_code == 503 and r.headers["retry-after"] == "5"
    page = client.post("/lab/jobs", data={"n": "60", "scale": "0.1"})
    assert page.status_code == 200 and page.headers["retry-after"] == "5" and 'data-job-status="busy"' in page.text


def test_the_page_opens_without_a_run_and_its_run_starts_a_job_for_a_large_plan(client):
    page = client.get("/lab?n=60&scale=0.1&seed=33")
    assert page.status_code == 200 and 'id="lab-preview"' in page.text and "/lab/preview.png?" in page.text
    assert 'hx-post="/lab/jobs"' not in page.text and 'id="lab-methods"' not in page.text
    assert 'class="field-error"' not in page.text.split('id="results"')[1].split("</section>")[0]  # "n" is no error here
    preview = client.get("/lab/preview.png?n=60&scale=0.1&seed=33")
    assert preview.status_code == 200 and preview.content.startswith(b"\x89PNG") and "max-age" in preview.headers["cache-control"]
    fragment = client.get("/lab/results?n=60&scale=0.1&seed=33")
    assert fragment.headers["hx-reswap"] == "none" and 'id="results" hx-swap-oob="innerHTML"' in fragment.text
    assert 'hx-post="/lab/jobs"' in fragment.text and 'hx-trigger="load"' in fragment.text
    bad = client.post("/lab/jobs", data={"n": "60", "scale": "3"})
    assert bad.headers["hx-reswap"] == "none" and 'id="err-scale"' in bad.text and "at most 1" in bad.text


def test_a_plan_that_cannot_run_opens_with_its_message_and_no_preview(client):
    page = client.get("/lab?n=60&scale=0.1&pitch_deg=28")  # the horizon outside the frame, a valid number
    assert page.status_code == 200 and 'id="lab-preview"' not in page.text and "inside the frame" in page.text


def test_the_page_shows_a_plan_run_before_at_once(client):
    assert client.get("/lab.json?n=10&scale=0.1&seed=34").status_code == 200  # run by anyone, any worker
    page = client.get("/lab?n=10&scale=0.1&seed=34")
    assert 'id="lab-methods"' in page.text and 'id="lab-preview"' not in page.text


def test_the_preview_is_drawn_small_whatever_the_plans_scale(catalog):
    req = LabRequest(n=10, scale=1.0, seed=35)
    small = lab.preview_request(catalog, req)
    assert small.scale == pytest.approx(960 / 4000) and small.model_copy(update={"scale": 1.0}) == req
    assert lab.preview_request(catalog, small) is small


def test_a_job_fragment_gives_back_only_its_creators_token(client):
    started = client.post("/lab/jobs", data={"n": "2000", "scale": "0.1", "seed": "36"})
    token = re.search(r'data-job-token="([^"]+)"', started.text).group(1)
    job_id = re.search(r'data-job-id="([^"]+)"', started.text).group(1)
    try:
        stranger = client.get(f"/lab/jobs/{job_id}", headers={"x-job-token": "x" * 32})
        assert "data-job-token" not in stranger.text and 'id="lab-cancel"' not in stranger.text
        owner = client.get(f"/lab/jobs/{job_id}", headers={"x-job-token": token})  # a reloaded page sends the kept token
        assert f'data-job-token="{token}"' in owner.text and 'id="lab-cancel"' in owner.text
    finally:
        client.delete(f"/lab/jobs/{job_id}", headers={"x-job-token": token})


# --- the photo -----------------------------------------------------------------------------------------------

PHOTO_PLAN = LabPlan(camera=FC220, height_m=10.0, roll_deg=3.0, pitch_deg=1.0, scale=0.1, jpeg_quality=90, wave_height_m=0.5)
JPEG = render(PHOTO_PLAN, seed=8).jpeg


def _measure(client, data: bytes, **fields):
    return client.post(
        "/api/v1/horizon/measure",
        files={"file": ("photo", data, "application/octet-stream")},
        data={"camera": "dji-fc220", **fields},
    )


def test_a_jpeg_rendered_by_the_lab_gives_back_its_roll(client):
    r = _measure(client, JPEG, height_m="10")
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["roll_deg"] == pytest.approx(3.0, abs=0.05) and out["pitch_deg"] == pytest.approx(1.0, abs=0.05)
    assert (
        0 < out["sigma_roll_deg"] < 0.05
        and out["format"] == "jpeg"
        and out["method"] == "sea_sky"
        and out["n_inliers"] > 0
        and out["inlier_fraction"] >= 0.5
    )
    (x0, _), (x1, _) = out["line_px"]
    assert (x0, x1) == (0, 399) and out["n_points"] == len(out["residuals_px"]) > 300
    custom = _measure(
        client,
        JPEG,
        camera='{"sensor_width_mm": 6.16, "sensor_height_mm": 4.62, "image_width_px": 4000, '
        '"image_height_px": 3000, "focal_length_mm": 5}',
        height_m="10",
        method="curve_fit",
    )
    assert custom.status_code == 200 and custom.json()["roll_deg"] == pytest.approx(3.0, abs=0.05)


SHORE_PHOTOS = Path("/work/shared/horizon-photos")
SHORE_CAMERA = (
    '{"sensor_width_mm": 5.6, "sensor_height_mm": 3.15, "image_width_px": 1280, "image_height_px": 720, "focal_length_mm": 4}'
)


@pytest.mark.skipif(not SHORE_PHOTOS.is_dir(), reason="the shared photos are not on this machine")
def test_a_line_over_glitter_carries_the_glitter_systematic_and_a_clean_line_none(client):
    def measured(name):
        r = _measure(client, (SHORE_PHOTOS / name).read_bytes(), camera=SHORE_CAMERA, height_m="10", k1="0.054")
        assert r.status_code == 200, r.text
        return r.json()

    glitter, clean = measured("shore_v23.jpeg"), measured("shore_v7.jpeg")
    assert glitter["sigma_roll_glitter_deg"] == pytest.approx(0.17)
    assert glitter["sigma_roll_deg"] >= glitter["sigma_roll_glitter_deg"]
    # 3 px of 720 rows through a 4 mm lens on 3.15 mm: about 0.19 deg of pitch
    assert glitter["sigma_pitch_glitter_deg"] == pytest.approx(math.degrees(math.atan(3.0 * 3.15 / 720 / 4.0)), rel=0.05)
    assert glitter["sigma_pitch_deg"] >= glitter["sigma_pitch_glitter_deg"]
    assert clean["sigma_roll_glitter_deg"] == 0.0 and clean["sigma_pitch_glitter_deg"] == 0.0
    assert clean["sigma_roll_deg"] < 0.05


def _png_chunk(kind: bytes, payload: bytes) -> bytes:
    return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload))


def _png_declaring(width: int, height: int) -> bytes:
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + _png_chunk(b"IHDR", ihdr)
        + _png_chunk(b"IDAT", zlib.compress(b"\x00" * 1000))
        + _png_chunk(b"IEND", b"")
    )


def _png(image: np.ndarray) -> bytes:
    return cv2.imencode(".png", image)[1].tobytes()


BAD_PHOTOS = [
    ("not an image", b"GIF89a not what we take", {}, "file", "not an image"),
    ("truncated png", _png(np.zeros((300, 400), np.uint8))[:-20], {}, "file", "truncated PNG"),
    ("truncated jpeg", JPEG[: len(JPEG) // 2], {}, "file", "truncated JPEG"),
    ("over 50 MP", _png_declaring(10_000, 7_500), {}, "file", "75.0 megapixels"),
    ("aspect", _png(np.full((400, 400), 128, np.uint8)), {}, "file", "aspect"),
    ("no horizon", _png(np.full((300, 400), 128, np.uint8)), {}, "file", "no horizon found"),
    ("height", JPEG, {"height_m": "-2"}, "height_m", "greater than or equal to 0"),
    ("method", JPEG, {"method": "hough"}, "method", "robust"),
    ("zoom", JPEG, {"camera": "dji-fc350", "focal_length_mm": "99"}, "focal_length_mm", "zoom range"),
    ("camera", JPEG, {"camera": "nope"}, "camera", "unknown camera"),
    ("custom camera", JPEG, {"camera": "{not json"}, "camera", "JSON object"),
]


@pytest.mark.parametrize("name, data, fields, field, words", BAD_PHOTOS, ids=[b[0] for b in BAD_PHOTOS])
def test_a_bad_photo_is_a_422_naming_the_problem(client, name, data, fields, field, words):
    r = _measure(client, data, **fields)
    assert r.status_code == 422, r.text
    assert any(d["loc"][-1] == field and words in d["msg"] for d in r.json()["detail"]), r.json()


def test_a_photo_without_a_camera_or_a_file_is_a_422(client):
    assert client.post("/api/v1/horizon/measure", files={"file": ("p", JPEG, "image/jpeg")}).status_code == 422
    assert client.post("/api/v1/horizon/measure", data={"camera": "dji-fc220"}).status_code == 422


def test_the_page_upload_answers_the_photo_drawn_or_what_is_wrong(client):
    ok = client.post("/lab/photo", files={"file": ("h.jpg", JPEG, "image/jpeg")}, data={"camera": "dji-fc220", "height_m": "10"})
    assert ok.status_code == 200 and 'src="data:image/png;base64,' in ok.text and 'data-key="photo_roll_deg"' in ok.text
    bad = client.post(
        "/lab/photo",
        files={"file": ("h.png", _png(np.full((300, 400), 128, np.uint8)), "image/png")},
        data={"camera": "dji-fc220"},
    )
    assert 'data-key="photo_error"' in bad.text and "no horizon" in bad.text.lower()
    missing = client.post("/lab/photo", data={"camera": "dji-fc220"})
    assert "choose a photo" in missing.text
