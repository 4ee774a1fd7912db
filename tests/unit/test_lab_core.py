"""The horizon lab service: eq. (3) against the empirical sigma, the process pool, and photos."""

import math
import os
import signal
import struct
import subprocess
import sys
import threading
import time
import zlib
from dataclasses import replace

import cv2
import numpy as np
import pytest

from app.models.camera import PinholeCamera
from app.models.horizon_error import InputErrors, slope_mean_error
from app.services.lab import core
from app.services.lab import pool as lab_pool
from app.services.lab.core import (
    LabPlan,
    MonteCarloRun,
    PhotoRefused,
    analytic_m_beta_rad,
    measure_photo,
    monte_carlo,
    monte_carlo_runs,
    render,
)
from app.settings import ROOT

FC220 = PinholeCamera("DJI FC220", 6.16, 4.62, 4000, 3000, 5.0)
SMALL_PLAN = LabPlan(camera=FC220, height_m=2.0, scale=0.1)  # 400 x 300


def test_two_point_sigma_from_pure_quantisation_agrees_with_eq3():
    """Eq. (3) with the error a rounded edge row really has.

    The paper's eqs. (13)-(14) put one whole pixel on each edge angle. A detector that reports the
    pixel boundary nearest the true edge errs uniformly within +-1/2 px, a standard deviation of
    1/sqrt(12) px, and f and w are exact in a rendering. So eq. (3) is evaluated with m_f = m_w = 0
    and m_alpha = atan((l / sqrt(12)) / sqrt(f^2 + w^2 / 4)), the angle that 1/sqrt(12) px subtends at
    the edge's distance from the projection centre (NOTES.md), w being the 399 px between the
    centres of the first and last columns. The images are noise-free, unblurred and unsmoothed;
    roll (+-2 deg) and pitch (+-2 px) are drawn at random, so the two edges fall at independent
    sub-pixel phases.

    Tolerance: 400 images estimate a standard deviation to 1/sqrt(2 * 399) = 3.5 %; 11 % is three
    of those.
    """
    plan = replace(
        SMALL_PLAN,
        psf_sigma_px=0.0,
        photon_noise=False,
        read_noise_e=0.0,
        output="float32",
        smooth_px=0.0,
        subpixel="none",
        roll_jitter_deg=2.0,
        pitch_jitter_px=2.0,
    )
    result = monte_carlo(plan, 400, seed=12, methods=("two_point",), workers=1)
    stats = result.methods["two_point"]
    assert stats.n_ok == 400
    l_mm = FC220.sensor_height_mm / 300
    chord = 399 * FC220.sensor_width_mm / 400
    f = FC220.focal_length_mm
    quantisation = InputErrors(m_f_mm=0.0, m_w_mm=0.0, m_alpha_rad=math.atan(l_mm / math.sqrt(12) / math.hypot(f, chord / 2)))
    expected = float(slope_mean_error(0.0, chord, f, quantisation).total)
    assert stats.std_rad == pytest.approx(expected, rel=0.11)
    assert abs(stats.bias_rad) < 3 * expected / math.sqrt(400)
    # the paper's own one-pixel input errors: sqrt(12) times the error per edge, on a longer lever
    # (sqrt(w^2 + f^2) in its eq. (14)), plus m_f and m_w
    paper = result.analytic_m_beta_rad
    ratio = math.sqrt(12) * math.hypot(f, chord / 2) / math.hypot(f, chord)
    assert paper / stats.std_rad > 0.85 * ratio


def test_sub_pixel_edges_beat_the_quantisation_bound():
    plan = replace(SMALL_PLAN, photon_noise=False, read_noise_e=0.0, output="float32", roll_jitter_deg=2.0)
    result = monte_carlo(plan, 40, seed=2, methods=("two_point", "line_fit"), workers=1)
    quantised_px = 1 / math.sqrt(12) * math.sqrt(2) / 399
    assert result.methods["two_point"].std_rad < 0.1 * quantised_px
    assert result.methods["line_fit"].std_rad < 0.1 * quantised_px


