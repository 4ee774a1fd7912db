"""Candidate sky-sea boundary points along a region-model line, and the columns with open sea.

Along a line of :mod:`app.models.horizon_region`, a band of the image is turned into a profile
down each column, 1 for the sky and 0 for the sea: either its projection onto Fisher's
discriminant of the local sky and sea classes, or (on the full frame) each pixel's likeness to
the sky of its stretch of the width (:func:`_local_sky`), so glare brighter than the sky and dark
water both read as sea. Each column's strongest falls in the band are the candidates, kept where
the rows just above are sky-like and no more textured than those below: the first departure from
the sky, not the strongest edge inside glitter. :func:`open_sea_columns` says where a fitted line
has sky above and sea below.

Rows and columns are pixel centres at integers, rows growing downwards.
"""

import math
from dataclasses import dataclass, replace

import cv2
import numpy as np

from app.models.horizon_edges import _refine, _smooth_columns
from app.models.horizon_region import COARSE_WIDTH_PX, RegionLine, with_texture
from app.models.horizon_robust_fit import BoundaryCandidates, median, percentile

CANDIDATES_PER_COLUMN = 3
"""Falls kept per column as horizon candidates. [-]"""


MAX_TEXTURE_RATIO = 1.5
"""Most texture (mean |Laplacian|) just above a candidate over just below it: above a horizon is sky. [-]"""


LOCAL_CLASS_ROWS = 6
"""Rows of the coarse copy on each side of the line that make the local sky and sea classes. [px]"""


REFERENCE_ROWS = 1080
"""Frame height up to which the full-frame refinement's pixel reaches (the smoothing down a column,
the sky and texture tests above a candidate, the not-the-sky test) hold as they are; a taller
frame scales them, and the quality gates of :mod:`app.models.horizon_detect` their pixel bounds, by
:func:`pixel_scale`. They were set on the shared shore photos at 720 rows and hold on the same
photos resampled to 1920 x 1080 (``make bench-photos``); resampled to 12 MP, where the horizon's
blur spans 3.6 times the rows, unscaled they refuse all but two of them. A lens good enough for
a 12 MP sensor blurs about the same share of the field as one for a smaller sensor, which is what
the scaling assumes (a sharper lens only narrows the edge, which none of the tests needs wide). [px]"""


def pixel_scale(height_px: int) -> float:
    """How many times :data:`REFERENCE_ROWS` a frame's height is, at least 1. [-]"""
    return max(1.0, height_px / REFERENCE_ROWS)


SKY_SEGMENTS = 8
"""Stretches of the width that each have their own sky colour and sky-sea contrast in the
full-resolution profile (:func:`_local_sky`). Along one horizon the sky brightens towards the sun
and the water beneath turns from dark sea to glare, so one colour pair for the whole width misreads
a part of it; eight stretches still give each class about a hundred pixels of the coarse copy
(16 columns by :data:`LOCAL_CLASS_ROWS` rows). [-]"""


@dataclass(frozen=True)
class CoarseCopy:
    """An area-averaged copy of a whole frame, about :data:`COARSE_WIDTH_PX` wide, from which the
    local sky and sea classes beside a line are read; ``height_px``, ``width_px`` are the frame's. [px]"""

    pixels: np.ndarray
    height_px: int
    width_px: int
    factor_y: float
    factor_x: float

    def scaled(self, factor: float, height_px: int, width_px: int) -> "CoarseCopy":
        """The same copy as one of a frame ``factor`` times larger, ``height_px`` by ``width_px``."""
        return CoarseCopy(self.pixels, height_px, width_px, self.factor_y * factor, self.factor_x * factor)


def coarse_copy(image: np.ndarray) -> CoarseCopy:
    """The :class:`CoarseCopy` of an (H, W) or (H, W, C) frame, float32 (C at most 4); its pixel i
    covers the frame's rows from i f_y to (i + 1) f_y. [px]"""
    h, w = image.shape[:2]
    factor = max(1.0, w / COARSE_WIDTH_PX)
    small = cv2.resize(image, (max(8, int(round(w / factor))), max(8, int(round(h / factor)))), interpolation=cv2.INTER_AREA)
    small = small.reshape(small.shape[0], small.shape[1], -1).astype(np.float32)
    return CoarseCopy(small, h, w, h / small.shape[0], w / small.shape[1])


