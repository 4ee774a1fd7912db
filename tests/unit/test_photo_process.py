"""Decoding that can be stopped (issue 21): a JPEG whose scans would cost minutes is refused from its
header, and a photo's work runs in a child process that the kernel ends past its processor time."""

import multiprocessing

import cv2
import numpy as np
import pytest

from app.services.lab.image_header import MAX_JPEG_SCANS, ImageHeaderError, read_header
from app.services.lab.photo_process import PhotoTimeout, run_limited


def _progressive_jpeg(extra_scans: int = 0) -> bytes:
    """A progressive JPEG of a sky over a sea, and ``extra_scans`` empty refinement scans before its end
    (each a pass over every block for the decoder: 1000 of them cost 1.4 s of processor time at 12 MP)."""
    image = np.zeros((240, 320, 3), np.uint8)
    image[:120], image[120:] = 200, 60
    data = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_PROGRESSIVE, 1])[1].tobytes()
    last = data.rfind(b"\xff\xda")
    scan_header = data[last : last + 2 + int.from_bytes(data[last + 2 : last + 4], "big")]
    return data[:-2] + scan_header * extra_scans + b"\xff\xd9"


def test_a_progressive_jpeg_as_an_encoder_writes_it_passes_the_header_check():
    assert read_header(_progressive_jpeg()).width_px == 320
    assert read_header(_progressive_jpeg(MAX_JPEG_SCANS - 10)).height_px == 240


def test_a_jpeg_of_twelve_thousand_empty_scans_is_refused_before_decoding():
    bomb = _progressive_jpeg(12_000)
    assert len(bomb) < 200_000
    with pytest.raises(ImageHeaderError, match=f"more than {MAX_JPEG_SCANS} scans"):
        read_header(bomb)


def test_the_many_scan_jpeg_is_a_422_naming_the_file(client):
    r = client.post(
        "/api/v1/horizon/measure",
        files={"file": ("sea.jpg", _progressive_jpeg(12_000), "image/jpeg")},
        data={"camera": "dji-fc220"},
    )
    assert r.status_code == 422
    (detail,) = r.json()["detail"]
    assert detail["loc"][-1] == "file" and "scans" in detail["msg"]


def test_a_truncated_scan_is_still_refused_as_truncated():
    data = _progressive_jpeg()
    with pytest.raises(ImageHeaderError, match="truncated"):
        read_header(data[: len(data) // 2])


def spin() -> int:
    """Processor time without end, as a decoder on a crafted file."""
    x = 0
    while True:
        x += 1


def answer(value: int) -> int:
    return value * 2


def _children() -> set[int]:
    # the processes this one started and that still run (the lab's pool, kept warm between jobs, among them)
    return {p.pid for p in multiprocessing.active_children()}


def test_work_past_its_processor_time_is_ended_by_the_kernel_and_the_child_is_gone():
    before = _children()
    with pytest.raises(PhotoTimeout, match="processor time"):
        run_limited(spin, cpu_s=1, wall_s=120.0)
    assert _children() <= before


def test_work_past_its_wall_clock_time_is_killed():
    before = _children()
    with pytest.raises(PhotoTimeout, match="longer than"):
        run_limited(spin, cpu_s=60, wall_s=0.5)
    assert _children() <= before


def test_work_within_its_limits_answers():
    assert run_limited(answer, 21) == 42
