"""The sea horizon as the boundary between a sky region and a sea region, robust to what covers it.

Real sea photographs have more edges than the horizon: a coast or a breakwater, ships and masts,
the bow, wave crests, glitter, a hazy sky that fades into the sea. The strongest edge of a column is
often one of these. This module finds the horizon in three steps, each cheap enough for a 12 MP
frame well under a second on two cores:

1. **Region model** (:func:`region_line`): on a copy about :data:`COARSE_WIDTH_PX` wide, every
   straight line of a grid of slopes and offsets splits the image into a region above and one
   below; each pixel carries its colour (CIE L*a*b*, or the grey level of a grey image) and a
   texture measure (the local mean absolute Laplacian, high in glitter and waves). The line whose
   two regions are each most homogeneous wins (Ettinger et al. 2003, eq. (1): J = 1 / (|S_s| +
   |S_g| + (tr S_s)^2 + (tr S_g)^2), S the covariances of the two regions' features). Per-column
   cumulative sums make each line's covariances a sum of W gathers, not a pass over the pixels.
2. **Boundary points** (:func:`boundary_points`): along that line, a band of the full-resolution
   image is projected onto the direction that best tells the sky just above from the sea just
   below (Fisher's discriminant of the two local classes), so the sky-to-sea step is a fall of one
   unit whatever the colours. Each column's strongest falls in the band are the candidates:
   a coast, a ship's hull or a breakwater gives a fall too, but at another row. On the full frame
   the profile is instead each pixel's likeness to the sky of its stretch of the width
   (:func:`_local_sky`), so glare brighter than the sky and dark water both read as sea, and a
   candidate needs sky-like rows just above it: the first departure from the sky, not the
   strongest edge inside the glitter.
3. **Robust line** (:func:`app.models.horizon_robust_fit.robust_line`): RANSAC over the candidates, counting the columns a line
   explains; then each column's candidate nearest the line, refined to sub-pixel (centroid of the
   fall), and a least-squares line through them trimmed at 3.5 robust sigmas. Columns where
   something covers the horizon give no inlier, so the line follows the open-sea stretches and
   runs on behind the cover.

Where no region-model line has such a step (sun glitter up to the horizon makes the sea just
below it brighter than the sky in places), the texture cue of :mod:`app.models.horizon_texture`
seeds the same full-frame refinement, and the boundary is kept only where both cues agree and
the water between the glints below it is not the sky's colour (:func:`water_contrast`).

:func:`open_sea_columns` then says in which columns the fitted line really has sky above and sea
below, the figure the quality gates of :mod:`app.models.horizon_detect` read.

All rows and columns are pixel centres at integers, rows growing downwards, as in
:mod:`app.models.horizon_image`.
"""

import math
from dataclasses import dataclass, replace

import cv2
import numpy as np

from app.models.horizon_edges import _refine, _smooth_columns
from app.models.horizon_robust_fit import MAX_BOW, BoundaryCandidates, refine_boundary, robust_line
from app.models.horizon_texture import STEP_ROWS, first_departure_rows, texture_line

COARSE_WIDTH_PX = 128
"""Width of the copy the region model searches. [px]"""
MAX_SLOPE_DEG = 40.0
"""Largest |slope| of the horizon the region model tries. [deg]"""
SLOPE_STEP_DEG = 1.0
"""Step of the region model's slopes on the coarse copy. [deg]"""
MIN_REGION_FRACTION = 0.04
"""Smallest share of the frame either region may have. [-]"""
CANDIDATES_PER_COLUMN = 3
"""Falls kept per column as horizon candidates. [-]"""
FEATURE_FLOOR = 3.0
"""Smallest spread a colour feature is scaled by (8-bit L*a*b* or grey units). [-]"""
TEXTURE_FLOOR = 0.1
"""Smallest spread of the log texture feature. [-]"""
MIN_OPEN_TO_CHOOSE = 0.2
"""Share of the width with sky over sea a region-model line needs to be a horizon candidate. [-]"""
MIN_FALL_SNR = 6.0
"""Median sky-to-sea fall at a candidate's inliers over the band's noise it needs. [-]"""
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


@dataclass(frozen=True)
class RegionLine:
    """The region model's line on the full-resolution frame: row = centre_row_px + slope (col - cx).

    ``score`` is Ettinger's J of the best line over the median J of all lines tried [-]: near 1
    when no line splits the frame into two homogeneous regions.
    """

    centre_row_px: float
    slope: float
    score: float
    band_px: float


def _grey(image: np.ndarray) -> np.ndarray:
    return image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)