def _local_classes(coarse: CoarseCopy, line: RegionLine, top_px: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Masks of the coarse copy's sky class (:data:`LOCAL_CLASS_ROWS` coarse rows above the line,
    a row's height and a pixel clear of it) and sea class (as far below), and each coarse pixel's
    signed distance below the line; ``line`` is on the rows of a strip starting at frame row ``top_px``. [px]"""
    small, w, fy, fx = coarse.pixels, coarse.width_px, coarse.factor_y, coarse.factor_x
    hs, ws = small.shape[:2]
    rows = (np.arange(hs)[:, None] + 0.5) * fy - 0.5
    cols = (np.arange(ws)[None, :] + 0.5) * fx - 0.5
    d = rows - (top_px + line.centre_row_px + line.slope * (cols - (w - 1) / 2.0))
    margin = 1.0 * fy + 1.0
    reach = LOCAL_CLASS_ROWS * fy
    return (d < -margin) & (d > -margin - reach), (d > margin) & (d < margin + reach), d


def _local_sky(coarse: CoarseCopy, line: RegionLine, top_px: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Per column, the sky's colour just above the line and the sky-sea contrast.

    Returns
    -------
    tuple of ndarray
        (W, C) the mean colour of the sky class (the :data:`LOCAL_CLASS_ROWS` coarse rows above the
        line) and (W,) the median distance of the sea class's pixels from it, each from the
        :data:`SKY_SEGMENTS` stretch of the width the column is in, linearly interpolated between
        the stretches' centres. [image units]

    Notes
    -----
    A stretch without enough sky takes the whole line's sky; a contrast is at least a quarter of
    the median stretch's (and 1 unit), so a stretch where land or a hull meets the sky in the
    sky's own colour does not turn its noise into falls.
    """
    small, w = coarse.pixels, coarse.width_px
    ws = small.shape[1]
    sky_mask, sea_mask, _ = _local_classes(coarse, line, top_px)
    seg = np.minimum((np.arange(ws) * SKY_SEGMENTS) // ws, SKY_SEGMENTS - 1)
    all_sky = small[sky_mask].mean(axis=0)
    skies, contrasts = [], []
    for k in range(SKY_SEGMENTS):
        m = seg[None, :] == k
        sk, se = small[sky_mask & m], small[sea_mask & m]
        sky = sk.mean(axis=0) if len(sk) >= 4 else all_sky
        c = float(median(np.linalg.norm(se - sky, axis=1))) if len(se) >= 4 else 0.0
        skies.append(sky)
        contrasts.append(c)
    contrasts = np.maximum(np.asarray(contrasts), max(1.0, 0.25 * float(median(contrasts))))
    centres = (np.arange(SKY_SEGMENTS) + 0.5) * ws * coarse.factor_x / SKY_SEGMENTS - 0.5
    cols = np.arange(w)
    sky_cols = np.stack([np.interp(cols, centres, np.asarray(skies)[:, c]) for c in range(small.shape[2])], axis=1)
    return sky_cols.astype(np.float32), np.interp(cols, centres, contrasts).astype(np.float32)


def _local_discriminant(coarse: CoarseCopy, line: RegionLine, top_px: float = 0.0) -> tuple[np.ndarray, float, float]:
    """Weights on the image's channels that give 1 for the sky just above the line and 0 below, the
    offset, and the classes' separation in pooled standard deviations (Fisher's distance)."""
    small = coarse.pixels
    sky_mask, sea_mask, d = _local_classes(coarse, line, top_px)
    sky, sea = small[sky_mask], small[sea_mask]
    if len(sky) < 4 or len(sea) < 4:
        sky, sea = small[d < 0], small[d > 0]
    if len(sky) < 2 or len(sea) < 2:
        raise ValueError("no sky or no sea beside the line")
    diff = sky.mean(axis=0) - sea.mean(axis=0)
    nch = small.shape[2]
    pooled = (np.atleast_2d(np.cov(sky.T)) + np.atleast_2d(np.cov(sea.T))).reshape(nch, nch)
    pooled += 1e-6 * (np.trace(pooled) / nch + 1.0) * np.eye(nch)
    fisher = np.linalg.solve(pooled, diff)
    step = float(fisher @ diff)
    if not step > 0.0:
        raise ValueError("sky and sea have the same colour beside the line")
    weights = fisher / step
    offset = float(weights @ sea.mean(axis=0))
    return weights, offset, math.sqrt(step)


def boundary_points(
    image: np.ndarray,
    line: RegionLine,
    smooth_px: float = 1.0,
    across_px: int = 2,
    profile_kind: str = "fisher",
    coarse: CoarseCopy | None = None,
    top_px: float = 0.0,
    scale: float = 1.0,
) -> BoundaryCandidates:
    """The columns' sky-to-sea falls in the band around the region model's line.

    Parameters
    ----------
    image : ndarray
        (H, W, C + 1) channels and texture from :func:`with_texture`.
    line : RegionLine
        From :func:`region_lines`.
    smooth_px : float
        Gaussian smoothing down each column before differencing. [px]
    across_px : int
        Half-width of the box average along each row, which tames glitter and JPEG blocks. [px]
    profile_kind : {"fisher", "sky"}
        "fisher": the projection on Fisher's discriminant of the local sky and sea classes, one for
        the width; "sky": one minus each pixel's colour distance from the sky of its stretch over
        that stretch's sky-sea contrast, clipped at 0 (:func:`_local_sky`). The second reads a sea
        brighter than the sky (glare) and one darker in the same way, and its distance is taken
        pixel by pixel before the row average, so glints cannot average back to the sky's colour.
    coarse : CoarseCopy, optional
        Of the whole frame, for the local sky and sea classes; by default a copy of ``image``.
    top_px : float
        The frame row of ``image``'s first row, where ``image`` is a strip of the frame ``coarse``
        copies. [px]
    scale : float
        :func:`pixel_scale` of the frame: the reaches of the sky and texture tests grow with it. [-]

    Returns
    -------
    BoundaryCandidates
    """
    h, w = image.shape[:2]
    texture_map, image = image[..., -1], image[..., :-1]
    if coarse is None:
        coarse = coarse_copy(image)
    weights, offset, separation = _local_discriminant(coarse, line, top_px)
    half = int(math.ceil(line.band_px)) + 6
    length = min(h, 2 * half + 1)
    cols = np.arange(w)
    centre = line.centre_row_px + line.slope * (cols - (w - 1) / 2.0)
    start = np.clip(np.rint(centre).astype(int) - half, 0, h - length)
    pix = image.reshape(h, w, -1)
    # the discriminant of the strip of rows the band spans, averaged along the image's rows before
    # the band is straightened: averaged after, columns shifted by a whole row would mix and bias
    # the edge by a fraction of a pixel wherever the band's start steps
    top, bottom = int(start.min()), int(start.max()) + length
    if profile_kind == "sky":
        sky, contrast = _local_sky(coarse, line, top_px)
        # np.linalg.norm's own sum of squares (conj() of real values is their copy), and the rest in
        # place: the same float32 numbers in two thirds of the passes over a full-frame strip
        diff = pix[top:bottom].astype(np.float32, copy=False) - sky[None, :, :]
        strip = np.sqrt(np.add.reduce(np.multiply(diff, diff, out=diff), axis=2))
        np.divide(strip, contrast[None, :], out=strip)
        np.minimum(strip, 1.0, out=strip)
        np.subtract(1.0, strip, out=strip)
    else:
        strip = pix[top:bottom].astype(np.float32) @ weights.astype(np.float32) - np.float32(offset)
    if across_px > 0:
        strip = cv2.blur(strip, (2 * across_px + 1, 1), borderType=cv2.BORDER_REPLICATE)
    profile = _down_columns(strip, start[None, :] - top + np.arange(length)[:, None])
    profile = _smooth_columns(np.ascontiguousarray(profile, dtype=np.float32), smooth_px)
    grad = np.diff(profile, axis=0)
    spread = grad - median(grad)
    noise = 1.4826 * float(median(np.abs(spread, out=spread))) + 1e-6
    fall = -grad
    # local maxima of the fall over +-2 rows
    peaks = (fall == cv2.dilate(fall, np.ones((5, 1), np.uint8))) & (fall > 0)
    guard = 5
    peaks[:guard] = peaks[-guard:] = False
    score = np.where(peaks, fall, 0.0)
    k = min(CANDIDATES_PER_COLUMN, score.shape[0])
    idx = _strongest_rows(score, k)
    f = np.take_along_axis(score, idx, axis=0)
    present = (f > 0) & _smooth_above(texture_map, start, length, idx, scale) & _sky_above(profile, idx, scale)
    sub = _refine(grad, np.clip(idx, guard, grad.shape[0] - guard - 1), 2, "centroid")
    rows = np.where(present, start[None, :] + sub, np.nan)
    return BoundaryCandidates(
        columns_px=np.broadcast_to(cols.astype(float), rows.shape).copy(),
        rows_px=rows,
        fall=np.where(present, f, 0.0),
        peak=idx,
        noise=noise,
        profile=profile,
        band_top_px=start.astype(float),
        separation=separation,
    )


def _strongest_rows(score: np.ndarray, k: int) -> np.ndarray:
    """(k, W) the rows of each column's k highest positive scores, highest first, as
    ``np.argpartition(-score, k - 1, axis=0)[:k]`` places them; below a column's last positive
    score, some row whose score is 0 (``score`` is never negative).

    k + 1 rounds of each column's first largest score on a transposed copy, a third of
    np.argpartition's time along the first axis; a column where two of its k + 1 highest positive
    scores are equal, whose order numpy's selection decides its own way, takes np.argpartition's. [px]
    """
    w = score.shape[1]
    cols = np.arange(w)
    left = score.T.copy()
    rows = np.empty((k, w), np.intp)
    highest = np.empty((k + 1, w), score.dtype)
    for i in range(k + 1):
        best = np.argmax(left, axis=1)
        highest[i] = left[cols, best]
        if i < k:
            rows[i] = best
            left[cols, best] = -np.inf
    tied = np.any((highest[:-1] == highest[1:]) & (highest[1:] > 0), axis=0)
    if np.any(tied):
        rows[:, tied] = np.argpartition(-score[:, tied], k - 1, axis=0)[:k]
    return rows


SKY_ABOVE_GAP_PX = 2


SKY_ABOVE_REACH_PX = 5
"""Rows from the gap to the gap plus the reach above a fall that must all read as sky for the fall
to be a candidate (:func:`_sky_above`): the gap steps over the edge's own blur (1 px smoothing, the
lens's spread), the reach over a glint's height, so the fall below a first dip into the sea, inside
glitter or haze, is not taken for the horizon. [px]"""


def _sky_above(profile: np.ndarray, idx: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """(K, W) True where every row from :data:`SKY_ABOVE_GAP_PX` to that plus :data:`SKY_ABOVE_REACH_PX`
    above a fall is on the sky's side of the profile (above 1/2, the level :func:`open_sea_columns`
    reads): the fall is the first departure from the sky going down the column."""
    n = profile.shape[0]
    gap, reach = round(SKY_ABOVE_GAP_PX * scale), round(SKY_ABOVE_REACH_PX * scale)
    offsets = np.arange(gap, gap + reach + 1)
    rows = idx[:, None, :] - offsets[None, :, None] + 1
    np.clip(rows, 0, n - 1, out=rows)
    return _down_columns(profile, rows).min(axis=1) > 0.5


LOCAL_TEXTURE_GAP_PX = 3


LOCAL_TEXTURE_REACH_PX = 12
"""Rows from the gap to the gap plus the reach above and below a candidate that its texture test reads. [px]"""


def _smooth_above(texture_map: np.ndarray, start: np.ndarray, length: int, idx: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """(K, W) True where the rows just above a candidate are no more textured than
    :data:`MAX_TEXTURE_RATIO` times those just below: a horizon has sky above it, while the lower
    edge of a band of glitter, or of breakers, has the glitter above it and calmer sea below."""
    h, w = texture_map.shape
    reach, gap = round(LOCAL_TEXTURE_REACH_PX * scale), round(LOCAL_TEXTURE_GAP_PX * scale)
    margin = reach + gap + 2
    cols = np.arange(w)
    rows = start[None, :] - margin + np.arange(length + 2 * margin)[:, None]
    np.clip(rows, 0, h - 1, out=rows)  # in place: a second large temporary costs more in fresh pages
    texture = _down_columns(texture_map, rows)
    cum = _running_sums(texture)
    # the fall idx lies between band rows idx and idx + 1, extended rows idx + margin and idx + margin + 1
    top = idx + margin
    above = (cum[top - gap + 1, cols] - cum[top - gap - reach + 1, cols]) / reach
    below = (cum[top + gap + reach + 1, cols] - cum[top + gap + 1, cols]) / reach
    floor = np.float32(percentile(texture, 10))
    return above <= MAX_TEXTURE_RATIO * below + floor


def _down_columns(array: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``array[rows[..., c], c]`` of an (H, W) array for (..., W) rows, through one index into its
    elements where its rows follow each other in memory (one channel of an (H, W, C) stack does):
    the same values in half the time of the two-index gather."""
    h, w = array.shape
    cols = np.arange(w)
    if array.strides[0] != w * array.strides[1]:
        return array[rows, cols]
    flat = np.lib.stride_tricks.as_strided(array, shape=(h * w,), strides=(array.strides[1],), writeable=False)
    return flat[rows * w + cols]


def _running_sums(values: np.ndarray) -> np.ndarray:
    """(N + 1, W) the sums of an (N, W) array's first 0 to N rows, column by column: np.cumsum
    down the columns with a row of zeros on top, the same float32 additions in the same order,
    added a row at a time (a third of np.cumsum's time along the first axis)."""
    cum = np.zeros((values.shape[0] + 1, values.shape[1]), np.result_type(np.float32, values.dtype))
    for i in range(values.shape[0]):
        np.add(cum[i], values[i], out=cum[i + 1])
    return cum


def open_sea_columns(
    candidates: BoundaryCandidates, rows_px: np.ndarray, gap_px: float = 2.0, reach_px: float = 5.0
) -> np.ndarray:
    """Columns where the line has sky above it and sea below it, by the local discriminant.

    Parameters
    ----------
    candidates : BoundaryCandidates
        Carries the band's discriminant profile (sky 1, sea 0).
    rows_px : ndarray
        (W,) the line's row in each column. [px]
    gap_px, reach_px : float
        The sky is read from ``gap_px`` to ``gap_px + reach_px`` above the line, the sea as far below. [px]

    Returns
    -------
    ndarray of bool
        (W,) True where the mean discriminant is above 0.5 on the sky side and below 0.5 on the sea side.
    """
    profile = candidates.profile
    n = profile.shape[0]
    local = rows_px - candidates.band_top_px
    offsets = np.arange(gap_px, gap_px + reach_px + 1e-9)

    def mean_at(sign):
        idx = np.rint(local[None, :] + sign * offsets[:, None]).astype(int)
        inside = (idx >= 0) & (idx < n)
        values = _down_columns(profile, np.clip(idx, 0, n - 1))
        return np.where(inside.all(axis=0), values.mean(axis=0), np.nan)

    above, below = mean_at(-1.0), mean_at(1.0)
    return (above > 0.5) & (below < 0.5)


def _boundary_points_in_strip(image: np.ndarray, line: RegionLine, coarse: CoarseCopy, scale: float) -> BoundaryCandidates:
    """:func:`boundary_points` of the full frame, computed on the strip of rows the band and the
    texture test reach, the local sky and sea classes read from the frame's coarse copy, so a large
    frame costs its strip, not its area."""
    h, w = image.shape[:2]
    ends = line.centre_row_px + line.slope * np.array([-(w - 1) / 2.0, (w - 1) / 2.0])
    margin = math.ceil(line.band_px) + 8 + math.ceil((LOCAL_TEXTURE_REACH_PX + LOCAL_TEXTURE_GAP_PX + 4) * scale)
    top, bottom = max(0, int(ends.min() - margin)), min(h, int(math.ceil(ends.max() + margin)) + 1)
    strip = replace(line, centre_row_px=line.centre_row_px - top)
    cand = boundary_points(
        with_texture(image[top:bottom]),
        strip,
        smooth_px=scale,
        profile_kind="sky",
        coarse=coarse,
        top_px=top,
        scale=scale,
    )
    return replace(cand, rows_px=cand.rows_px + top, band_top_px=cand.band_top_px + top)


def _texture_ratio(texture: np.ndarray, line_rows: np.ndarray, gap_px: int = 4, reach_px: int = 24) -> float:
    """Mean |Laplacian| from ``gap_px`` to ``gap_px + reach_px`` above the line over the same below. [-]"""
    h = texture.shape[0]
    offsets = np.arange(gap_px, gap_px + reach_px)
    up = np.rint(line_rows[None, :] - offsets[:, None]).astype(int)
    down = np.rint(line_rows[None, :] + offsets[:, None]).astype(int)
    np.clip(up, 0, h - 1, out=up)
    np.clip(down, 0, h - 1, out=down)
    return float(_down_columns(texture, up).mean() / (_down_columns(texture, down).mean() + 1e-6))
