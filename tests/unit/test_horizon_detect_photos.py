"""The sea_sky detector and the quality gates on real photos and on rendered clutter.

Real photos: the shared shore-camera frames (/work/shared/horizon-photos, source in its
MANIFEST.tsv), against the horizon read by eye in bench/horizon_photos.json. Each photo must be
found within its tolerance or refused with a reason; never a confident wrong answer.
"""

import math
import struct
from pathlib import Path

import cv2
import numpy as np
import pytest

from app.models.camera import PinholeCamera
from app.models.horizon_detect import HorizonNotFound, detect, undistort_points
from app.models.horizon_image import CameraGeometry, distort, horizon_dip
from app.models.horizon_quality import line_parameter_covariance, residual_model
from app.models.horizon_render import Scene, render_horizon
from app.models.horizon_sides import not_sky_above, water_contrast
from app.models.horizon_texture import first_departure_rows
from app.services.lab.photo import PhotoRefused, measure_photo
from bench import photos as bench_photos

ANNOTATIONS = bench_photos.load()
PHOTOS = Path(ANNOTATIONS["photos_dir"])
SHORE_CAM = bench_photos.camera(ANNOTATIONS)
CALIBRATED = bench_photos.geometry(ANNOTATIONS)
UNCALIBRATED = bench_photos.geometry(ANNOTATIONS, distorted=False)
FC220 = PinholeCamera("DJI FC220", 6.16, 4.62, 4000, 3000, 5.0)
SMALL = CameraGeometry.from_camera(FC220, scale=0.1)  # 400 x 300
needs_photos = pytest.mark.skipif(not PHOTOS.is_dir(), reason="the shared photos are not on this machine")


def _measure(entry, geometry=CALIBRATED, **kwargs):
    distortion = (geometry.k1, geometry.k2, geometry.p1, geometry.p2)
    return measure_photo((PHOTOS / entry["file"]).read_bytes(), SHORE_CAM, distortion=distortion, **kwargs)


def _line_error_px(m, entry, geometry=CALIBRATED) -> float:
    """Largest distance, along the column, of the measured line from the annotated points in the
    visible columns, both undistorted with the camera's plumb-line k1 where it is given. [px]"""
    return bench_photos.line_error_px(m.line_px, entry, geometry)


@needs_photos
@pytest.mark.parametrize("entry", ANNOTATIONS["photos"], ids=lambda e: e["file"])
def test_each_shared_photo_is_found_on_its_annotated_horizon_or_refused_with_a_reason(entry):
    try:
        m = _measure(entry)
    except PhotoRefused as refused:
        assert refused.field == "file" and refused.message.startswith("no horizon found: ")
        return
    # a line more than twice the tolerance off is a confident wrong answer
    assert _line_error_px(m, entry) <= 2.0 * entry["tolerance_px"]
    q = m.quality
    assert q.inlier_fraction >= 0.5 and q.residual_rms_px <= 2.0 and q.open_sea_px[1] - q.open_sea_px[0] >= 0.6 * 1279
    assert 0.0 < m.sigma_roll_deg < 0.5


@needs_photos
def test_most_shared_photos_are_found_within_their_tolerance():
    within = sum(1 for e in ANNOTATIONS["photos"] if _found_within(e))
    # measured (make bench-photos): 25 of 31 within 3 px (v22 and v23, glitter up to the horizon,
    # 1.4 and 2.3 px from their re-read annotations), 6 refused (glitter under haze, and a line
    # drawn over the source image); the goal is 90 % within 3 px
    assert within >= 25