def with_texture(image: np.ndarray) -> np.ndarray:
    """The image's channels and, last, its texture: |Laplacian| of the log grey level over 3 x 3 px.

    Returns
    -------
    ndarray
        (H, W, C + 1) float32: B, G, R (or grey) as they are [8-bit units], and the texture [-].
        The boundary's discriminant reads the colour; the texture says whether a candidate has
        smooth sky above it.
    """
    h, w = image.shape[:2]
    texture = cv2.blur(np.abs(cv2.Laplacian(np.log1p(_grey(image).astype(np.float32)), cv2.CV_32F, ksize=3)), (3, 3))
    return np.concatenate([image.reshape(h, w, -1).astype(np.float32), texture[..., None]], axis=2)


def region_features(image: np.ndarray, width_px: int = COARSE_WIDTH_PX) -> np.ndarray:
    """Per-pixel features of an area-averaged copy ``width_px`` wide: colour and texture.

    Parameters
    ----------
    image : ndarray
        (H, W) grey or (H, W, 3) BGR image, 8-bit or float.

    Returns
    -------
    ndarray
        (h, w, F) float32, each feature scaled to unit robust spread over the frame: L*, a*, b* and
        the texture for a colour image, the grey level and the texture for a grey one. [-]
    """
    h, w = image.shape[:2]
    factor = max(1.0, w / width_px)
    size = (max(8, int(round(w / factor))), max(8, int(round(h / factor))))
    img8 = image if image.dtype == np.uint8 else cv2.normalize(image, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)
    if img8.ndim == 3:
        colour = cv2.cvtColor(cv2.resize(img8, size, interpolation=cv2.INTER_AREA), cv2.COLOR_BGR2LAB).astype(np.float32)
    else:
        colour = cv2.resize(img8, size, interpolation=cv2.INTER_AREA).astype(np.float32)[..., None]
    # texture from a copy four times finer, so glitter and wave crests register before averaging
    mid = cv2.resize(_grey(img8), (size[0] * 4, size[1] * 4), interpolation=cv2.INTER_AREA).astype(np.float32)
    texture = cv2.resize(np.abs(cv2.Laplacian(mid, cv2.CV_32F, ksize=3)), size, interpolation=cv2.INTER_AREA)
    features = np.concatenate([colour, np.log1p(texture)[..., None]], axis=2)
    flat = features.reshape(-1, features.shape[2])
    spread = 1.4826 * np.median(np.abs(flat - np.median(flat, axis=0)), axis=0)
    # a channel that hardly varies (a* and b* of a grey frame) must not be blown up into noise
    floor = np.r_[np.full(colour.shape[2], FEATURE_FLOOR), TEXTURE_FLOOR]
    spread = np.maximum(spread, floor)
    return (features / spread).astype(np.float32)