def test_process_pool_gives_the_numbers_of_one_process():
    plan = replace(SMALL_PLAN, wave_height_m=0.5)
    one = monte_carlo(plan, 12, seed=7, workers=1, chunk_size=5)
    two = monte_carlo(plan, 12, seed=7, workers=2, chunk_size=3)
    assert one.n_done == two.n_done == 12 and two.workers == 2
    for method in one.methods:
        np.testing.assert_array_equal(one.methods[method].errors_rad, two.methods[method].errors_rad)
        assert one.methods[method].std_rad == two.methods[method].std_rad


def test_a_batch_of_runs_on_one_pool_gives_each_run_s_numbers_alone():
    """A lab job's plan and sweep points share one queue of chunks: each run keeps the numbers it has
    by itself in one process, whatever chunks of the other runs the workers took in between (3 + 3 chunks)."""
    wavy = replace(SMALL_PLAN, wave_height_m=0.5)
    runs = [MonteCarloRun(SMALL_PLAN, 7, chunk_size=3), MonteCarloRun(wavy, 5, chunk_size=2)]
    calls = []
    batch = monte_carlo_runs(runs, seed=9, methods=("line_fit", "robust"), workers=2, progress=lambda d, t: calls.append((d, t)))
    alone = [monte_carlo(r.plan, r.n, seed=9, methods=("line_fit", "robust"), workers=1) for r in runs]
    for together, by_itself in zip(batch, alone):
        assert together.n_done == by_itself.n_done and not together.cancelled and together.workers == 2
        for method in by_itself.methods:
            np.testing.assert_array_equal(together.methods[method].errors_rad, by_itself.methods[method].errors_rad)
    assert [t for _, t in calls] == [12] * 6 and [d for d, _ in calls] == sorted(d for d, _ in calls) and calls[-1] == (12, 12)


def test_the_pool_is_kept_between_runs_and_a_dead_process_s_pool_is_replaced():
    monte_carlo(SMALL_PLAN, 2, seed=1, methods=("line_fit",), workers=2, chunk_size=1)
    pool = core.warm_pool(2)
    again = monte_carlo(SMALL_PLAN, 2, seed=1, methods=("line_fit",), workers=2, chunk_size=1)
    assert core.warm_pool(2) is pool and again.n_done == 2
    for pid in list(pool._processes):  # killed while idle, as the kernel's out-of-memory killer may
        os.kill(pid, signal.SIGKILL)
    for process in list(pool._processes.values()):
        process.join(10)
    after = monte_carlo(SMALL_PLAN, 2, seed=1, methods=("line_fit",), workers=2, chunk_size=1)
    assert after.n_done == 2 and core.warm_pool(2) is not pool
    np.testing.assert_array_equal(after.methods["line_fit"].errors_rad, again.methods["line_fit"].errors_rad)


OWNER = """
import sys
from app.models.camera import PinholeCamera
from app.services.lab import core
plan = core.LabPlan(camera=PinholeCamera("c", 6.16, 4.62, 4000, 3000, 5.0), height_m=2.0, scale=0.1)
core.monte_carlo(plan, 2, methods=("line_fit",), workers=2, chunk_size=1)
print(" ".join(str(pid) for pid in core.warm_pool(2)._processes), flush=True)
sys.stdin.read()
"""


