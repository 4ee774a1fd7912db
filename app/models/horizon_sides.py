"""What lies on either side of a candidate horizon line: the sky just above it, and the water
between the glints just below it.

:func:`not_sky_above` tells a line under a band of glitter, haze or land from one under the sky;
:func:`water_contrast` and :func:`sea_between_glints_or_raise` tell glitter on sea from glints
scattered over the sky's colour. :mod:`app.models.horizon_sea_sky` judges its lines by them.
"""

import cv2
import numpy as np


def sea_between_glints_or_raise(sea: np.ndarray, cols: np.ndarray) -> None:
    share = float(np.mean(sea[cols]))
    if share < MIN_SEA_BETWEEN_GLINTS:
        raise ValueError(
            f"between the glints just below the textured boundary lies the sky's colour at {100.0 * (1.0 - share):.0f} % "
            "of its columns: glitter or spray covers the horizon, which is not told apart"
        )


MIN_SEA_BETWEEN_GLINTS = 0.75
"""Smallest share of a texture-cue boundary's inlier columns whose water between the glints just
below it is not the sky's colour (:func:`water_contrast`). Measured: 0.84 to 0.97 on the shared
shore photos with glitter up to the horizon, 0.52 to 0.55 on rendered frames whose glints (40 % of
the pixels) reach 8 px over the true horizon into the sky's colour; three quarters lies between,
a choice on those few cases, not a calibrated bound. [-]"""


def water_contrast(image: np.ndarray, line_rows: np.ndarray, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Per column, how far the water between the glints just below a line is from the sky above it.

    Returns
    -------
    tuple of ndarray
        (W,) the lower quartile, over 2 to 8 px below the line and its block of 9 columns, of each pixel's colour
        distance from the sky's mean (4 to 12 px above), and (W,) the same quartile in the sky
        itself (its noise). [image units]

    Notes
    -----
    Glints are the brighter (or darker) pixels; the lower quartile is the water between them as
    long as they cover less than three quarters of the pixels. Glitter up to the horizon is glints
    on sea whose own colour differs from the sky's; glints scattered over the sky's colour (spray,
    or glitter reaching over a horizon that cannot be seen) leave the quartile at the sky's.
    """
    h, w = image.shape[:2]
    pix = image.reshape(h, w, -1)
    cols = np.arange(w)

    def rows_at(first_px, last_px):
        # gathered, then converted: a 12 MP frame is not converted whole for a few rows
        offsets = np.arange(round(first_px * scale), round(last_px * scale) + 1)
        idx = np.clip(np.rint(line_rows[None, :] + offsets[:, None]).astype(int), 0, h - 1)
        return pix[idx, cols[None, :]].astype(np.float32)

    sky, below = rows_at(-12, -4), rows_at(2, 8)
    level = cv2.blur(sky.mean(axis=0)[None], (9, 1), borderType=cv2.BORDER_REPLICATE).reshape(w, -1)

    def quartile(block):
        # over the rows and a block of 9 columns, each column given its block's
        d = np.linalg.norm(block - level[None], axis=2)
        n = -(-w // 9)
        padded = np.pad(d, ((0, 0), (0, 9 * n - w)), mode="edge").reshape(d.shape[0], n, 9)
        q = np.percentile(padded.transpose(1, 0, 2).reshape(n, -1), 25.0, axis=1)
        return np.repeat(q, 9)[:w]

    return quartile(below), quartile(sky)


MAX_NOT_SKY_ABOVE = 0.15
"""Largest share of a boundary's inlier columns that may have something other than the sky just
above it (:func:`not_sky_above`). On the shared shore photos, along the annotated horizon: 0 to
0.01 on the clean frames, 0 to 0.11 on those with glitter up to the horizon (0.31 on v21, whose
source has a red line drawn across the horizon); 10 px below it, 0.84 to 1 on the clean frames
and 0.22 to 0.75 on the glitter ones. [-]"""


SKY_CHANGE = 0.5
"""A column's colour just above the line differs from the sky higher up by more than this share
of the sky-sea contrast: something other than sky lies there. [-]"""


def not_sky_above(image: np.ndarray, line_rows: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """(W,) True where the colour 4 to 12 px above the line differs from the sky's, H/24 to H/12
    above it, by more than :data:`SKY_CHANGE` times the sky-sea contrast 4 to 12 px below: the
    line then runs under a band of glitter, haze or land, not under the sky.

    Each row is averaged over 9 columns first, so glitter's single bright pixels do not count.
    The contrast is the larger of the distance between the sky's and the sea's mean colours and
    the sea's pixels' mean distance from the sky's colour (:func:`_sea_spread`): where glints
    brighter than the sky lie on water darker than it, the two means can be close although every
    pixel below differs from the sky, and the first alone made the gate refuse a faint haze over
    the sky as if it were a band of sea (v23 of the shared photos: 19 % of the columns; 0 % so).
    """
    h, w = image.shape[:2]
    cols = np.arange(w)
    pix = image.reshape(h, w, -1)

    def band(first_px, last_px, averaged=True):
        # at most 16 rows, evenly spread: the sky's mean colour over H/24 rows of a 12 MP frame
        # needs no more, and gathering them all would cost more than the rest of the refinement
        offsets = np.unique(np.rint(np.linspace(first_px, last_px - 1, min(16, last_px - first_px))).astype(int))
        idx = np.clip(np.rint(line_rows[None, :] - offsets[:, None]).astype(int), 0, h - 1)
        rows = pix[idx, cols[None, :]].astype(np.float32)
        if averaged:
            rows = cv2.blur(rows, (9, 1), borderType=cv2.BORDER_REPLICATE)
        return rows.reshape(len(offsets), w, -1)

    near = band(round(4 * scale), round(13 * scale)).mean(axis=0)
    sea_pixels = band(round(-12 * scale), round(-3 * scale), averaged=False)
    sky = band(max(14, h // 24), max(30, h // 12)).mean(axis=0)
    sea = cv2.blur(sea_pixels, (9, 1), borderType=cv2.BORDER_REPLICATE).reshape(sea_pixels.shape).mean(axis=0)
    contrast = np.maximum(np.maximum(np.linalg.norm(sky - sea, axis=1), _sea_spread(sea_pixels, sky)), 1.0)
    return np.linalg.norm(near - sky, axis=1) > SKY_CHANGE * contrast


def _sea_spread(sea_pixels: np.ndarray, sky: np.ndarray) -> np.ndarray:
    """(W,) the sea band's pixels' mean colour distance from the sky's colour, averaged over 9
    columns: the contrast a pixel below shows, which glitter's bright and dark pixels do not cancel."""
    w = sky.shape[0]
    spread = np.linalg.norm(sea_pixels - sky[None], axis=2).mean(axis=0)
    return cv2.blur(spread.reshape(1, w), (9, 1), borderType=cv2.BORDER_REPLICATE)[0]
