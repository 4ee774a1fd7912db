"""The sea horizon as the boundary between a sky region and a sea region, robust to what covers it.

Real sea photographs have more edges than the horizon: a coast or a breakwater, ships and masts,
the bow, wave crests, glitter, a hazy sky that fades into the sea. The strongest edge of a column is
often one of these. :func:`sea_sky_boundary` finds the horizon in steps, each cheap enough for a
12 MP frame well under a second on two cores, each in its own module:

1. **Region model** (:mod:`app.models.horizon_region`): the straight lines that best split a copy
   about 128 px wide into two homogeneous regions of colour and texture (Ettinger et al. 2003,
   eq. (1), and Fisher's separation of the two regions' means).
2. **Boundary points** (:mod:`app.models.horizon_boundary`): along each line, each column's
   strongest sky-to-sea falls in a band, with sky-like and smooth rows above them.
3. **Robust line** (:mod:`app.models.horizon_robust_fit`): RANSAC over the candidates, then
   each column's candidate nearest a gently bowed curve, and a trimmed least-squares line. Columns
   where something covers the horizon give no inlier, so the line follows the open-sea stretches
   and runs on behind the cover.
4. **Quality gates** (here): of the lines with a boundary over a fifth of the width and a fall
   :data:`MIN_FALL_SNR` times the noise, the highest is refined on the full frame and refused where
   what lies just above it is not the sky (:func:`not_sky_above`).

Where no region-model line has such a step (sun glitter up to the horizon makes the sea just below
it brighter than the sky in places), the texture cue (:mod:`app.models.horizon_texture`) gives the
line below which fine texture starts under a smooth sky; it is refined by each column's first
departure from the sky, and kept only where both cues agree and the water between the glints
below is not the sky's colour (:func:`water_contrast`).

All rows and columns are pixel centres at integers, rows growing downwards, as in
:mod:`app.models.horizon_image`.
"""

from dataclasses import dataclass

import cv2
import numpy as np

from app.models.horizon_boundary import (
    MAX_TEXTURE_RATIO,
    _boundary_points_in_strip,
    _texture_ratio,
    boundary_points,
    coarse_copy,
    open_sea_columns,
    pixel_scale,
)
from app.models.horizon_region import RegionLine, region_lines, with_texture
from app.models.horizon_robust_fit import MAX_BOW, BoundaryCandidates, refine_boundary, robust_line
from app.models.horizon_sides import MAX_NOT_SKY_ABOVE, not_sky_above, sea_between_glints_or_raise, water_contrast
from app.models.horizon_texture import STEP_ROWS, first_departure_rows, texture_line

MIN_OPEN_TO_CHOOSE = 0.2
"""Share of the width with sky over sea a region-model line needs to be a horizon candidate. [-]"""


MIN_FALL_SNR = 6.0
"""Median sky-to-sea fall at a candidate's inliers over the band's noise it needs. [-]"""


@dataclass(frozen=True)
class SeaSkyBoundary:
    """The chosen sky-sea boundary: its inlier points and what they rest on.

    ``columns_px``, ``rows_px``: the inliers, one per column at most [px]; ``open_sea``: (W,) the
    columns where the fitted line has sky above and sea below; ``separation``: of the local sky and
    sea classes [-]; ``fall_snr``: median fall at the inliers over the band's noise [-];
    ``lines_tried``: region-model lines examined; ``glitter``: the line is the sky's lower edge over
    glitter up to the horizon (the texture cue), which the quality gates give a systematic error
    (:data:`app.models.horizon_quality.GLITTER_ROLL_DEG`).
    """

    columns_px: np.ndarray
    rows_px: np.ndarray
    open_sea: np.ndarray
    separation: float
    fall_snr: float
    lines_tried: int
    glitter: bool = False


SEARCH_WIDTH_PX = 640
"""Width of the copy on which the region model's lines are turned into candidate boundaries and
judged; only the chosen one is refined on the full frame (coarse to fine). [px]"""


