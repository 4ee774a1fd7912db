"""The sea horizon as the line where fine texture starts under a smooth sky: the cue for glitter.

Sun glitter makes the sea just below the horizon brighter than the sky in places and darker in
others, so the brightness and colour cues of :mod:`app.models.horizon_sea_sky` see no single
sky-to-sea step there. The texture still tells them apart: glints are high-frequency, the sky is
smooth. This module finds the straight line with a smooth region above and a textured one below:

1. **Step map** (:func:`texture_step`): the log of the texture (:func:`app.models.horizon_region.with_texture`,
   the local mean absolute Laplacian of the log grey level), averaged along the row over a few
   columns; per row, its mean over the rows just below minus its mean over the rows just above.
   A horizon over glitter is a rise of several units (a factor of ten and more in texture); the
   glitter's own rows rise and fall by about one.
2. **Candidates and a robust line** (:func:`texture_line`): each column group's strongest rises
   with the frame's smoothest texture above them (the sky, not the calm water between glints), and
   RANSAC over them (:func:`app.models.horizon_robust_fit.robust_line`).

The line is only a seed: :func:`first_departure_rows` refines it on the full frame, column by
column, and :func:`app.models.horizon_sea_sky.sea_sky_boundary` refuses where the two cues disagree.
"""

from dataclasses import dataclass

import cv2
import numpy as np

from app.models.horizon_robust_fit import BoundaryCandidates, robust_line

STEP_ROWS = 4
"""Rows on each side of a row whose mean log texture make the step. [px of the search copy]"""
GROUP_COLUMNS = 8
"""Columns averaged into one column of the step map; glitter's single glints do not make a row. [px]"""
MIN_STEP = 1.0
"""Smallest rise of the log texture a candidate needs: e^1.5, 4.5 times the texture above. [-]"""
SKY_ROWS = 12
"""Rows above a candidate (past :data:`STEP_ROWS`) whose mean log texture must be as smooth as the sky's. [px]"""
SKY_MARGIN = 1.0
"""How much rougher than the frame's 10th percentile of log texture the rows above may be: e^1 = 2.7 times. [-]"""
TEXTURE_FLOOR_QUANTILE = 25.0
"""Percentile of the texture added before the log, so JPEG's flat blocks (texture 0) do not make
the log of the sky noise. [%]"""


@dataclass(frozen=True)
class TextureLine:
    """The texture cue's line on the search copy, row = intercept + slope col, and what it rests on.

    ``n_columns`` column groups on it of ``n_groups`` [-]; ``step``: the median rise of the log
    texture at them [-]; ``separation``: of the log texture just above and just below, in pooled
    standard deviations [-].
    """

    slope: float
    intercept: float
    n_columns: int
    n_groups: int
    step: float
    separation: float


def log_texture(texture: np.ndarray, group: int = GROUP_COLUMNS) -> np.ndarray:
    """(H, W // group) log of the texture averaged over each group of ``group`` columns. [-]"""
    h, w = texture.shape
    wg = w // group
    floor = float(np.percentile(texture, TEXTURE_FLOOR_QUANTILE)) + 1e-4
    grouped = texture[:, : wg * group].reshape(h, wg, group).mean(axis=2)
    return np.log(grouped + floor)


def texture_step(log_tex: np.ndarray, rows: int = STEP_ROWS) -> tuple[np.ndarray, np.ndarray]:
    """Per row r, the mean log texture of rows [r, r + rows) minus that of [r - rows, r), and the mean
    of the :data:`SKY_ROWS` rows above those, [r - rows - SKY_ROWS, r - rows); NaN within reach of the
    edges. The boundary of row r is between rows r - 1 and r. [-]"""
    h, w = log_tex.shape
    cum = np.concatenate([np.zeros((1, w)), np.cumsum(log_tex, axis=0)], axis=0)
    step = np.full((h, w), np.nan)
    sky = np.full((h, w), np.nan)
    r = np.arange(rows + SKY_ROWS, h - rows + 1)
    step[r] = (cum[r + rows] - cum[r]) / rows - (cum[r] - cum[r - rows]) / rows
    sky[r] = (cum[r - rows] - cum[r - rows - SKY_ROWS]) / SKY_ROWS
    return step, sky


def texture_line(texture: np.ndarray, threshold_px: float, seed: int = 0) -> TextureLine:
    """The straight line below which the texture rises from the sky's to the sea's, on a search copy.

    Parameters
    ----------
    texture : ndarray
        (H, W) texture of the search copy (the last channel of
        :func:`app.models.horizon_region.with_texture`). [-]
    threshold_px : float
        RANSAC consensus distance. [px]
    seed : int
        Seed of the RANSAC sampling.

    Returns
    -------
    TextureLine
        Through the column groups' candidates nearest the RANSAC line (least squares, trimmed).

    Raises
    ------
    ValueError
        Fewer than ten column groups with a rise from a sky-smooth texture, or none on one line.
    """
    log_tex = log_texture(texture)
    step, sky = texture_step(log_tex)
    smooth = np.percentile(log_tex, 10.0)
    ok = np.isfinite(step) & (step >= MIN_STEP) & (sky <= smooth + SKY_MARGIN)
    score = np.where(ok, step, 0.0)
    # local maxima down the column, so one rise gives one candidate
    padded = np.pad(score, ((2, 2), (0, 0)))
    peak = ok & (score >= np.max([padded[k : k + score.shape[0]] for k in range(5)], axis=0))
    score = np.where(peak, score, 0.0)
    h, wg = score.shape
    k = 3
    idx = np.argpartition(-score, k - 1, axis=0)[:k]
    f = np.take_along_axis(score, idx, axis=0)
    present = f > 0
    centres = (np.arange(wg) + 0.5) * GROUP_COLUMNS - 0.5
    cand = BoundaryCandidates(
        columns_px=np.broadcast_to(centres, idx.shape).copy(),
        # the rise is between rows idx - 1 and idx
        rows_px=np.where(present, idx - 0.5, np.nan),
        fall=np.where(present, f, 0.0),
        peak=idx,
        noise=1.0,
        profile=np.zeros((1, wg)),
        band_top_px=np.zeros(wg),
        separation=0.0,
    )
    if int(present.any(axis=0).sum()) < 10:
        raise ValueError("fewer than ten columns where the texture rises under a smooth sky")
    cols, rows, falls = robust_line(cand, texture.shape[1], threshold_px, seed)
    b, a = np.polyfit(cols, rows, 1)
    line = a + b * centres
    above, below = _beside(log_tex, line, -1), _beside(log_tex, line, 1)
    pooled = np.sqrt(0.5 * (np.var(above) + np.var(below))) + 1e-6
    return TextureLine(
        slope=float(b),
        intercept=float(a),
        n_columns=int(cols.size),
        n_groups=wg,
        step=float(np.median(falls)),
        separation=float((np.mean(below) - np.mean(above)) / pooled),
    )