def region_lines(image: np.ndarray, max_slope_deg: float = MAX_SLOPE_DEG, per_criterion: int = 2) -> list[RegionLine]:
    """The straight lines that best split the frame into a smooth region above and one below.

    Parameters
    ----------
    image : ndarray
        (H, W) grey or (H, W, 3) BGR image.
    max_slope_deg : float
        Largest |slope| tried, as an angle on the image. [deg]

    per_criterion : int
        Distinct lines kept from each of the two criteria.

    Returns
    -------
    list of RegionLine
        On the full-resolution frame, each with the band half-width within which it is good [px];
        the best of each criterion first.

    Notes
    -----
    Ettinger, Nechyba, Ifju, Waszak (2003), "Vision-guided flight stability and control for
    micro air vehicles", Advanced Robotics 17(7), eq. (1); here with the texture as a fourth
    feature and a regularising 1e-3 on each covariance's diagonal so a flat synthetic sky does not
    make the determinant zero.
    """
    h, w = image.shape[:2]
    x = region_features(image)
    hs, ws, nf = x.shape
    iu = np.triu_indices(nf)
    prod = x[..., iu[0]] * x[..., iu[1]]
    stack = np.concatenate([np.ones((hs, ws, 1), np.float32), x, prod], axis=2)
    # float32 sums: the features are of unit spread and a column holds at most a few hundred rows
    prefix = np.concatenate([np.zeros((1, ws, stack.shape[2]), np.float32), np.cumsum(stack, axis=0)], axis=0)
    total = prefix[-1].sum(axis=0, dtype=np.float64)

    slopes = np.tan(np.radians(np.arange(-max_slope_deg, max_slope_deg + 1e-9, SLOPE_STEP_DEG)))
    offsets = np.arange(1, hs, 1.0)
    cx = (ws - 1) / 2.0
    cols = np.arange(ws)
    s, o = np.meshgrid(slopes, offsets, indexing="ij")
    s, o = s.ravel(), o.ravel()
    # rows above the line in each column: the line passes between rows k - 1 and k. Gathered one
    # column at a time from that column's small table of prefix sums, which stays in cache: the
    # same sums as one gather over all lines and columns, in a sixth of the time
    # (offsets are whole rows, so rint(offset + x) = offset + rint(x) but at exact halves, which
    # slope (col - cx) with cx half-way between columns only reaches on the level line, at x = 0)
    shift = np.rint(slopes[None, :] * (cols[:, None] - cx)).astype(np.intp)
    k = np.clip(shift[:, :, None] + offsets.astype(np.intp)[None, None, :], 0, hs).reshape(ws, -1)
    by_column = np.ascontiguousarray(prefix.transpose(1, 0, 2), dtype=np.float64)
    above = np.zeros((s.size, stack.shape[2]))
    for c in cols:
        above += np.take(by_column[c], k[c], axis=0)
    below = total[None, :] - above
    n_a, n_b = above[:, 0], below[:, 0]
    keep = (n_a >= MIN_REGION_FRACTION * hs * ws) & (n_b >= MIN_REGION_FRACTION * hs * ws)
    if not np.any(keep):
        raise ValueError("image too small for the region model")

    def covariance(sums, n):
        mean = sums[:, 1 : 1 + nf] / n[:, None]
        second = np.zeros((sums.shape[0], nf, nf))
        second[:, iu[0], iu[1]] = sums[:, 1 + nf :] / n[:, None]
        second[:, iu[1], iu[0]] = second[:, iu[0], iu[1]]
        return second - mean[:, :, None] * mean[:, None, :] + 1e-3 * np.eye(nf)

    above, below, n_a, n_b = above[keep], below[keep], n_a[keep], n_b[keep]
    ca, cb = covariance(above, n_a), covariance(below, n_b)
    n = n_a + n_b
    diff = above[:, 1 : 1 + nf] / n_a[:, None] - below[:, 1 : 1 + nf] / n_b[:, None]
    pooled = (n_a[:, None, None] * ca + n_b[:, None, None] * cb) / n[:, None, None]
    criteria = (
        # Ettinger's homogeneity of both regions
        1.0 / (np.linalg.det(ca) + np.linalg.det(cb) + np.trace(ca, axis1=1, axis2=2) ** 2 + np.trace(cb, axis1=1, axis2=2) ** 2),
        # Fisher's (multivariate Otsu's) separation of their means over the pooled spread, which
        # a sea of glitter (a wide, textured lower region) does not mislead
        (n_a * n_b / n**2) * np.einsum("hi,hi->h", diff, np.linalg.solve(pooled, diff[:, :, None])[:, :, 0]),
    )
    factor_x, factor_y = w / ws, h / hs
    band = 2.5 * factor_y + 0.5 * math.radians(SLOPE_STEP_DEG) * w / 2.0 + 3.0
    ss, oo = s[keep], o[keep]
    # the sky is usually the smoother region: the best lines with less texture above than below
    # are candidates too, for a sea of glitter over a smooth beach draws both criteria down there
    smooth_above = above[:, nf] / n_a < below[:, nf] / n_b
    lines: list[RegionLine] = []
    medians = [float(np.median(j)) for j in criteria]
    for (j, median), subset, wanted in [
        (c, m, k) for c in zip(criteria, medians) for m, k in ((np.ones_like(smooth_above), per_criterion), (smooth_above, 1))
    ]:
        order = np.argsort(-np.where(subset, j, -np.inf))[: int(subset.sum())]
        taken = 0
        for best in order[: 40 * wanted]:
            # coarse row k holds full rows [k F, (k + 1) F): the boundary before row k is at k F - 1/2
            cand = RegionLine(
                centre_row_px=float(oo[best]) * factor_y - 0.5,
                slope=float(ss[best]) * factor_y / factor_x,
                score=float(j[best] / median),
                band_px=band,
            )
            if all(abs(cand.centre_row_px - q.centre_row_px) > band or abs(cand.slope - q.slope) * w / 2.0 > band for q in lines):
                lines.append(cand)
                taken += 1
            if taken == wanted:
                break
    return lines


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
        c = float(np.median(np.linalg.norm(se - sky, axis=1))) if len(se) >= 4 else 0.0
        skies.append(sky)
        contrasts.append(c)
    contrasts = np.maximum(np.asarray(contrasts), max(1.0, 0.25 * float(np.median(contrasts))))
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
        dist = np.linalg.norm(pix[top:bottom].astype(np.float32) - sky[None, :, :], axis=2)
        strip = 1.0 - np.minimum(dist / contrast[None, :], 1.0)
    else:
        strip = pix[top:bottom].astype(np.float32) @ weights.astype(np.float32) - np.float32(offset)
    if across_px > 0:
        strip = cv2.blur(strip, (2 * across_px + 1, 1), borderType=cv2.BORDER_REPLICATE)
    profile = strip[start[None, :] - top + np.arange(length)[:, None], cols[None, :]]
    profile = _smooth_columns(np.ascontiguousarray(profile, dtype=np.float32), smooth_px)
    grad = np.diff(profile, axis=0)
    noise = 1.4826 * float(np.median(np.abs(grad - np.median(grad)))) + 1e-6
    fall = -grad
    # local maxima of the fall over +-2 rows
    peaks = (fall == cv2.dilate(fall, np.ones((5, 1), np.uint8))) & (fall > 0)
    guard = 5
    peaks[:guard] = peaks[-guard:] = False
    score = np.where(peaks, fall, 0.0)
    k = min(CANDIDATES_PER_COLUMN, score.shape[0])
    idx = np.argpartition(-score, k - 1, axis=0)[:k]
    f = np.take_along_axis(score, idx, axis=0)
    present = (f > 0) & _smooth_above(texture_map, start, length, idx, scale) & _sky_above(profile, idx, scale)
    sub = np.stack([_refine(grad, np.clip(i, guard, grad.shape[0] - guard - 1), 2, "centroid") for i in idx])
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
    n, w = profile.shape
    cols = np.arange(w)
    gap, reach = round(SKY_ABOVE_GAP_PX * scale), round(SKY_ABOVE_REACH_PX * scale)
    offsets = np.arange(gap, gap + reach + 1)
    rows = np.clip(idx[:, None, :] - offsets[None, :, None] + 1, 0, n - 1)
    return profile[rows, cols[None, None, :]].min(axis=1) > 0.5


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
    rows = np.clip(start[None, :] - margin + np.arange(length + 2 * margin)[:, None], 0, h - 1)
    texture = texture_map[rows, cols[None, :]]
    cum = np.concatenate([np.zeros((1, w), np.float32), np.cumsum(texture, axis=0)], axis=0)
    # the fall idx lies between band rows idx and idx + 1, extended rows idx + margin and idx + margin + 1
    top = idx + margin
    above = (cum[top - gap + 1, cols] - cum[top - gap - reach + 1, cols]) / reach
    below = (cum[top + gap + reach + 1, cols] - cum[top + gap + 1, cols]) / reach
    floor = np.float32(np.percentile(texture, 10))
    return above <= MAX_TEXTURE_RATIO * below + floor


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
    cols = np.arange(profile.shape[1])
    offsets = np.arange(gap_px, gap_px + reach_px + 1e-9)

    def mean_at(sign):
        idx = np.rint(local[None, :] + sign * offsets[:, None]).astype(int)
        inside = (idx >= 0) & (idx < n)
        values = profile[np.clip(idx, 0, n - 1), cols[None, :]]
        return np.where(inside.all(axis=0), values.mean(axis=0), np.nan)

    above, below = mean_at(-1.0), mean_at(1.0)
    return (above > 0.5) & (below < 0.5)