@needs_photos
@pytest.mark.parametrize("size", bench_photos.SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def test_resampled_to_the_target_sizes_each_shared_photo_is_found_within_its_tolerance_or_refused(size):
    # as make bench-photos resamples them (JPEG quality 92), the annotations scaled: at 1920 x 1080
    # the sky's edge in v26 was followed into the haze over its left third, 1 deg from the
    # texture's rise, and answered 3 to 9 px off the horizon until the two cues had to agree in tilt
    _, _, verdicts = bench_photos.time_size(ANNOTATIONS, *size, repeat=1)
    answered = {e["file"]: v for e, v in zip(ANNOTATIONS["photos"], verdicts) if v not in ("found", "refused")}
    assert not answered
    assert verdicts.count("found") >= 23


def _found_within(entry) -> bool:
    try:
        return _line_error_px(_measure(entry), entry) <= entry["tolerance_px"]
    except PhotoRefused:
        return False


@needs_photos
@pytest.mark.parametrize("method", ["two_point", "line_fit", "robust", "curve_fit"])
def test_the_other_methods_never_answer_off_the_annotated_horizon(method):
    for entry in ANNOTATIONS["photos"]:
        try:
            m = _measure(entry, UNCALIBRATED, method=method)
        except PhotoRefused as refused:
            assert refused.message.startswith("no horizon found: ")
            continue
        # these fit the edge points as found: the lens's bow (up to 4.9 px) is in their error
        assert _line_error_px(m, entry, UNCALIBRATED) <= 2.0 * entry["tolerance_px"], (method, entry["file"])


# rendered clutter: a 400 x 300 frame whose true horizon is known


def _shot(roll_deg=2.0, seed=0, **scene):
    height = 20.0
    dip = float(horizon_dip(height))
    defaults = dict(photon_noise=True, read_noise_e=3.0, psf_sigma_px=1.0)
    return render_horizon(
        SMALL,
        Scene(height_m=height, roll_rad=math.radians(roll_deg), pitch_rad=-dip, **{**defaults, **scene}),
        np.random.default_rng(seed),
    )


def _truth_error_px(fit, shot) -> float:
    cols = np.arange(SMALL.width_px, dtype=float)
    return float(np.max(np.abs(fit.rows_at(cols) - shot.truth.rows_px)))


def _coast(image, truth_rows, cols, rise_px, value):
    out = image.copy()
    for c in cols:
        top = int(truth_rows[c] - rise_px)
        out[max(0, top) : int(truth_rows[c]) + 2, c] = value
    return out


def _found_or_refused(image, shot, tolerance_px=1.0):
    try:
        fit = detect(image, SMALL, "sea_sky", shot.truth.dip_rad)
    except HorizonNotFound as exc:
        return "refused", str(exc)
    assert _truth_error_px(fit, shot) < tolerance_px, "a confident wrong answer"
    return "found", fit


def test_sea_sky_finds_a_clean_rendered_horizon_within_a_pixel():
    shot = _shot()
    outcome, fit = _found_or_refused(shot.image, shot, 0.5)
    assert outcome == "found"
    assert math.degrees(fit.beta_rad) == pytest.approx(2.0, abs=0.05)
    assert fit.quality.inlier_fraction > 0.7 and fit.quality.residual_rms_px < 0.5


def test_a_coastline_over_a_third_of_the_horizon_does_not_pull_the_line():
    shot = _shot(roll_deg=-3.0, seed=1)
    rows = shot.truth.rows_px
    image = _coast(shot.image, rows, range(0, 130), 12, 60)
    outcome, fit = _found_or_refused(image, shot)
    if outcome == "found":
        # the line runs on behind the coast
        assert fit.quality.open_sea_px[0] > 120


def test_a_ship_hull_and_mast_on_the_horizon_do_not_pull_the_line():
    shot = _shot(seed=2)
    image = _coast(shot.image, shot.truth.rows_px, range(230, 290), 6, 40)
    image = _coast(image, shot.truth.rows_px, range(255, 258), 40, 40)
    _found_or_refused(image, shot)


def test_a_bow_in_the_foreground_is_not_the_horizon():
    shot = _shot(seed=3)
    image = shot.image.copy()
    yy, xx = np.mgrid[0:300, 0:400]
    image[(yy - 300) ** 2 / 90**2 + (xx - 200) ** 2 / 150**2 < 1.0] = 30
    assert _found_or_refused(image, shot)[0] == "found"


def test_glitter_below_the_horizon_does_not_pull_the_line():
    shot = _shot(seed=4)
    rng = np.random.default_rng(4)
    image = shot.image.copy()
    below = np.arange(300)[:, None] > shot.truth.rows_px[None, :] + 6
    sparkle = below & (rng.random((300, 400)) < 0.04)
    image[sparkle] = 255
    assert _found_or_refused(image, shot)[0] == "found"


def _glints(shot, seed, from_px, bright=0.3, dark=0.2):
    """The frame with glints from ``from_px`` below the true horizon (negative: above it) down:
    ``bright`` of those pixels at the full level, ``dark`` at a dark one."""
    u = np.random.default_rng(seed).random((300, 400))
    image = shot.image.copy()
    below = np.arange(300)[:, None] > shot.truth.rows_px[None, :] + from_px
    image[below & (u < bright)] = 255
    image[below & (u >= bright) & (u < bright + dark)] = 20
    return image


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_glitter_up_to_the_horizon_is_found_by_its_texture_within_a_pixel(seed):
    # half the sea's pixels glints, from the first row below the horizon: the mean brightness
    # just below the horizon is above the sky's, so only the rise of the texture tells the line
    shot = _shot(roll_deg=2.0 + seed, seed=seed)
    outcome, fit = _found_or_refused(_glints(shot, seed, 0.5), shot)
    assert outcome == "found"
    assert math.degrees(fit.beta_rad) == pytest.approx(2.0 + seed, abs=0.3)


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4, 5])
def test_glints_reaching_over_the_horizon_into_the_sky_are_refused(seed):
    # glints over the sky's colour 8 px above the true horizon: a smooth region above a textured one,
    # but the water between the glints is the sky's colour, so the textured edge is not the horizon
    shot = _shot(roll_deg=2.0 + seed, seed=seed)
    outcome, reason = _found_or_refused(_glints(shot, seed, -8.0, bright=0.3, dark=0.1), shot)
    assert outcome == "refused"