def _beside(log_tex: np.ndarray, line_rows: np.ndarray, sign: int) -> np.ndarray:
    """Each column group's mean log texture over :data:`STEP_ROWS` rows, one row clear of the line,
    above it (sign -1) or below it (sign +1). [-]"""
    h, wg = log_tex.shape
    first = np.rint(line_rows).astype(int) + (-STEP_ROWS - 1 if sign < 0 else 1)
    idx = np.clip(first[None, :] + np.arange(STEP_ROWS)[:, None], 0, h - 1)
    return log_tex[idx, np.arange(wg)[None, :]].mean(axis=0)


SKY_FIT_ROWS = (28, 12)
"""Rows above the seed line, from the first to the second, to which each column's sky colour is
fitted as a straight line in the row (the sky brightens towards the horizon). [px at 1080 rows]"""
SEARCH_ROWS = (16, 10)
"""Rows above and below the seed line in which the first departure from the sky is looked for. [px at 1080 rows]"""


def _across(width_px: int) -> int:
    """Odd number of columns each row is averaged over: 9 at 1280 px, a constant share of the width,
    so glints resampled to a larger frame are averaged over the same stretch of the horizon. [px]"""
    return max(9, round(9 * width_px / 1280)) | 1


def first_departure_rows(image: np.ndarray, seed_rows_px: np.ndarray, contrast: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """Per column, where the sky stops going down: its colour first departs from the sky's by half
    the water's contrast, and stays so for two more rows.

    Parameters
    ----------
    image : ndarray
        (H, W) grey or (H, W, C) colour frame.
    seed_rows_px : ndarray
        (W,) the texture cue's line on the frame. [px]
    contrast : ndarray
        (W,) the water's departure from the sky (:func:`app.models.horizon_sides.water_contrast`). [image units]
    scale : float
        :func:`app.models.horizon_boundary.pixel_scale` of the frame. [-]

    Returns
    -------
    ndarray
        (W,) the boundary row, half-way between the last sky row and the first sea row by linear
        interpolation of the departure (NaN where none departs in reach). [px]

    Notes
    -----
    Each row is averaged over 9 columns first. The sky is extrapolated from a straight-line fit of
    its colour over :data:`SKY_FIT_ROWS` above the seed, so the brightening of a hazy sky towards
    the horizon is not a departure. The water between the glints, or a band of dark far sea above
    the first glints, departs by the contrast; the glints by more.
    """
    h, w = image.shape[:2]
    cols = np.arange(w)
    offsets = np.arange(-round(SKY_FIT_ROWS[0] * scale), round(SEARCH_ROWS[1] * scale) + 1)
    base = np.rint(seed_rows_px).astype(int)
    idx = np.clip(base[None, :] + offsets[:, None], 0, h - 1)
    # only the strip of rows the reach spans is converted and averaged along its rows
    top, bottom = int(idx.min()), int(idx.max()) + 1
    strip = image[top:bottom].reshape(bottom - top, w, -1).astype(np.float32)
    pix = cv2.blur(strip, (_across(w), 1), borderType=cv2.BORDER_REPLICATE).reshape(bottom - top, w, -1)
    block = pix[idx - top, cols[None, :]]  # (R, W, C)
    fit = offsets <= -round(SKY_FIT_ROWS[1] * scale)
    x = offsets[fit].astype(np.float32)
    xm = x.mean()
    ys = block[fit]
    slope = ((x - xm)[:, None, None] * (ys - ys.mean(axis=0))).sum(axis=0) / ((x - xm) ** 2).sum()
    sky = ys.mean(axis=0)[None] + slope[None] * (offsets[:, None, None] - xm)
    d = np.linalg.norm(block - sky, axis=2)  # (R, W)
    search = offsets >= -round(SEARCH_ROWS[0] * scale)
    half = 0.5 * contrast[None, :]
    over = d > half
    run = over[2:] & over[1:-1] & over[:-2]
    run = np.concatenate([run, np.zeros((2, w), bool)], axis=0) & search[:, None]
    run[0] = False
    any_run = run.any(axis=0)
    first = np.argmax(run, axis=0)
    d0, d1 = d[first - 1, cols], d[first, cols]
    frac = np.clip((half[0] - d0) / np.maximum(d1 - d0, 1e-6), 0.0, 1.0)
    # the crossing between the last sky row and the first sea row
    return np.where(any_run, base + offsets[first - 1] + frac, np.nan)