@dataclass(frozen=True)
class SeaSkyBoundary:
    """The chosen sky-sea boundary: its inlier points and what they rest on.

    ``columns_px``, ``rows_px``: the inliers, one per column at most [px]; ``open_sea``: (W,) the
    columns where the fitted line has sky above and sea below; ``separation``: of the local sky and
    sea classes [-]; ``fall_snr``: median fall at the inliers over the band's noise [-];
    ``lines_tried``: region-model lines examined.
    """

    columns_px: np.ndarray
    rows_px: np.ndarray
    open_sea: np.ndarray
    separation: float
    fall_snr: float
    lines_tried: int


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
    if seed_line is None or seed_line.n_columns < MIN_TEXTURE_COLUMNS * seed_line.n_groups:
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
MAX_CUE_GAP = 3.0
"""Largest distance, in search-copy rows, by which the refined sky-sea boundary may lie above the
texture cue's line or below it by more than the texture's own reach (:data:`app.models.horizon_texture.STEP_ROWS`),
median over the inliers: the two cues must describe the same boundary. [px]"""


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
    _sea_between_glints_or_raise(water > np.maximum(3.0 * sky_noise, 2.0), cols)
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
    c_in, r_in, _ = refine_boundary(cand, w, (b, a), threshold)
    line_rows = _sky_over_line(image, c_in, r_in, scale)
    water, sky_noise = water_contrast(image, line_rows, scale)
    sea = water > np.maximum(3.0 * sky_noise, 2.0)
    _sea_between_glints_or_raise(sea, c_in.astype(int))
    open_sea = np.zeros(w, bool)
    open_sea[c_in.astype(int)] = sea[c_in.astype(int)]
    snr = float(np.median(water[c_in.astype(int)] / np.maximum(sky_noise[c_in.astype(int)], 0.5)))
    return SeaSkyBoundary(c_in, r_in, open_sea, seed_line.separation, snr, lines_tried)