def test_a_kept_pool_ends_with_the_process_that_started_it_even_when_that_is_killed():
    """A server stopped by a signal runs no exit handler (uvicorn re-raises SIGTERM after its shutdown):
    its pool's processes must not wait on for good."""
    owner = subprocess.Popen([sys.executable, "-c", OWNER], stdin=subprocess.PIPE, stdout=subprocess.PIPE, cwd=ROOT, text=True)
    try:
        pids = [int(pid) for pid in owner.stdout.readline().split()]
        assert len(pids) == 2 and all(lab_pool._running(pid) for pid in pids)
    finally:
        owner.kill()
        owner.wait()
        owner.stdout.close()
        owner.stdin.close()
    deadline = time.monotonic() + 30
    while any(lab_pool._running(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not any(lab_pool._running(pid) for pid in pids)


def test_progress_is_reported_and_a_run_can_be_cancelled():
    calls = []
    monte_carlo(
        SMALL_PLAN, 10, seed=1, methods=("line_fit",), workers=1, chunk_size=3, progress=lambda d, t: calls.append((d, t))
    )
    assert calls == [(3, 10), (6, 10), (9, 10), (10, 10)]
    polls = []

    def cancel_after_two():
        polls.append(1)
        return len(polls) > 2

    stopped = monte_carlo(SMALL_PLAN, 10, seed=1, methods=("line_fit",), workers=1, chunk_size=3, cancelled=cancel_after_two)
    assert stopped.cancelled and stopped.n_done == 6 and stopped.methods["line_fit"].n_ok == 6
    # on the pool, the chunks already running (two per worker) finish; none starts after the poll
    polls.clear()
    pooled = monte_carlo(
        SMALL_PLAN,
        12,
        seed=1,
        methods=("line_fit",),
        workers=2,
        chunk_size=2,
        cancelled=lambda: polls.append(1) or len(polls) > 1,
    )
    assert pooled.cancelled and pooled.n_done == 8


def test_monte_carlo_bounds():
    with pytest.raises(ValueError):
        monte_carlo(SMALL_PLAN, 2001)
    with pytest.raises(ValueError):
        monte_carlo(SMALL_PLAN, 5, methods=("hough",))


def test_analytic_m_beta_is_eq3_for_the_rendered_pixels():
    full = analytic_m_beta_rad(replace(SMALL_PLAN, scale=1.0))
    tenth = analytic_m_beta_rad(SMALL_PLAN)
    assert tenth == pytest.approx(10 * full, rel=0.01)  # every term of eq. (3) scales with the pixel


# --- photos ------------------------------------------------------------------------------------

PHOTO_PLAN = replace(SMALL_PLAN, height_m=10.0, roll_deg=3.0, pitch_deg=1.0, jpeg_quality=90)


def test_the_horizon_is_found_in_a_rendered_jpeg():
    shot = render(PHOTO_PLAN, seed=4)
    result = measure_photo(shot.jpeg, FC220, height_m=10.0)
    # 0.01 deg is 0.07 px across the 400 px matrix
    assert result.roll_deg == pytest.approx(3.0, abs=0.01)
    assert result.pitch_deg == pytest.approx(1.0, abs=0.01)
    assert 0 < result.sigma_roll_deg < 0.01 and result.format == "jpeg"
    (x0, y0), (x1, y1) = result.line_px
    assert (x0, x1) == (0.0, 399.0)
    assert y0 == pytest.approx(shot.truth.rows_px[0], abs=0.2) and y1 == pytest.approx(shot.truth.rows_px[-1], abs=0.2)
    assert result.points_px.shape[0] == result.residuals_px.size > 300


def test_rotation_and_zoom_are_taken_into_account():
    plan = replace(PHOTO_PLAN, rotation_deg=10.0, camera=FC220.with_focal_length(8.0))
    result = measure_photo(render(plan, seed=5).jpeg, FC220, focal_length_mm=8.0, height_m=10.0, rotation_deg=10.0)
    assert result.roll_deg == pytest.approx(3.0, abs=0.01)
    assert result.pitch_deg == pytest.approx(1.0, abs=0.01)


def test_png_and_tiff_photos_are_read():
    image = render(replace(PHOTO_PLAN, jpeg_quality=None), seed=6).image
    for ext in (".png", ".tiff"):
        ok, buffer = cv2.imencode(ext, image)
        assert ok
        assert measure_photo(buffer.tobytes(), FC220, height_m=10.0).roll_deg == pytest.approx(3.0, abs=0.01)


def _png_chunk(kind: bytes, payload: bytes) -> bytes:
    return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload))


