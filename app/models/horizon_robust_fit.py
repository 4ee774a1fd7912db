"""Robust straight horizons through boundary candidates: RANSAC, then trimmed least squares.

The candidates are up to a few sky-to-sea steps per column, from any cue (the sky-likeness fall of
:mod:`app.models.horizon_sea_sky`, the texture rise of :mod:`app.models.horizon_texture`).
Columns where something covers the horizon give no inlier, so the line follows the open-sea
stretches and runs on behind the cover. Rows and columns are pixel centres at integers, rows down.
"""

import math
from dataclasses import dataclass

import numpy as np


def median(values) -> np.floating:
    """np.median of all the values, the same number bit for bit, in a fraction of its time.

    numpy's median selects its two middle ranks in one partition, a path its SIMD selection does
    not take: 0.35 ms for 32 000 float32 values on this machine's numpy. One rank's partition
    (0.03 ms) and the largest value below it give the same two values, whose mean numpy's own
    np.mean takes as np.median does. Values that are not floating point, or hold a NaN, go to
    np.median itself. [units of the values]
    """
    a = np.asarray(values).ravel()
    n = a.size
    if n == 0 or a.dtype.kind != "f":
        return np.median(a)
    half = n // 2
    part = np.partition(a, half)
    if np.isnan(part[half:].max()):
        return np.median(a)
    middle = part[half : half + 1] if n % 2 else np.array([part[:half].max(), part[half]], dtype=a.dtype)
    return np.mean(middle)


def percentile(values, q: float) -> np.floating:
    """np.percentile(values, q) of all the values (its default, linear interpolation), the same
    number bit for bit, from one rank's partition as :func:`median`.

    The two ranks about (N - 1) q / 100 and their interpolation as numpy 2 computes them
    (``numpy.lib._function_base_impl._lerp`` with a Python-number weight); values that are not
    floating point, hold a NaN, or a q that is not a Python number go to np.percentile itself.
    [units of the values]
    """
    a = np.asarray(values).ravel()
    n = a.size
    if n == 0 or a.dtype.kind != "f" or type(q) not in (int, float):
        return np.percentile(a, q)
    virtual = (n - 1) * np.true_divide(q, 100)
    if not 0.0 <= virtual < n - 1:
        return np.percentile(a, q)
    below = int(np.floor(virtual))
    part = np.partition(a, below + 1)
    if np.isnan(part[below + 1 :].max()):
        return np.percentile(a, q)
    low, high = part[: below + 1].max(), part[below + 1]
    gamma = float(virtual - np.floor(virtual))
    step = high - low
    return high - step * (1 - gamma) if gamma >= 0.5 else low + step * gamma


RANSAC_HYPOTHESES = 300
"""Line hypotheses drawn from pairs of candidates. [-]"""


@dataclass(frozen=True)
class BoundaryCandidates:
    """Up to :data:`CANDIDATES_PER_COLUMN` sky-to-sea falls per column inside the band.

    ``columns_px``, ``rows_px``: (K, W) positions (NaN where a column has fewer) [px];
    ``fall``: the fall of the discriminant there, in units of the local sky-sea difference [-];
    ``peak``: the band row of each fall, where ``rows_px`` holds one [px];
    ``noise``: robust standard deviation of the discriminant's row differences in the band [-];
    ``profile``: the smoothed discriminant of the band (rows x columns), sky 1 and sea 0 [-];
    ``band_top_px``: the full-resolution row of the band's first row in each column [px];
    ``separation``: the local sky and sea classes' distance in pooled standard deviations [-].
    """

    columns_px: np.ndarray
    rows_px: np.ndarray
    fall: np.ndarray
    peak: np.ndarray
    noise: float
    profile: np.ndarray
    band_top_px: np.ndarray
    separation: float


def robust_line(candidates: BoundaryCandidates, width_px: int, threshold_px: float, seed: int = 0):
    """RANSAC over the candidates, then a trimmed least-squares line through the inliers.

    Parameters
    ----------
    candidates : BoundaryCandidates
    width_px : int
        Width of the frame. [px]
    threshold_px : float
        Consensus distance of a candidate from a hypothesis. [px]
    seed : int
        Seed of the hypothesis sampling, fixed so a given image always gives the same answer.

    Returns
    -------
    tuple of ndarray
        (columns, rows, falls) of the inliers, at most one per column. [px, px, -]
    """
    ok = np.isfinite(candidates.rows_px)
    c, r, f = candidates.columns_px[ok], candidates.rows_px[ok], candidates.fall[ok]
    if c.size < 10:
        raise ValueError("too few boundary candidates")
    rng = np.random.default_rng(seed)
    # strong falls are likelier horizon points: sample them more often
    p = f / f.sum()
    i = rng.choice(c.size, RANSAC_HYPOTHESES, p=p)
    j = rng.choice(c.size, RANSAC_HYPOTHESES, p=p)
    keep = np.abs(c[i] - c[j]) >= width_px / 6.0
    if not np.any(keep):
        raise ValueError("boundary candidates span too little of the width")
    i, j = i[keep], j[keep]
    slope = (r[j] - r[i]) / (c[j] - c[i])
    support = _support(c, r, np.minimum(f / median(f), 3.0), i, slope, threshold_px)
    best = int(np.argmax(support))
    line = (slope[best], r[i[best]] - slope[best] * c[i[best]])
    for _ in range(4):
        c_in, r_in, f_in = _nearest_per_column(candidates, line, threshold_px)
        if c_in.size < 10:
            raise ValueError("too few boundary points on one line")
        b, a = np.polyfit(c_in, r_in, 1)
        res = r_in - (a + b * c_in)
        spread = 1.4826 * float(median(np.abs(res)))
        keep = np.abs(res) < max(0.75, 3.5 * spread)
        b, a = np.polyfit(c_in[keep], r_in[keep], 1)
        line = (b, a)
        threshold_px = max(0.75, min(threshold_px, 3.5 * spread + 0.5))
    c_in, r_in, f_in = _nearest_per_column(candidates, line, threshold_px)
    return c_in, r_in, f_in