def test_the_sky_stops_at_a_band_of_dark_far_sea_above_the_first_glints():
    # a sky brightening towards the horizon down to row 39, dark far sea on rows 40 to 43, then
    # glints (40 % bright) on darker water: the texture starts at row 44, the sea at row 40
    rng = np.random.default_rng(0)
    rows = np.arange(80)[:, None]
    image = np.broadcast_to(150.0 + 0.3 * rows, (80, 300)) + rng.normal(0.0, 1.0, (80, 300))
    image[40:44] = 130.0 + rng.normal(0.0, 1.0, (4, 300))
    image[44:] = np.where(rng.random((36, 300)) < 0.4, 250.0, 125.0) + rng.normal(0.0, 1.0, (36, 300))
    image = np.clip(image, 0, 255).astype(np.uint8)
    seed = np.full(300, 44.0)
    water, sky = water_contrast(image, seed - 0.5)
    assert np.all(water > 3.0 * sky)
    rows_px = first_departure_rows(image, seed, np.maximum(water, 3.0))
    # the boundary between the last sky row and the first row of sea
    assert np.nanmax(np.abs(rows_px - 39.5)) < 0.25


def test_glitter_whose_mean_is_the_skys_colour_still_counts_as_contrast_below_the_horizon():
    # a sky brightening slightly towards the horizon over glints (40 % at 250) on dark water whose
    # mean is the sky's: the means alone gave no contrast, and the sky's own gradient read as
    # "not the sky just above"; every pixel below differs from the sky, and the gate says so
    rng = np.random.default_rng(0)
    rows = np.arange(120)[:, None]
    image = np.broadcast_to(146.0 + 0.1 * rows, (120, 300)) + rng.normal(0.0, 1.0, (120, 300))
    image[60:] = np.where(rng.random((60, 300)) < 0.4, 250.0, 83.0)
    image = np.clip(image, 0, 255).astype(np.uint8)
    assert not np.any(not_sky_above(image, np.full(300, 59.5)))


def test_a_line_under_a_bright_band_of_glitter_is_not_under_the_sky():
    # glints (40 % at 250 on water at 150) on rows 66 to 79 over a darker sea at 100: the lower
    # edge of the glitter band, at row 79.5, has glitter, not sky, just above it
    rng = np.random.default_rng(1)
    image = np.full((140, 300), 150.0) + rng.normal(0.0, 1.0, (140, 300))
    image[66:80] = np.where(rng.random((14, 300)) < 0.4, 250.0, 150.0)
    image[80:] = 100.0 + rng.normal(0.0, 1.0, (60, 300))
    image = np.clip(image, 0, 255).astype(np.uint8)
    assert np.mean(not_sky_above(image, np.full(300, 79.5))) > 0.9


def test_a_hazy_low_contrast_horizon_is_found_or_refused_never_wrong():
    shot = _shot(seed=5, visibility_m=3000.0)
    _found_or_refused(shot.image, shot)