def _sea_between_glints_or_raise(sea: np.ndarray, cols: np.ndarray) -> None:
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
        (W,) the lower quartile, over 2 to 8 px below the line and 9 columns, of each pixel's colour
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
    pix = image.reshape(h, w, -1).astype(np.float32)
    cols = np.arange(w)

    def rows_at(first_px, last_px):
        offsets = np.arange(round(first_px * scale), round(last_px * scale) + 1)
        idx = np.clip(np.rint(line_rows[None, :] + offsets[:, None]).astype(int), 0, h - 1)
        return pix[idx, cols[None, :]]

    sky, below = rows_at(-12, -4), rows_at(2, 8)
    level = cv2.blur(sky.mean(axis=0)[None], (9, 1), borderType=cv2.BORDER_REPLICATE).reshape(w, -1)

    def quartile(block):
        # over the rows and a 9-column window
        d = np.linalg.norm(block - level[None], axis=2)
        stacked = np.stack([np.roll(d, k, axis=1) for k in range(-4, 5)], axis=0)
        return np.percentile(stacked.reshape(-1, w), 25.0, axis=0)

    return quartile(below), quartile(sky)


MAX_NOT_SKY_ABOVE = 0.15
"""Largest share of a boundary's inlier columns that may have something other than the sky just
above it (:func:`not_sky_above`). On the shared shore photos at most 0.03 where the line is the
horizon, 0.33 where it is the lower edge of a bright band of glitter. [-]"""
SKY_CHANGE = 0.5
"""A column's colour just above the line differs from the sky higher up by more than this share
of the sky-sea contrast: something other than sky lies there. [-]"""


def not_sky_above(image: np.ndarray, line_rows: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """(W,) True where the colour 4 to 12 px above the line differs from the sky's, H/24 to H/12
    above it, by more than :data:`SKY_CHANGE` times the difference of that sky and the sea 4 to
    12 px below: the line then runs under a band of glitter, haze or land, not under the sky.

    Each row is averaged over 9 columns first, so glitter's single bright pixels do not count.
    """
    h, w = image.shape[:2]
    cols = np.arange(w)
    pix = image.reshape(h, w, -1)

    def band(first_px, last_px):
        # at most 16 rows, evenly spread: the sky's mean colour over H/24 rows of a 12 MP frame
        # needs no more, and gathering them all would cost more than the rest of the refinement
        offsets = np.unique(np.rint(np.linspace(first_px, last_px - 1, min(16, last_px - first_px))).astype(int))
        idx = np.clip(np.rint(line_rows[None, :] - offsets[:, None]).astype(int), 0, h - 1)
        rows = cv2.blur(pix[idx, cols[None, :]].astype(np.float32), (9, 1), borderType=cv2.BORDER_REPLICATE)
        return rows.reshape(len(offsets), w, -1).mean(axis=0)

    near, sea = band(round(4 * scale), round(13 * scale)), band(round(-12 * scale), round(-3 * scale))
    sky = band(max(14, h // 24), max(30, h // 12))
    contrast = np.maximum(np.linalg.norm(sky - sea, axis=1), 1.0)
    return np.linalg.norm(near - sky, axis=1) > SKY_CHANGE * contrast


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
    h, w = texture.shape
    offsets = np.arange(gap_px, gap_px + reach_px)
    cols = np.arange(w)
    up = np.clip(np.rint(line_rows[None, :] - offsets[:, None]).astype(int), 0, h - 1)
    down = np.clip(np.rint(line_rows[None, :] + offsets[:, None]).astype(int), 0, h - 1)
    return float(texture[up, cols[None, :]].mean() / (texture[down, cols[None, :]].mean() + 1e-6))