def _support(c, r, weight, i, slope, threshold_px, chunk=64):
    """Each hypothesis' summed weight of the candidates within ``threshold_px`` of its line through
    candidate i with the given slope.

    A block of ``chunk`` hypotheses at a time, in buffers that stay in the cache: the same sums,
    element by element and row by row, as over the whole (hypotheses, candidates) matrix, in half
    the time. [-]
    """
    n = c.size
    support = np.empty(i.size, weight.dtype)
    dist, step = np.empty((chunk, n)), np.empty((chunk, n))
    inside, weighted = np.empty((chunk, n), bool), np.empty((chunk, n), weight.dtype)
    for first in range(0, i.size, chunk):
        rows = slice(first, min(first + chunk, i.size))
        m = rows.stop - rows.start
        d, t, k, w = dist[:m], step[:m], inside[:m], weighted[:m]
        np.subtract(r[None, :], r[i[rows], None], out=d)
        np.subtract(c[None, :], c[i[rows], None], out=t)
        np.multiply(slope[rows, None], t, out=t)
        np.subtract(d, t, out=d)
        np.abs(d, out=d)
        np.less(d, threshold_px, out=k)
        np.multiply(k, weight[None, :], out=w)
        support[rows] = np.sum(w, axis=1)
    return support


MAX_BOW = 0.004
"""Largest sagitta over the half-width, as a share of the width, of the curve the full-frame
refinement follows to pick its inliers: a lens's residual distortion bows the horizon by a few
pixels, and a straight line through the bowed points is still the best straight horizon. [-]"""


def refine_boundary(candidates: BoundaryCandidates, width_px: int, line, threshold_px: float, iterations: int = 4):
    """Inliers of a known approximate line: each column's candidate nearest a gently bowed curve.

    Parameters
    ----------
    candidates : BoundaryCandidates
        Of the full frame, in a narrow band about ``line``.
    line : tuple of float
        (slope, intercept) of the approximate line, row = intercept + slope col. [-, px]
    threshold_px : float
        Distance from the curve within which a candidate is an inlier. [px]

    Returns
    -------
    tuple of ndarray
        (columns, rows, falls) of the inliers, at most one per column. [px, px, -]

    Notes
    -----
    The curve is row = a + b u + c u^2 with u the column from the centre over the half-width and
    |c| at most :data:`MAX_BOW` times the width, fitted by trimmed least squares; the
    straight line the caller fits through the inliers is unchanged by it where the horizon is
    straight, and follows the chord of a bowed one instead of only its middle.
    """
    half = (width_px - 1) / 2.0
    slope, intercept = line
    coef = np.array([intercept + slope * half, slope * half, 0.0])
    thr = threshold_px
    for _ in range(iterations):
        c_in, r_in, f_in = _nearest_per_column(candidates, coef, thr, half)
        if c_in.size < 10:
            raise ValueError("too few boundary points on one line")
        u = (c_in - half) / half
        basis = np.column_stack([np.ones_like(u), u, u * u])
        keep = np.ones(u.size, bool)
        for _ in range(2):
            coef = np.linalg.lstsq(basis[keep], r_in[keep], rcond=None)[0]
            res = r_in - basis @ coef
            spread = 1.4826 * float(median(np.abs(res[keep])))
            keep = np.abs(res) < max(0.75, 3.5 * spread)
        bow = MAX_BOW * width_px
        if abs(coef[2]) > bow:
            coef[2] = math.copysign(bow, coef[2])
            coef[:2] = np.linalg.lstsq(basis[keep][:, :2], r_in[keep] - coef[2] * u[keep] ** 2, rcond=None)[0]
        thr = max(0.75, min(threshold_px, 3.5 * spread + 0.5))
    return _nearest_per_column(candidates, coef, thr, half)


def _nearest_per_column(candidates: BoundaryCandidates, curve, threshold_px, half=None):
    """Each column's candidate nearest the line (slope, intercept), or the curve (a, b, c) in u = (col - half) / half."""
    if half is None:
        slope, intercept = curve
        ref = intercept + slope * candidates.columns_px
    else:
        u = (candidates.columns_px - half) / half
        ref = curve[0] + curve[1] * u + curve[2] * u * u
    d = np.abs(candidates.rows_px - ref)
    d = np.where(np.isfinite(d), d, np.inf)
    pick = np.argmin(d, axis=0)
    cols = np.arange(d.shape[1])
    near = d[pick, cols] < threshold_px
    return candidates.columns_px[pick, cols][near], candidates.rows_px[pick, cols][near], candidates.fall[pick, cols][near]