def test_a_land_mass_over_most_of_the_horizon_is_refused_saying_so():
    shot = _shot(seed=6)
    # a coast's skyline is ragged, not a second straight horizon
    rise = 25 + 10 * np.sin(np.arange(400) / 7.0) + np.random.default_rng(6).uniform(0, 8, 400)
    image = shot.image.copy()
    for c in range(330):
        image[int(shot.truth.rows_px[c] - rise[c]) : int(shot.truth.rows_px[c]) + 2, c] = 60
    outcome, reason = _found_or_refused(image, shot)
    if outcome == "refused":
        assert "horizon" in reason or "sea" in reason


def test_a_dark_frame_is_refused():
    shot = _shot(seed=7, sky_e=40.0, sea_e=30.0, read_noise_e=8.0)
    outcome, reason = _found_or_refused(shot.image, shot)
    assert outcome == "refused"


def test_distorted_edge_points_are_undistorted_before_the_fit():
    geometry = CameraGeometry(400, 300, 300.0, 300.0, k1=-0.2, k2=0.05)
    cols = np.linspace(0, 399, 50)
    x = (cols - geometry.cx_px) / geometry.fx_px
    y = np.full_like(x, -0.3)
    xd, yd = distort(geometry, x, y)
    uc, ur = undistort_points(geometry, xd * geometry.fx_px + geometry.cx_px, yd * geometry.fy_px + geometry.cy_px)
    assert np.allclose(uc, cols, atol=0.05) and np.allclose(ur, -0.3 * 300.0 + geometry.cy_px, atol=0.05)


def test_residual_model_separates_white_noise_from_a_correlated_wobble():
    rng = np.random.default_rng(0)
    cols = np.arange(1280.0)
    wobble = 1.0 * np.sin(2 * np.pi * cols / 400.0)
    sigma_w, sigma_c, length = residual_model(cols, wobble + rng.normal(0, 0.5, cols.size))
    assert sigma_w == pytest.approx(0.5, rel=0.15)
    assert sigma_c == pytest.approx(1.0 / math.sqrt(2.0), rel=0.2)
    assert 30.0 < length < 200.0


def test_the_correlated_part_inflates_the_slope_sigma_as_a_monte_carlo_says():
    rng = np.random.default_rng(1)
    cols = np.arange(0.0, 1280.0, 2.0)
    sigma_w, sigma_c, length = 0.3, 0.8, 80.0
    cov = line_parameter_covariance(cols, 639.5, sigma_w, sigma_c, length)
    # independent check: draw the correlated process exactly and fit lines
    d = np.abs(cols[:, None] - cols[None, :])
    chol = np.linalg.cholesky(sigma_c**2 * np.exp(-d / length) + sigma_w**2 * np.eye(cols.size))
    slopes = [np.polyfit(cols, chol @ rng.normal(size=cols.size), 1)[0] for _ in range(1500)]
    assert math.sqrt(cov[1, 1]) == pytest.approx(np.std(slopes), rel=0.1)
    white_only = line_parameter_covariance(cols, 639.5, sigma_w, 0.0, length)
    assert cov[1, 1] > 4.0 * white_only[1, 1]


# strict decoding


def _jpeg(image) -> bytes:
    ok, buffer = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, 90])
    return buffer.tobytes()


def test_a_truncated_jpeg_with_its_end_marker_put_back_is_refused_as_truncated():
    data = _jpeg(_shot(seed=8).image)
    cut = data[: int(0.6 * len(data))] + b"\xff\xd9"
    with pytest.raises(PhotoRefused) as refused:
        measure_photo(cut, FC220)
    assert "truncated JPEG" in refused.value.message


def test_a_jpeg_whose_frame_header_promises_more_rows_than_its_data_is_refused():
    data = bytearray(_jpeg(_shot(seed=9).image))
    sof = data.find(b"\xff\xc0")
    height, width = struct.unpack(">HH", data[sof + 5 : sof + 9])
    camera = PinholeCamera("tall", 6.16, 6.16 * (height + 100) / width, width, height + 100, 5.0)
    data[sof + 5 : sof + 7] = struct.pack(">H", height + 100)
    with pytest.raises(PhotoRefused) as refused:
        measure_photo(bytes(data), camera)
    assert "truncated JPEG" in refused.value.message