def _judge(image, texture, line, threshold, seed, coarse):
    """The boundary of one region-model line on the search copy: (fitted slope, intercept, open share,
    fall SNR, texture ratio), or None where it has too few candidates."""
    w = image.shape[1]
    try:
        cand = boundary_points(image, line, coarse=coarse)
        cols, rows, falls = robust_line(cand, w, threshold, seed)
    except ValueError:
        return None
    b, a = np.polyfit(cols, rows, 1)
    line_rows = a + b * np.arange(w)
    open_sea = open_sea_columns(cand, line_rows)
    open_sea[np.setdiff1d(np.arange(w), cols.astype(int))] = False
    return b, a, float(open_sea.mean()), float(np.median(falls) / cand.noise), _texture_ratio(texture, line_rows)


def sea_sky_boundary(image: np.ndarray, threshold_px: float | None = None, seed: int = 0) -> SeaSkyBoundary:
    """Sky-sea boundary points of a frame, from the best of the region model's lines.

    Parameters
    ----------
    image : ndarray
        (H, W) grey or (H, W, 3) BGR image.
    threshold_px : float, optional
        Inlier distance on the full frame; by default max(1.5, H / 400). [px]
    seed : int
        Seed of the RANSAC sampling.

    Returns
    -------
    SeaSkyBoundary
        Of the region-model lines whose band holds a straight boundary with sky above and sea below
        over at least a fifth of the width, with a fall at least :data:`MIN_FALL_SNR` times the
        noise, the highest: the sea's own edges (a beach, a line of breakers, the edge of a glitter
        patch) lie below the horizon, and the sky's faint gradients do not reach that contrast.
        The lines are judged on a copy :data:`SEARCH_WIDTH_PX` wide; the chosen one is refined on
        the full frame in a narrow band (:func:`refine_boundary`), where its separation, fall SNR
        and open-sea columns are measured.

    Raises
    ------
    ValueError
        No line of the region model has such a boundary; the message says what was best.
    """
    h, w = image.shape[:2]
    threshold = threshold_px if threshold_px is not None else max(1.5, h / 400.0)
    factor = max(1, w // SEARCH_WIDTH_PX)
    hs, ws = h // factor, w // factor
    # an exact factor (the last few rows and columns left out) keeps OpenCV's area average on its
    # fast integer path: a 12 MP frame reduced by 7.003 instead of 7 costs ten times as long
    search = image if factor == 1 else cv2.resize(image[: hs * factor, : ws * factor], (ws, hs), interpolation=cv2.INTER_AREA)
    fy = float(factor)
    # texture on log intensity, so photon noise (brighter in the sky, relatively weaker) reads as
    # less texture in a bright sky than in a darker sea, and glitter as much more
    stacked = with_texture(search)
    lines = region_lines(search)
    coarse = coarse_copy(search)
    found, best_open, textured_sky = [], 0.0, False
    for line in lines:
        judged = _judge(stacked, stacked[..., -1], line, max(1.5, threshold / fy), seed, coarse)
        if judged is None:
            continue
        b, a, open_share, fall_snr, texture_ratio = judged
        best_open = max(best_open, open_share)
        if texture_ratio > MAX_TEXTURE_RATIO:
            # more texture just above than just below: the sea (glitter, waves) lies above the line
            textured_sky = True
            continue
        if open_share >= MIN_OPEN_TO_CHOOSE and fall_snr >= MIN_FALL_SNR:
            found.append((a + b * (ws - 1) / 2.0, b, a))
    scale = pixel_scale(h)
    if found:
        _, b, a = min(found)
        return _on_frame(image, b, a, factor, threshold, coarse, scale, len(lines))
    # no brightness or colour step: glitter up to the horizon? The texture's rise under a smooth sky
    try:
        seed_line = texture_line(stacked[..., -1], max(1.5, threshold / fy), seed)
    except ValueError:
        seed_line = None
    if seed_line is None or seed_line.n_columns < MIN_TEXTURE_COLUMNS * seed_line.n_groups or seed_line.step < MIN_GLITTER_STEP:
        if textured_sky:
            raise ValueError(
                "the straight boundaries found have glitter or waves above them, not a smooth sky: "
                "the sky-sea boundary itself is not told apart (glare on the sea?)"
            )
        raise ValueError(
            f"no straight boundary with sky above and sea below: at best over {100.0 * best_open:.0f} % of the width"
        )
    return _texture_on_frame(image, seed_line, factor, threshold, scale, len(lines), seed)


MIN_TEXTURE_COLUMNS = 0.5
"""Share of the column groups whose texture rise lies on the texture cue's line for that line to
seed the full-frame refinement; the same share as the quality gate's inliers
(:data:`app.models.horizon_detect.MIN_INLIER_FRACTION`). [-]"""


MIN_GLITTER_STEP = 1.6
"""Smallest median rise of the log texture (:class:`app.models.horizon_texture.TextureLine`) at
which the texture cue is tried: glitter, whose texture is e^1.6 = 5 times the sky's and more.
Measured: 1.7 to 2.8 on the shared shore photos with glitter up to the horizon, 1.1 to 1.5 on
their clean frames (the sky-sea edge's own texture) and 1.2 on an infrared frame of
FJsRepo/InfML-HDD whose texture starts at a bright band's lower edge, 10 px under the horizon;
a choice between those, not a calibrated bound. [-]"""
MAX_CUE_GAP = 3.0
"""Largest distance, in search-copy rows, by which the refined sky-sea boundary may lie above the
texture cue's line or below it by more than the texture's own reach (:data:`app.models.horizon_texture.STEP_ROWS`),
median over the inliers: the two cues must describe the same boundary. [px]"""


MAX_CUE_TILT_DEG = 0.4
"""Largest angle between the refined sky-sea boundary and the texture cue's line: the two cues
must describe the same boundary along its whole length, not only at its middle. Measured on the
shared shore photos with glitter up to the horizon, at their own size, 1920 x 1080 and 12 MP:
0.10 to 0.25 deg where the line is within 3 px of the annotated horizon (v22, v23), 0.55 to 1.0
deg where the sky's edge was followed into haze over part of the width (v25 to v27 at the larger
sizes, 3 to 9 px off); a choice between those, not a calibrated bound. [deg]"""


def _to_frame(b: float, a: float, factor: float) -> tuple[float, float]:
    """(slope, intercept) on the frame of a search copy's line row = a + b col, ``factor`` times smaller:
    the copy's pixel centre x is the frame's (x + 1/2) f - 1/2. [-, px]"""
    return b, (a + b * (0.5 / factor - 0.5) + 0.5) * factor - 0.5


def _on_frame(image, b, a, factor, threshold, coarse, scale, lines_tried) -> "SeaSkyBoundary":
    """The search copy's line row = a + b col refined on the full frame and judged."""
    h, w = image.shape[:2]
    f = float(factor)
    slope, intercept = _to_frame(b, a, f)
    fine = RegionLine(
        centre_row_px=intercept + slope * (w - 1) / 2.0,
        slope=slope,
        score=0.0,
        band_px=max(2.0 * threshold, 1.5 * f) + MAX_BOW * w,
    )
    cand = _boundary_points_in_strip(image, fine, coarse.scaled(f, h, w), scale)
    cols, rows, falls = refine_boundary(cand, w, (slope, intercept), threshold)
    line_rows = _sky_over_line(image, cols, rows, scale)
    open_sea = open_sea_columns(cand, line_rows)
    open_sea[np.setdiff1d(np.arange(w), cols.astype(int))] = False
    return SeaSkyBoundary(cols, rows, open_sea, cand.separation, float(np.median(falls) / cand.noise), lines_tried)


def _sky_over_line(image, cols, rows, scale) -> np.ndarray:
    """The fitted line's row in every column, or ValueError where what lies just above it is not
    the sky higher up (:func:`not_sky_above`) in more than :data:`MAX_NOT_SKY_ABOVE` of its columns."""
    w = image.shape[1]
    bb, aa = np.polyfit(cols, rows, 1)
    line_rows = aa + bb * np.arange(w)
    foreign = float(np.mean(not_sky_above(image, line_rows, scale)[cols.astype(int)]))
    if foreign > MAX_NOT_SKY_ABOVE:
        raise ValueError(
            f"at {100.0 * foreign:.0f} % of the boundary's columns what lies just above it is not the sky higher up "
            "(a band of glitter or haze over the sea?): that boundary is not the horizon"
        )
    return line_rows


def _texture_on_frame(image, seed_line, factor, threshold, scale, lines_tried, seed=0) -> "SeaSkyBoundary":
    """The texture cue's line refined on the full frame: each column's first departure from the sky
    (:func:`app.models.horizon_texture.first_departure_rows`), RANSAC and the bowed-curve fit over
    them, kept where the cues agree within :data:`MAX_CUE_GAP` and the water between the glints
    below is not the sky's colour (:func:`water_contrast`)."""
    h, w = image.shape[:2]
    f = float(factor)
    slope, intercept = _to_frame(seed_line.slope, seed_line.intercept, f)
    cols = np.arange(w)
    seed_rows = intercept + slope * cols
    water, sky_noise = water_contrast(image, seed_rows, scale)
    sea_between_glints_or_raise(water > np.maximum(3.0 * sky_noise, 2.0), cols)
    # the sky stops where the far sea's water starts, which may be a band of dark water above the
    # first glints: a pixel is sea from half the water's departure from the sky, not half the glints'
    contrast = np.maximum(cv2.blur(water[None].astype(np.float32), (65, 1), borderType=cv2.BORDER_REPLICATE)[0], 3.0)
    first = first_departure_rows(image, seed_rows, contrast, scale)
    found = np.isfinite(first)
    cand = BoundaryCandidates(
        columns_px=cols[None].astype(float),
        rows_px=first[None],
        fall=np.where(found, contrast, 0.0)[None],
        peak=np.zeros((1, w), int),
        noise=1.0,
        profile=np.zeros((1, w)),
        band_top_px=np.zeros(w),
        separation=seed_line.separation,
    )
    c_in, r_in, _ = robust_line(cand, w, threshold, seed)
    gap = float(np.median(r_in - seed_rows[c_in.astype(int)]) / f)
    if abs(gap) > MAX_CUE_GAP + STEP_ROWS:
        raise ValueError(
            f"the texture's rise under a smooth sky and the sky's lower edge lie {abs(gap) * f:.0f} px apart: "
            "the two cues do not describe one horizon (glitter or haze over it?)"
        )
    b, a = np.polyfit(c_in, r_in, 1)
    tilt = abs(np.degrees(np.arctan(b) - np.arctan(slope)))
    if tilt > MAX_CUE_TILT_DEG:
        raise ValueError(
            f"the sky's lower edge tilts {tilt:.1f} deg from the texture's rise under a smooth sky: "
            "the two cues do not describe one horizon (glitter or haze over part of it?)"
        )
    c_in, r_in, _ = refine_boundary(cand, w, (b, a), threshold)
    line_rows = _sky_over_line(image, c_in, r_in, scale)
    water, sky_noise = water_contrast(image, line_rows, scale)
    sea = water > np.maximum(3.0 * sky_noise, 2.0)
    sea_between_glints_or_raise(sea, c_in.astype(int))
    open_sea = np.zeros(w, bool)
    open_sea[c_in.astype(int)] = sea[c_in.astype(int)]
    snr = float(np.median(water[c_in.astype(int)] / np.maximum(sky_noise[c_in.astype(int)], 0.5)))
    return SeaSkyBoundary(c_in, r_in, open_sea, seed_line.separation, snr, lines_tried, glitter=True)
