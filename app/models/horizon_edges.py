"""Sub-pixel points of the horizon edge, one per image column.

The edge is the strongest step down each column. Large images are searched coarse to fine: a
column search in an area-averaged copy at most ~512 px wide places a narrow band, and the full
resolution is only read inside that band, so the cost grows with the width, not the area.
"""

import math
from dataclasses import dataclass

import cv2
import numpy as np

SUBPIXEL = ("centroid", "parabolic", "none")
FLANK_PX = 3
"""Gradient samples beyond each side of the centroid window that measure the background. [px]"""
COARSE_WIDTH_PX = 512
"""Width above which the search starts on a reduced copy. [px]"""


@dataclass(frozen=True)
class EdgePoints:
    """One edge candidate per searched column.

    ``columns_px``, ``rows_px``: position (pixel centres at integers) [px]; ``strength``: the
    gradient at the edge [image units / px]; ``noise``: robust standard deviation of the gradient
    away from edges [image units / px]; ``valid``: strength above ``min_snr`` times the noise and the
    edge inside the searched band.
    """

    columns_px: np.ndarray
    rows_px: np.ndarray
    strength: np.ndarray
    noise: float
    valid: np.ndarray


def _gaussian_kernel(sigma_px: float) -> np.ndarray:
    half = max(1, int(math.ceil(3.0 * sigma_px)))
    kernel = np.exp(-0.5 * (np.arange(-half, half + 1) / sigma_px) ** 2)
    return (kernel / kernel.sum()).astype(np.float32)


def _smooth_columns(stack: np.ndarray, sigma_px: float) -> np.ndarray:
    if sigma_px <= 0.0:
        return stack
    return cv2.sepFilter2D(stack, cv2.CV_32F, np.ones(1, np.float32), _gaussian_kernel(sigma_px), borderType=cv2.BORDER_REPLICATE)


def _coarse_band_centres(image: np.ndarray, columns: np.ndarray, smooth_px: float) -> tuple[np.ndarray, int]:
    """Approximate edge row for each column from an area-averaged copy, and its reduction factor."""
    h, w = image.shape
    factor = int(math.ceil(w / COARSE_WIDTH_PX))
    small = cv2.resize(image, (w // factor, h // factor), interpolation=cv2.INTER_AREA)
    grad = np.abs(np.diff(_smooth_columns(small, smooth_px), axis=0))
    peak = np.argmax(grad, axis=0)
    # the step between reduced rows i and i + 1 lies at full-resolution row (i + 1) F - 1/2
    coarse_rows = (peak + 1.0) * factor - 0.5
    coarse_cols = (np.arange(small.shape[1]) + 0.5) * factor - 0.5
    return np.interp(columns, coarse_cols, coarse_rows), factor


def _refine(grad: np.ndarray, peak: np.ndarray, window: int, subpixel: str) -> np.ndarray:
    """Sub-pixel offset of the edge from the start of the band, in gradient-sample units.

    ``peak`` is (W,), a row of ``grad`` per column, or (K, W), K of them per column, each refined
    as if alone. [px]
    """
    cols = np.arange(grad.shape[1])
    if subpixel == "none":
        return peak + 0.5
    if subpixel == "parabolic":
        g = np.abs(grad)
        a, b, c = g[peak - 1, cols], g[peak, cols], g[peak + 1, cols]
        curvature = a - 2.0 * b + c
        with np.errstate(divide="ignore", invalid="ignore"):
            offset = np.where(curvature < 0.0, 0.5 * (a - c) / curvature, 0.0)
        return peak + 0.5 + offset
    # the centroid of the signed gradient: exact for an area-sampled step, and unbiased by noise
    # in the flanks (which would pull a centroid of |gradient| towards the peak sample). The sky's
    # and the sea's own gradients, measured just outside the window, are taken off each side.
    along = (-1,) + (1,) * peak.ndim  # the rows about the peak on a new first axis
    k = np.arange(-window, window + 1).reshape(along)
    sign = np.sign(grad[peak, cols])
    g = grad[peak[None] + k, cols] * sign[None]
    flank = np.arange(1, FLANK_PX + 1).reshape(along)
    above = (grad[peak[None] - window - flank, cols] * sign[None]).mean(axis=0)
    below = (grad[peak[None] + window + flank, cols] * sign[None]).mean(axis=0)
    g = g - np.where(k < 0, above, np.where(k > 0, below, 0.5 * (above + below)))
    total = g.sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        centroid = (g * k).sum(axis=0) / total
    return peak + 0.5 + np.where(total > 0.0, centroid, 0.0)


def edge_points(image, columns=None, smooth_px=1.0, window_px=5, subpixel="centroid", min_snr=5.0) -> EdgePoints:
    """Sub-pixel horizon edge in each column of a grey image.

    Parameters
    ----------
    image : ndarray
        (H, W) grey image, any real dtype.
    columns : array_like of int, optional
        Columns to search; all by default.
    smooth_px : float
        Standard deviation of the Gaussian smoothing down each column before differencing;
        0 for none. [px]
    window_px : int
        Half-width of the centroid window around the gradient peak. [px]
    subpixel : {"centroid", "parabolic", "none"}
        "centroid": first moment of the signed gradient over the window (default; exact for an
        area-sampled step); "parabolic": vertex of the parabola through the gradient peak and its
        neighbours (pixel-locked by up to 0.17 px on a sharp edge, 0.07 px after 1 px smoothing);
        "none": the pixel boundary of the largest step, the whole-pixel edge Naus 2019 assumes.

    Returns
    -------
    EdgePoints
    """
    if subpixel not in SUBPIXEL:
        raise ValueError(f"subpixel must be one of {SUBPIXEL}")
    img = np.asarray(image, dtype=np.float32)
    if img.ndim != 2:
        raise ValueError("edge_points needs a single-channel image")
    h, w = img.shape
    cols = np.arange(w) if columns is None else np.asarray(columns, dtype=int)
    window = max(1, int(window_px))
    guard = window + FLANK_PX + 2 + (int(math.ceil(3.0 * smooth_px)) if smooth_px > 0 else 0)
    if w > COARSE_WIDTH_PX:
        centres, factor = _coarse_band_centres(img, cols, smooth_px)
        half = factor + guard
        start = np.clip(np.rint(centres).astype(int) - half, 0, max(0, h - 2 * half - 1))
        length = min(h, 2 * half + 1)
        stack = img[start[None, :] + np.arange(length)[:, None], cols[None, :]]
    else:
        start = np.zeros(cols.size, dtype=int)
        stack = img[:, cols]
    grad = np.diff(_smooth_columns(np.ascontiguousarray(stack), smooth_px), axis=0)
    lo, hi = window + FLANK_PX + 1, grad.shape[0] - window - FLANK_PX - 1
    if hi <= lo:
        raise ValueError("image too small to search for an edge")
    peak = lo + np.argmax(np.abs(grad[lo:hi]), axis=0)
    strength = np.abs(grad[peak, np.arange(cols.size)])
    offset = _refine(grad, peak, window, subpixel)
    noise = 1.4826 * float(np.median(np.abs(grad)))
    valid = (strength > min_snr * noise) & np.isfinite(offset) & (offset > lo) & (offset < hi)
    return EdgePoints(
        columns_px=cols.astype(float),
        rows_px=start + offset,
        strength=strength,
        noise=noise,
        valid=valid,
    )
