"""What a photo's horizon line rests on, and the quality it must reach before roll and pitch are given.

Every detector's line is judged the same way (:func:`assess`): the share of the columns whose edge
point lies on it, the span of open sea it covers, the residuals' scatter and, for sea_sky, the
separation of sky and sea beside it. A line below those bounds is :class:`HorizonNotFound` with a
reason a person can act on. The residuals are split into a white part and one correlated along the
horizon (:func:`residual_model`), and both are propagated to sigma of roll and pitch
(:func:`line_parameter_covariance`).
"""

import math
from dataclasses import dataclass, replace

import numpy as np

from app.models.horizon_boundary import pixel_scale
from app.models.horizon_edges import EdgePoints
from app.models.horizon_image import CameraGeometry

# The quality a photo's horizon must reach before its roll and pitch are given (every method):
MIN_INLIER_FRACTION = 0.5
"""Share of the columns whose edge point lies on the line. [-]"""


MIN_SPAN_FRACTION = 0.6
"""Share of the width between the first and the last column where the line meets open sea. [-]"""


MAX_RESIDUAL_RMS_PX = 2.0
"""Root mean square of the residuals of the points the line rests on. [px]"""


MIN_SEPARATION = 1.5
"""Fisher distance of the sky and sea just beside the line (sea_sky): below it the two classes
overlap by more than a fifth, as in glitter or thick haze. [-]"""


INLIER_PX = 2.0
"""Distance from the line within which an edge point counts as on it. [px]"""

GLITTER_ROLL_DEG = 0.17
"""Systematic roll error of a line that is the sky's lower edge over glitter up to the horizon
(:attr:`app.models.horizon_sea_sky.SeaSkyBoundary.glitter`), added to its sigma: on v22 and v23 of
the shared shore photos that line's roll is 0.14 and 0.17 deg above the 1.163 deg (spread 0.012)
of the same view's eight clean frames; v23 registers on them (``bench.same_view``'s registration,
each half of the width on its own) without a rotation beyond 0.04 deg, v22 less surely (0.03 to
0.24 deg). The brighter glitter on one side may raise the edge more there. Low confidence: two
frames of one camera. [deg]"""
GLITTER_ROW_SHARE = 3.0 / 720.0
"""Systematic error of such a line's row, as a share of the frame's height, added to its sigma:
the line lay 2.9 and 3.6 px (median) over the same view's clean horizon registered on the fixed
scene, in frames 720 rows high (``python -m bench.same_view``); a dip anomaly would explain it as
well as the glitter does. Low confidence, as above. [-]"""


class HorizonNotFound(ValueError):
    """No horizon line could be told from the image."""


@dataclass(frozen=True)
class FitQuality:
    """What a photo's horizon line rests on.

    ``n_inliers`` columns whose edge point lies within :data:`INLIER_PX` of the line, and their
    ``inlier_fraction`` of the width [-]; ``open_sea_px`` the first and last column where the line
    has open sea below the sky [px] and ``open_fraction`` the share of columns that do [-];
    ``residual_rms_px`` of the inliers [px]; ``sigma_white_px`` and ``sigma_correlated_px`` the
    parts of the residuals independent column to column and correlated along the horizon over
    ``correlation_length_px`` [px]; ``sigma_roll_rad``, ``sigma_pitch_rad`` both parts propagated
    through the estimator [rad], and ``sigma_roll_correlated_rad``, ``sigma_pitch_correlated_rad`` what
    the correlated part alone gives [rad] (the two add in quadrature, with the white part's, to the
    total); ``separation`` of sky and sea beside the line (sea_sky only) [-];
    ``sigma_roll_glitter_rad``, ``sigma_pitch_glitter_rad`` the systematic part a line on the sky's
    lower edge over glitter up to the horizon adds in quadrature (:data:`GLITTER_ROLL_DEG`,
    :data:`GLITTER_ROW_SHARE`), zero for any other line [rad].
    """

    n_inliers: int
    inlier_fraction: float
    open_sea_px: tuple[float, float]
    open_fraction: float
    residual_rms_px: float
    sigma_white_px: float
    sigma_correlated_px: float
    correlation_length_px: float
    sigma_roll_rad: float
    sigma_pitch_rad: float
    sigma_roll_correlated_rad: float
    sigma_pitch_correlated_rad: float
    separation: float | None
    sigma_roll_glitter_rad: float = 0.0
    sigma_pitch_glitter_rad: float = 0.0


