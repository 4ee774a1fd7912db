"""The region model of the sea horizon: the straight lines that best split a frame into a smooth
region above and one below.

On a copy about :data:`COARSE_WIDTH_PX` wide, every straight line of a grid of slopes and offsets
splits the image into a region above and one below; each pixel carries its colour (CIE L*a*b*, or
the grey level of a grey image) and a texture measure (the local mean absolute Laplacian, high in
glitter and waves). The lines whose two regions are each most homogeneous (Ettinger et al. 2003,
eq. (1)), or whose means are farthest apart over the pooled spread (Fisher), are the candidates
:mod:`app.models.horizon_sea_sky` judges. Per-column cumulative sums make each line's covariances
a sum of W gathers, not a pass over the pixels.

Rows and columns are pixel centres at integers, rows growing downwards.
"""

import math
from dataclasses import dataclass

import cv2
import numpy as np

from app.models.horizon_robust_fit import median

COARSE_WIDTH_PX = 128
"""Width of the copy the region model searches. [px]"""


MAX_SLOPE_DEG = 40.0
"""Largest |slope| of the horizon the region model tries. [deg]"""


SLOPE_STEP_DEG = 1.0
"""Step of the region model's slopes on the coarse copy. [deg]"""


MIN_REGION_FRACTION = 0.04
"""Smallest share of the frame either region may have. [-]"""


FEATURE_FLOOR = 3.0
"""Smallest spread a colour feature is scaled by (8-bit L*a*b* or grey units). [-]"""


TEXTURE_FLOOR = 0.1
"""Smallest spread of the log texture feature. [-]"""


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


_LOG1P_8BIT = np.log1p(np.arange(256, dtype=np.float32))


def with_texture(image: np.ndarray) -> np.ndarray:
    """The image's channels and, last, its texture: |Laplacian| of the log grey level over 3 x 3 px.

    Returns
    -------
    ndarray
        (H, W, C + 1) float32: B, G, R (or grey) as they are [8-bit units], and the texture [-].
        The boundary's discriminant reads the colour; the texture says whether a candidate has
        smooth sky above it.
    """
    grey = _grey(image)
    # an 8-bit frame's log through a table of numpy's own log1p: the same numbers, in a thirtieth of the time
    log = cv2.LUT(grey, _LOG1P_8BIT) if grey.dtype == np.uint8 else np.log1p(grey.astype(np.float32))
    texture = cv2.blur(np.abs(cv2.Laplacian(log, cv2.CV_32F, ksize=3)), (3, 3))
    planes = cv2.split(image) if image.ndim == 3 else (image,)
    return cv2.merge([p.astype(np.float32) for p in planes] + [texture])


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
    spread = 1.4826 * _column_medians(np.abs(flat - _column_medians(flat)))
    # a channel that hardly varies (a* and b* of a grey frame) must not be blown up into noise
    floor = np.r_[np.full(colour.shape[2], FEATURE_FLOOR), TEXTURE_FLOOR]
    spread = np.maximum(spread, floor)
    return (features / spread).astype(np.float32)


def _column_medians(values: np.ndarray) -> np.ndarray:
    """np.median(values, axis=0) of an (N, F) array, the same numbers (:func:`app.models.horizon_robust_fit.median`)."""
    return np.array([median(values[:, j]) for j in range(values.shape[1])], dtype=values.dtype)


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
    # in place here and below: on this machine a second large temporary beside the first costs more
    # in fresh pages than the arithmetic
    k = shift[:, :, None] + offsets.astype(np.intp)[None, None, :]
    k = np.clip(k, 0, hs, out=k).reshape(ws, -1)
    by_column = np.ascontiguousarray(prefix.transpose(1, 0, 2), dtype=np.float64)
    above, taken = np.zeros((s.size, stack.shape[2])), np.empty((s.size, stack.shape[2]))
    for c in cols:
        # into one buffer; "clip" (k is within the table already) spares numpy's own buffering of out=
        above += np.take(by_column[c], k[c], axis=0, out=taken, mode="clip")
    below = total[None, :] - above
    n_a, n_b = above[:, 0], below[:, 0]
    keep = (n_a >= MIN_REGION_FRACTION * hs * ws) & (n_b >= MIN_REGION_FRACTION * hs * ws)
    if not np.any(keep):
        raise ValueError("image too small for the region model")

    # the product column (of the upper triangle's) that holds each entry of the symmetric nf x nf matrix
    symmetric = np.empty((nf, nf), np.intp)
    symmetric[iu[0], iu[1]] = symmetric[iu[1], iu[0]] = np.arange(iu[0].size)

    def covariance(sums, n):
        mean = sums[:, 1 : 1 + nf] / n[:, None]
        second = (sums[:, 1 + nf :] / n[:, None])[:, symmetric]
        second -= mean[:, :, None] * mean[:, None, :]
        second += 1e-3 * np.eye(nf)
        return second

    above, below, n_a, n_b = above[keep], below[keep], n_a[keep], n_b[keep]
    ca, cb = covariance(above, n_a), covariance(below, n_b)
    n = n_a + n_b
    diff = above[:, 1 : 1 + nf] / n_a[:, None] - below[:, 1 : 1 + nf] / n_b[:, None]
    pooled = n_a[:, None, None] * ca
    pooled += n_b[:, None, None] * cb
    pooled /= n[:, None, None]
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
    medians = [float(median(j)) for j in criteria]
    for (j, typical), subset, wanted in [
        (c, m, k) for c in zip(criteria, medians) for m, k in ((np.ones_like(smooth_above), per_criterion), (smooth_above, 1))
    ]:
        order = np.argsort(-np.where(subset, j, -np.inf))[: int(subset.sum())]
        taken = 0
        for best in order[: 40 * wanted]:
            # coarse row k holds full rows [k F, (k + 1) F): the boundary before row k is at k F - 1/2
            cand = RegionLine(
                centre_row_px=float(oo[best]) * factor_y - 0.5,
                slope=float(ss[best]) * factor_y / factor_x,
                score=float(j[best] / typical),
                band_px=band,
            )
            if all(abs(cand.centre_row_px - q.centre_row_px) > band or abs(cand.slope - q.slope) * w / 2.0 > band for q in lines):
                lines.append(cand)
                taken += 1
            if taken == wanted:
                break
    return lines
