"""The sea_sky detector's faster paths give numpy's numbers bit for bit.

Each fast path replaces a numpy or OpenCV call (np.median, np.percentile, np.argpartition, np.cumsum,
np.log1p, a two-index gather, one big distance matrix) with cheaper steps that are meant to give the
very same floating-point numbers, so that a photo's result does not depend on which is used. Each is
checked here against the call it replaces, written out as the models had it, on arrays hypothesis
draws: ties, zeros of both signs, infinities and NaN included where they can occur.
"""

import cv2
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from app.models.horizon_boundary import _down_columns, _running_sums, _strongest_rows
from app.models.horizon_edges import _refine
from app.models.horizon_region import _grey, with_texture
from app.models.horizon_robust_fit import _support, median, percentile

SETTINGS = settings(max_examples=300, deadline=None)

any_floats = st.one_of(
    hnp.arrays(np.float32, st.integers(1, 400), elements=st.floats(width=32, allow_nan=False)),
    hnp.arrays(np.float64, st.integers(1, 400), elements=st.floats(allow_nan=False)),
    # few distinct values: many ties, as in quantised texture or saturated profiles
    hnp.arrays(np.float32, st.integers(1, 400), elements=st.sampled_from([0.0, -0.0, 1.0, 2.5, np.inf])),
)


def same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b, equal_nan=True)


@SETTINGS
@given(values=any_floats)
def test_median_is_numpys(values):
    assert same(median(values), np.median(values))


@SETTINGS
@given(values=any_floats, q=st.sampled_from([0, 10, 10.0, 25.0, 50, 90.0, 99.9, 100]))
def test_percentile_is_numpys(values, q):
    with np.errstate(invalid="ignore"):
        assert same(percentile(values, q), np.percentile(values, q))


def test_median_and_percentile_of_nan_and_integers_are_numpys():
    with_nan = np.array([3.0, np.nan, 1.0, 2.0], np.float32)
    assert np.isnan(median(with_nan)) and np.isnan(percentile(with_nan, 10))
    ints = np.array([5, 1, 4, 2])
    assert same(median(ints), np.median(ints)) and same(percentile(ints, 10), np.percentile(ints, 10))


@SETTINGS
@given(data=st.data(), n=st.integers(10, 300), m=st.integers(1, 200))
def test_ransac_support_is_the_whole_matrixs(data, n, m):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    c = rng.integers(0, 640, n).astype(float)
    r = 100.0 + rng.normal(0.0, 5.0, n)
    weight = np.minimum(rng.exponential(1.0, n).astype(np.float32), np.float32(3.0))
    i = rng.integers(0, n, m)
    slope = rng.normal(0.0, 0.05, m)
    # as robust_line computed it before: one (hypotheses, candidates) matrix
    dist = np.abs(r[None, :] - r[i, None] - slope[:, None] * (c[None, :] - c[i, None]))
    expected = np.sum((dist < 1.5) * weight[None, :], axis=1)
    assert same(_support(c, r, weight, i, slope, 1.5), expected)


@SETTINGS
@given(data=st.data(), rows=st.integers(4, 60), w=st.integers(1, 50), k=st.integers(1, 3))
def test_strongest_rows_place_the_positive_scores_as_argpartition(data, rows, w, k):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    levels = data.draw(st.sampled_from([3, 50, 10_000]))  # few levels: ties among the peaks
    score = np.where(rng.random((rows, w)) < 0.2, rng.integers(1, levels, (rows, w)) / levels, 0.0).astype(np.float32)
    k = min(k, rows)
    expected = np.argpartition(-score, k - 1, axis=0)[:k]
    got = _strongest_rows(score, k)
    kept_expected, kept = np.take_along_axis(score, expected, 0), np.take_along_axis(score, got, 0)
    assert same(kept, kept_expected)
    assert same(np.where(kept > 0, got, -1), np.where(kept_expected > 0, expected, -1))


@SETTINGS
@given(data=st.data(), h=st.integers(1, 40), w=st.integers(1, 40), channels=st.integers(1, 4))
def test_column_gather_and_running_sums_are_numpys(data, h, w, channels):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    stack = rng.random((h, w, channels)).astype(np.float32)
    plane = stack[..., -1]  # a channel's view, whose rows follow each other in memory
    rows = rng.integers(0, h, (data.draw(st.integers(1, 30)), w))
    for array in (plane, np.ascontiguousarray(plane), plane[:, ::-1], plane.T.copy().T):
        assert same(_down_columns(array, rows), array[rows, np.arange(w)[None, :]])
    texture = _down_columns(plane, rows)
    expected = np.concatenate([np.zeros((1, w), np.float32), np.cumsum(texture, axis=0)], axis=0)
    assert same(_running_sums(texture), expected)


@SETTINGS
@given(data=st.data(), w=st.integers(1, 60), k=st.integers(1, 4))
def test_centroids_of_several_peaks_per_column_are_each_ones(data, w, k):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    grad = rng.normal(0.0, 1.0, (40, w)).astype(np.float32)
    peaks = rng.integers(6, 33, (k, w))
    expected = np.stack([_refine(grad, p, 2, "centroid") for p in peaks])
    with np.errstate(divide="ignore", invalid="ignore"):
        assert same(_refine(grad, peaks, 2, "centroid"), expected)


def _texture_as_before(image):
    h, w = image.shape[:2]
    texture = cv2.blur(np.abs(cv2.Laplacian(np.log1p(_grey(image).astype(np.float32)), cv2.CV_32F, ksize=3)), (3, 3))
    return np.concatenate([image.reshape(h, w, -1).astype(np.float32), texture[..., None]], axis=2)


@SETTINGS
@given(data=st.data(), h=st.integers(3, 40), w=st.integers(3, 40), kind=st.sampled_from(["bgr", "grey", "float"]))
def test_with_texture_is_the_log1p_formulas(data, h, w, kind):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    image = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    if kind == "grey":
        image = image[..., 0].copy()
    elif kind == "float":
        image = image.astype(np.float32) * np.float32(0.7)
    assert same(with_texture(image), _texture_as_before(image))


def test_the_log_table_holds_every_8_bit_level():
    levels = np.arange(256, dtype=np.uint8).reshape(16, 16)
    image = np.dstack([levels] * 3)
    assert same(with_texture(image), _texture_as_before(image))