def residual_model(cols, residuals, smooth_px=None):
    """Split line residuals into white noise and a part correlated along the horizon.

    Parameters
    ----------
    cols, residuals : array_like
        Columns of the points and their residuals about the line. [px]
    smooth_px : float, optional
        Width of the running mean that takes out the low-frequency part; by default a 32nd of the
        columns' span, at least 9. [px]

    Returns
    -------
    tuple of float
        (sigma_white, sigma_correlated, correlation_length): the standard deviation of the
        column-to-column part and of the running mean's part [px], and the 1/e lag of the latter's
        autocorrelation, at least ``smooth_px`` / 2 [px]. The covariance of two residuals d apart
        is then sigma_white^2 delta + sigma_correlated^2 exp(-d / correlation_length).
    """
    order = np.argsort(cols)
    c, r = np.asarray(cols, float)[order], np.asarray(residuals, float)[order]
    n = c.size
    if n < 8:
        return float(np.sqrt(np.mean(r**2))) if n else 0.0, 0.0, 1.0
    span = c[-1] - c[0]
    window = max(9.0, span / 32.0) if smooth_px is None else float(smooth_px)
    grid = np.arange(c[0], c[-1] + 1.0)
    filled = np.interp(grid, c, r)
    k = max(3, int(window) | 1)
    kernel = np.ones(k) / k
    low_grid = np.convolve(np.pad(filled, k // 2, mode="edge"), kernel, mode="valid")
    low = np.interp(c, grid, low_grid)
    white = r - low
    sigma_white = float(np.sqrt(np.sum(white**2) / max(1, n - 2)))
    sigma_corr = float(np.std(low))
    m = low_grid - low_grid.mean()
    if sigma_corr <= 0.0 or m.size < 4:
        return sigma_white, 0.0, window / 2.0
    spectrum = np.fft.rfft(m, 2 * m.size)
    acf = np.fft.irfft(spectrum * np.conj(spectrum))[: m.size]
    acf = acf / acf[0]
    below = np.flatnonzero(acf < math.exp(-1.0))
    length = float(below[0]) if below.size else float(m.size)
    return sigma_white, sigma_corr, max(length, window / 2.0)


def line_parameter_covariance(cols, centre_col_px, sigma_white, sigma_corr, length, max_points=400):
    """Covariance of (row at the centre column, slope) of a least-squares line under that residual model.

    The sandwich (A'A)^-1 A' C A (A'A)^-1 with C = sigma_white^2 I + sigma_corr^2 exp(-d / length);
    the correlated part on an evenly thinned set of at most ``max_points`` columns (it is smooth on
    the scale of ``length``, so thinning leaves it as it is). [px^2, px^2/px, 1]
    """
    u = np.asarray(cols, float) - centre_col_px
    a = np.column_stack([np.ones(u.size), u])
    white = sigma_white**2 * np.linalg.inv(a.T @ a)
    if sigma_corr <= 0.0:
        return white
    pick = np.linspace(0, u.size - 1, min(u.size, max_points)).astype(int)
    us, as_ = u[pick], a[pick]
    c = sigma_corr**2 * np.exp(-np.abs(us[:, None] - us[None, :]) / length)
    inv = np.linalg.inv(as_.T @ as_)
    return white + inv @ as_.T @ c @ as_ @ inv


def _angle_sigmas(geometry, slope, v0, beta, cov):
    ratio = geometry.fx_px / geometry.fy_px
    sigma_beta = math.sqrt(max(cov[1, 1], 0.0)) * ratio / (1.0 + (slope * ratio) ** 2)
    y0 = (v0 - geometry.cy_px) / geometry.fy_px * math.cos(beta)
    sigma_pitch = math.sqrt(max(cov[0, 0], 0.0)) / geometry.fy_px * math.cos(beta) / (1.0 + y0 * y0)
    return sigma_beta, sigma_pitch


def assess(fit, geometry: CameraGeometry, edges: EdgePoints | None = None, boundary=None):
    """The fit with its :class:`FitQuality`, or HorizonNotFound saying why it is not the horizon.

    Parameters
    ----------
    fit : app.models.horizon_detect.HorizonFit
        Of any detector.
    edges : EdgePoints, optional
        Edge points of every column, to judge a two-point line by the columns between its ends.
    boundary : SeaSkyBoundary, optional
        The sea_sky detector's boundary, which says where the line meets open sea.

    Returns
    -------
    HorizonFit
        The same fit, its sigmas replaced by those of the residual model (white plus correlated).

    Raises
    ------
    HorizonNotFound
        Fewer than :data:`MIN_INLIER_FRACTION` of the columns on the line ("land or ships cover
        N % of the horizon"), open sea over less than :data:`MIN_SPAN_FRACTION` of the width,
        residuals above :data:`MAX_RESIDUAL_RMS_PX`, or sky and sea closer than
        :data:`MIN_SEPARATION`. The pixel bounds (:data:`INLIER_PX`, :data:`MAX_RESIDUAL_RMS_PX`)
        are multiplied by :func:`app.models.horizon_boundary.pixel_scale` for a frame taller than
        its reference, as the detector's own reaches are.
    """
    w = geometry.width_px
    if fit.method == "two_point":
        if edges is None:
            raise ValueError("a two-point line is judged by the edge points of every column")
        cols, rows = edges.columns_px[edges.valid], edges.rows_px[edges.valid]
    else:
        cols, rows = fit.points_px[:, 0], fit.points_px[:, 1]
    residuals = rows - fit.rows_at(cols)
    # the pixel bounds grow with a frame taller than the detector's reference (see pixel_scale)
    scale = pixel_scale(geometry.height_px)
    on_line = np.abs(residuals) < INLIER_PX * scale
    n_in = int(on_line.sum())
    name = "the sea-sky boundary" if fit.method == "sea_sky" else f"the {fit.method} line"
    if fit.method in ("line_fit", "curve_fit") and residuals.size:
        rms_all = float(np.sqrt(np.mean(residuals**2)))
        if rms_all > MAX_RESIDUAL_RMS_PX * scale:
            raise HorizonNotFound(
                f"the edge points scatter {rms_all:.1f} px about {name} (at most {MAX_RESIDUAL_RMS_PX * scale:.3g} px): "
                "they do not lie on one horizon; something other than open sea meets the sky"
            )
    if n_in < MIN_INLIER_FRACTION * w:
        raise HorizonNotFound(
            f"land, ships or the foreground cover {100.0 * (1.0 - n_in / w):.0f} % of the horizon: "
            f"only {n_in} of {w} columns have an edge on {name} (at least {100 * MIN_INLIER_FRACTION:.0f} % needed)"
        )
    if boundary is not None:
        open_cols = np.flatnonzero(boundary.open_sea)
        open_fraction = float(boundary.open_sea.mean())
        if boundary.separation < MIN_SEPARATION:
            raise HorizonNotFound(
                f"sky and sea beside {name} are only {boundary.separation:.1f} standard deviations apart "
                f"(at least {MIN_SEPARATION:g}): glitter or haze hides the horizon"
            )
    else:
        open_cols = np.sort(cols[on_line])
        open_fraction = n_in / w
    span = float(open_cols[-1] - open_cols[0]) / (w - 1) if open_cols.size else 0.0
    if span < MIN_SPAN_FRACTION:
        raise HorizonNotFound(
            f"open sea meets the sky over only {100.0 * span:.0f} % of the width along {name} "
            f"(at least {100 * MIN_SPAN_FRACTION:.0f} %): too short a stretch to fix the roll"
        )
    res_in = residuals[on_line]
    rms = float(np.sqrt(np.mean(res_in**2)))
    if rms > MAX_RESIDUAL_RMS_PX * scale:
        raise HorizonNotFound(f"the edge points on {name} scatter {rms:.1f} px (at most {MAX_RESIDUAL_RMS_PX * scale:.3g} px)")
    sigma_w, sigma_c, length = residual_model(cols[on_line], res_in)
    if fit.method == "two_point":
        rho = math.exp(-(w - 1.0) / length)
        # the end points' own scatter (from their neighbours) is the white part of each
        point = fit.sigma_centre_row_px * math.sqrt(2.0) if math.isfinite(fit.sigma_centre_row_px) else sigma_w
        cov_c = np.diag(
            [
                0.5 * sigma_c**2 * (1.0 + rho),
                2.0 * sigma_c**2 * (1.0 - rho) / (w - 1.0) ** 2,
            ]
        )
        cov = cov_c + np.diag([0.5 * point**2, 2.0 * point**2 / (w - 1.0) ** 2])
    else:
        cov = line_parameter_covariance(cols[on_line], fit.centre_col_px, sigma_w, sigma_c, length)
        cov_c = cov - line_parameter_covariance(cols[on_line], fit.centre_col_px, sigma_w, 0.0, length)
    sigma_beta, sigma_pitch = _angle_sigmas(geometry, fit.slope_px, fit.centre_row_px, fit.beta_rad, cov)
    sigma_beta_c, sigma_pitch_c = _angle_sigmas(geometry, fit.slope_px, fit.centre_row_px, fit.beta_rad, cov_c)
    if fit.method == "curve_fit":
        # its own Jacobian errors already carry the curve; keep the larger
        sigma_beta, sigma_pitch = max(sigma_beta, fit.sigma_beta_rad), max(sigma_pitch, fit.sigma_pitch_rad)
    roll_glitter = pitch_glitter = 0.0
    if boundary is not None and boundary.glitter:
        # a systematic error of the edge over glitter, not averaged down by the columns
        row_glitter = GLITTER_ROW_SHARE * geometry.height_px
        roll_glitter = math.radians(GLITTER_ROLL_DEG)
        _, pitch_glitter = _angle_sigmas(geometry, fit.slope_px, fit.centre_row_px, fit.beta_rad, np.diag([row_glitter**2, 0.0]))
        sigma_beta, sigma_pitch = math.hypot(sigma_beta, roll_glitter), math.hypot(sigma_pitch, pitch_glitter)
        cov = cov + np.diag([row_glitter**2, 0.0])
    quality = FitQuality(
        n_inliers=n_in,
        inlier_fraction=n_in / w,
        open_sea_px=(float(open_cols[0]), float(open_cols[-1])),
        open_fraction=open_fraction,
        residual_rms_px=rms,
        sigma_white_px=sigma_w,
        sigma_correlated_px=sigma_c,
        correlation_length_px=length,
        sigma_roll_rad=sigma_beta,
        sigma_pitch_rad=sigma_pitch,
        sigma_roll_correlated_rad=min(sigma_beta_c, sigma_beta),
        sigma_pitch_correlated_rad=min(sigma_pitch_c, sigma_pitch),
        separation=None if boundary is None else float(boundary.separation),
        sigma_roll_glitter_rad=roll_glitter,
        sigma_pitch_glitter_rad=pitch_glitter,
    )
    return replace(
        fit,
        sigma_beta_rad=sigma_beta,
        sigma_pitch_rad=sigma_pitch,
        sigma_centre_row_px=math.sqrt(max(cov[0, 0], 0.0)),
        quality=quality,
    )