def _png_declaring(width: int, height: int) -> bytes:
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    idat = zlib.compress(b"\x00" * 1000)
    return b"\x89PNG\r\n\x1a\n" + _png_chunk(b"IHDR", ihdr) + _png_chunk(b"IDAT", idat) + _png_chunk(b"IEND", b"")


def _jpeg_declaring(width: int, height: int) -> bytes:
    ok, buffer = cv2.imencode(".jpg", np.zeros((30, 40), np.uint8))
    data = bytearray(buffer.tobytes())
    sof = data.find(b"\xff\xc0")
    data[sof + 5 : sof + 9] = struct.pack(">HH", height, width)
    return bytes(data)


def _tiff_missing_its_strip() -> bytes:
    """A little-endian TIFF whose only strip lies beyond the end of the file."""
    entries = [(256, 3, 1, 400), (257, 3, 1, 300), (273, 4, 1, 1000), (279, 4, 1, 120_000)]
    ifd = struct.pack("<H", len(entries)) + b"".join(struct.pack("<HHII", *e) for e in entries) + struct.pack("<I", 0)
    return b"II*\x00" + struct.pack("<I", 8) + ifd + b"\x00" * 100


def _encoded(ext: str, image: np.ndarray) -> bytes:
    ok, buffer = cv2.imencode(ext, image)
    assert ok
    return buffer.tobytes()


GOOD_JPEG = render(PHOTO_PLAN, seed=4).jpeg
GOOD_TIFF = _encoded(".tiff", render(replace(PHOTO_PLAN, jpeg_quality=None), seed=4).image)

BAD_FILES = {
    "empty": (b"", "not an image"),
    "text": (b"this is not an image at all", "not an image"),
    "truncated jpeg": (GOOD_JPEG[: len(GOOD_JPEG) // 2], "truncated JPEG"),
    "truncated png": (_encoded(".png", np.zeros((300, 400), np.uint8))[:-20], "truncated PNG"),
    "truncated tiff": (GOOD_TIFF[:5000], "truncated TIFF"),
    "tiff missing its strip": (_tiff_missing_its_strip(), "image data runs past the end"),
    "png bomb": (_png_declaring(30_000, 30_000), "900.0 megapixels"),
    "jpeg over 50 MP": (_jpeg_declaring(8200, 6150), "50.4 megapixels"),
    "wrong aspect": (_encoded(".png", np.full((400, 400), 128, np.uint8)), "aspect"),
    "no horizon": (_encoded(".png", np.full((300, 400), 128, np.uint8)), "no horizon found"),
    "jpeg with broken headers": (GOOD_JPEG[:200] + bytes(range(256)) * 8 + b"\xff\xd9", "corrupt JPEG"),
}


@pytest.mark.parametrize("name", list(BAD_FILES))
def test_bad_files_are_refused_naming_the_problem(name):
    data, words = BAD_FILES[name]
    with pytest.raises(PhotoRefused) as refused:
        measure_photo(data, FC220, height_m=10.0)
    assert refused.value.field == "file"
    assert words in refused.value.message


def test_decoding_runs_off_the_callers_thread(monkeypatch):
    threads = []
    real = cv2.imdecode

    def spy(*args):
        threads.append(threading.current_thread().name)
        return real(*args)

    monkeypatch.setattr(cv2, "imdecode", spy)
    measure_photo(GOOD_JPEG, FC220, height_m=10.0)
    assert threads and threads[0] != threading.current_thread().name


def test_bad_parameters_are_refused_naming_the_field():
    for kwargs, field in [
        ({"focal_length_mm": 0.0}, "focal_length_mm"),
        ({"height_m": -1.0}, "height_m"),
        ({"method": "hough"}, "method"),
    ]:
        with pytest.raises(PhotoRefused) as refused:
            measure_photo(GOOD_JPEG, FC220, **kwargs)
        assert refused.value.field == field
