"""Horizon detectors: the slope beta, the position and the pitch they imply, from one grey image.

Every detector returns a :class:`HorizonFit` in the conventions of :mod:`app.models.horizon_image`:
beta rises to the right, rows grow downwards, pixel centres sit at integers.
"""

import math
from dataclasses import dataclass

import cv2
import numpy as np

from app.models.horizon_edges import EdgePoints, edge_points
from app.models.horizon_image import CameraGeometry, horizon_rows, pitch_from_line

# the quality bounds are re-exported (``as``): the schemas read them from here
from app.models.horizon_quality import MAX_RESIDUAL_RMS_PX as MAX_RESIDUAL_RMS_PX
from app.models.horizon_quality import MIN_INLIER_FRACTION as MIN_INLIER_FRACTION
from app.models.horizon_quality import MIN_SEPARATION as MIN_SEPARATION
from app.models.horizon_quality import MIN_SPAN_FRACTION as MIN_SPAN_FRACTION
from app.models.horizon_quality import FitQuality, HorizonNotFound, assess
from app.models.horizon_sea_sky import sea_sky_boundary

DETECTORS = ("two_point", "line_fit", "robust", "curve_fit")
"""The detectors the lab's Monte Carlo compares on rendered images."""
PHOTO_DETECTORS = ("sea_sky", *DETECTORS)
"""Every detector a photo may be measured with; ``sea_sky`` (:mod:`app.models.horizon_sea_sky`) first."""
RANSAC_HYPOTHESES = 256


@dataclass(frozen=True)
class HorizonFit:
    """A detected horizon.

    ``beta_rad`` slope, rising to the right [rad], and ``sigma_beta_rad`` its residual-based
    standard error [rad]; ``centre_row_px`` the row of the horizon in the principal point's column
    and its error [px]; ``pitch_rad`` the pitch that row implies given the dip, and its error
    [rad]; ``slope_px`` d row / d column of the line at the centre [-]; ``points_px`` (N, 2) the
    (column, row) points used [px]; ``residuals_px`` their distance from the fitted line or curve,
    along the column [px].
    """

    method: str
    beta_rad: float
    sigma_beta_rad: float
    centre_row_px: float
    sigma_centre_row_px: float
    pitch_rad: float
    sigma_pitch_rad: float
    slope_px: float
    centre_col_px: float
    points_px: np.ndarray
    residuals_px: np.ndarray
    quality: "FitQuality | None" = None

    def rows_at(self, columns_px):
        """Rows of the fitted straight line (the vertex tangent for curve_fit). [px]"""
        return self.centre_row_px + self.slope_px * (np.asarray(columns_px, dtype=float) - self.centre_col_px)


def correlation_inflation(residuals) -> float:
    """Variance factor 1 + 2 sum(rho_k) of a mean over serially correlated residuals.

    Residuals of neighbouring columns share blur, smoothing and wave crests, so a least-squares
    variance that assumes independence is too small. The autocorrelation is summed up to its first
    non-positive lag (the initial positive sequence). [-]
    """
    r = np.asarray(residuals, dtype=float)
    n = r.size
    if n < 8 or not np.any(r):
        return 1.0
    r = r - r.mean()
    spectrum = np.fft.rfft(r, 2 * n)
    acf = np.fft.irfft(spectrum * np.conj(spectrum))[: n // 4]
    rho = acf[1:] / acf[0]
    stop = np.argmax(rho <= 0.0) if np.any(rho <= 0.0) else rho.size
    return float(1.0 + 2.0 * np.sum(rho[:stop]))


def _beta(geometry: CameraGeometry, slope_px: float) -> float:
    return math.atan(-slope_px * geometry.fx_px / geometry.fy_px)


def _line_fit(geometry, cols, rows, dip_rad, method, inflate=True) -> HorizonFit:
    """Least-squares row = v0 + b (u - cx) with residual-based errors."""
    n = cols.size
    if n < 3:
        raise HorizonNotFound("fewer than three edge points")
    cx = geometry.cx_px
    u = cols - cx
    um = u.mean()
    suu = float(np.sum((u - um) ** 2))
    if suu <= 0.0:
        raise HorizonNotFound("edge points in a single column")
    b = float(np.sum((u - um) * (rows - rows.mean())) / suu)
    v0 = float(rows.mean() - b * um)
    residuals = rows - (v0 + b * u)
    scatter, dof = residuals, n - 2
    if n >= 10:
        # the arc's bow is not noise: measure the scatter about a parabola (whose even term leaves
        # a least-squares slope over centred columns unchanged)
        basis = np.column_stack([np.ones(n), u - um, (u - um) ** 2])
        scatter, dof = rows - basis @ np.linalg.lstsq(basis, rows, rcond=None)[0], n - 3
    s2 = float(np.sum(scatter**2) / dof) * (correlation_inflation(scatter) if inflate else 1.0)
    return _finish(
        geometry, method, b, math.sqrt(s2 / suu), v0, math.sqrt(s2 * (1.0 / n + um**2 / suu)), dip_rad, cols, rows, residuals
    )


def _finish(
    geometry,
    method,
    slope,
    sigma_slope,
    v0,
    sigma_v0,
    dip_rad,
    cols,
    rows,
    residuals,
    beta=None,
    sigma_beta=None,
    pitch=None,
    sigma_pitch=None,
) -> HorizonFit:
    ratio = geometry.fx_px / geometry.fy_px
    beta = _beta(geometry, slope) if beta is None else beta
    if sigma_beta is None:
        sigma_beta = sigma_slope * ratio / (1.0 + (slope * ratio) ** 2)
    if pitch is None:
        pitch = float(pitch_from_line(geometry, beta, v0, dip_rad))
        y0 = (v0 - geometry.cy_px) / geometry.fy_px * math.cos(beta)
        sigma_pitch = sigma_v0 / geometry.fy_px * math.cos(beta) / (1.0 + y0 * y0)
    return HorizonFit(
        method=method,
        beta_rad=float(beta),
        sigma_beta_rad=float(sigma_beta),
        centre_row_px=float(v0),
        sigma_centre_row_px=float(sigma_v0),
        pitch_rad=float(pitch),
        sigma_pitch_rad=float(sigma_pitch),
        slope_px=float(slope),
        centre_col_px=geometry.cx_px,
        points_px=np.column_stack([cols, rows]),
        residuals_px=np.asarray(residuals, dtype=float),
    )


def _valid_points(edges: EdgePoints, minimum_fraction=0.5):
    ok = edges.valid
    if ok.sum() < max(3, minimum_fraction * ok.size):
        raise HorizonNotFound(f"a clear edge in only {int(ok.sum())} of {ok.size} columns")
    return edges.columns_px[ok], edges.rows_px[ok]


def _edges(image, edges, **options) -> EdgePoints:
    return edge_points(image, **options) if edges is None else edges


def two_point(
    image, geometry: CameraGeometry, dip_rad=0.0, edges: EdgePoints | None = None, neighbours=None, **options
) -> HorizonFit:
    """Naus 2019's method: the horizon row on the first and the last column of the matrix.

    Parameters
    ----------
    image : ndarray
        (H, W) grey image.
    geometry : CameraGeometry
        Camera at the image's resolution.
    dip_rad : float
        Depression of the horizon, for the pitch. [rad]
    edges : EdgePoints, optional
        Edge points of every column, if already found.
    neighbours : int, optional
        Columns next to each edge whose scatter about a local line gives the point error; by
        default W / 16, between 8 and 64.
    **options
        Passed to :func:`app.models.horizon_edges.edge_points`.

    Returns
    -------
    HorizonFit
        Two points; residuals zero. sigma_beta = sqrt(2) sigma_point / (W - 1), the quadrature sum
        of eq. (3)'s a1 and a2 terms with the measured point error in place of one pixel.

    Notes
    -----
    Naus 2019 eq. (1): tan(beta) = (y1 + y2) / w, here over the W - 1 px between the two column
    centres.
    """
    w = geometry.width_px
    k = neighbours or int(min(64, max(8, w // 16)))
    if edges is None:
        edges = edge_points(image, columns=np.r_[np.arange(k), np.arange(w - k, w)], **options)
    left = edges.columns_px < k
    right = edges.columns_px >= w - k
    first, last = np.flatnonzero(edges.columns_px == 0), np.flatnonzero(edges.columns_px == w - 1)
    if first.size == 0 or last.size == 0 or not (edges.valid[first[0]] and edges.valid[last[0]]):
        raise HorizonNotFound("no clear edge on the first or the last column")
    v_left, v_right = float(edges.rows_px[first[0]]), float(edges.rows_px[last[0]])
    scatter = []
    for side in (left & edges.valid, right & edges.valid):
        if side.sum() >= 4:
            c, r = edges.columns_px[side], edges.rows_px[side]
            scatter.append(r - np.polyval(np.polyfit(c, r, 1), c))
    if len(scatter) == 2:
        pooled = np.concatenate(scatter)
        sigma_point = float(np.sqrt(np.sum(pooled**2) / (pooled.size - 4)))
    else:
        sigma_point = float("nan")
    slope = (v_right - v_left) / (w - 1)
    cols, rows = np.array([0.0, w - 1.0]), np.array([v_left, v_right])
    return _finish(
        geometry,
        "two_point",
        slope,
        math.sqrt(2.0) * sigma_point / (w - 1),
        0.5 * (v_left + v_right),
        sigma_point / math.sqrt(2.0),
        dip_rad,
        cols,
        rows,
        np.zeros(2),
    )


def line_fit(image, geometry: CameraGeometry, dip_rad=0.0, edges: EdgePoints | None = None, **options) -> HorizonFit:
    """Least-squares straight line through the sub-pixel edge point of every column.

    Returns
    -------
    HorizonFit
        sigma from the residual scatter, inflated for the serial correlation of the residuals
        (:func:`correlation_inflation`).
    """
    cols, rows = _valid_points(_edges(image, edges, **options))
    return _line_fit(geometry, cols, rows, dip_rad, "line_fit")


def _ransac_inliers(geometry, cols, rows, seed, threshold_px):
    rng = np.random.default_rng(seed)
    n = cols.size
    i = rng.integers(0, n, RANSAC_HYPOTHESES)
    j = rng.integers(0, n, RANSAC_HYPOTHESES)
    # well-separated pairs only: a short base makes a poor slope
    keep = np.abs(cols[i] - cols[j]) >= geometry.width_px / 8.0
    if not np.any(keep):
        raise HorizonNotFound("edge points span too little of the width")
    i, j = i[keep], j[keep]
    slope = (rows[j] - rows[i]) / (cols[j] - cols[i])
    distance = np.abs(rows[None, :] - rows[i, None] - slope[:, None] * (cols[None, :] - cols[i, None])) / np.sqrt(
        1.0 + slope[:, None] ** 2
    )
    best = int(np.argmax(np.sum(distance < threshold_px, axis=1)))
    return distance[best] < threshold_px


def _robust_points(image, geometry, edges, seed, threshold_px, **options):
    cols, rows = _valid_points(_edges(image, edges, **options))
    threshold = threshold_px if threshold_px is not None else max(2.0, geometry.height_px / 500.0)
    inliers = _ransac_inliers(geometry, cols, rows, seed, threshold)
    for _ in range(3):
        if inliers.sum() < max(10, 0.5 * cols.size):
            raise HorizonNotFound(f"only {int(inliers.sum())} of {cols.size} edge points lie on one line")
        fit = _line_fit(geometry, cols[inliers], rows[inliers], 0.0, "robust", inflate=False)
        residuals = rows - fit.rows_at(cols)
        spread = 1.4826 * float(np.median(np.abs(residuals[inliers])))
        inliers = np.abs(residuals) < max(1.0, 3.5 * spread, threshold / 2.0)
    return cols[inliers], rows[inliers]


def robust(
    image, geometry: CameraGeometry, dip_rad=0.0, edges: EdgePoints | None = None, seed=0, threshold_px=None, **options
) -> HorizonFit:
    """RANSAC line through the edge points, then a least-squares refit of its inliers.

    Parameters
    ----------
    seed : int
        Seed of the hypothesis sampling, fixed so a given image always gives the same answer.
    threshold_px : float, optional
        Inlier distance of the consensus step; by default max(2, H / 500). [px]

    Returns
    -------
    HorizonFit
        Only the inliers as points; the refit keeps points within max(1 px, 3.5 robust sigma).
    """
    cols, rows = _robust_points(image, geometry, edges, seed, threshold_px, **options)
    return _line_fit(geometry, cols, rows, dip_rad, "robust")


def curve_fit(
    image,
    geometry: CameraGeometry,
    dip_rad=0.0,
    edges: EdgePoints | None = None,
    seed=0,
    threshold_px=None,
    iterations=12,
    **options,
) -> HorizonFit:
    """Fit of the projected tangent cone of known dip: the curved horizon, so the sagitta cannot bias beta.

    Parameters
    ----------
    dip_rad : float
        Depression of the horizon (:func:`app.models.horizon_image.horizon_dip`), which fixes the
        curvature; the camera's distortion in ``geometry`` is modelled too. [rad]

    Returns
    -------
    HorizonFit
        beta = roll + rotation and the pitch fitted directly (Gauss-Newton on the RANSAC inliers),
        errors from the residuals and the Jacobian; ``slope_px`` and ``centre_row_px`` describe the
        tangent at the principal point's column.
    """
    cols, rows = _robust_points(image, geometry, edges, seed, threshold_px, **options)
    start = _line_fit(geometry, cols, rows, dip_rad, "curve_fit", inflate=False)
    params = np.array([start.beta_rad, start.pitch_rad])

    def model(p, columns=cols):
        return horizon_rows(geometry, columns, dip_rad, p[0], p[1])

    step = 1e-7
    try:
        for _ in range(iterations):
            residuals = rows - model(params)
            jac = np.column_stack([(model(params + d) - model(params - d)) / (2.0 * step) for d in np.eye(2) * step])
            if not (np.all(np.isfinite(residuals)) and np.all(np.isfinite(jac))):
                # a step took the horizon off some columns' rays (past the tangent cone)
                raise ValueError("the horizon of a step misses some columns")
            delta, *_ = np.linalg.lstsq(jac, residuals, rcond=None)
            params = params + delta
            if np.max(np.abs(delta)) < 1e-13:
                break
    except ValueError as exc:
        raise HorizonNotFound(f"the curve fit left the valid attitudes: {exc}") from exc
    residuals = rows - model(params)
    if not np.all(np.isfinite(residuals)):
        raise HorizonNotFound("the fitted horizon misses some columns")
    s2 = float(np.sum(residuals**2) / (cols.size - 2)) * correlation_inflation(residuals)
    cov = s2 * np.linalg.inv(jac.T @ jac)
    centre = model(params, np.array([geometry.cx_px - 0.5, geometry.cx_px, geometry.cx_px + 0.5]))
    sigma_centre = math.sqrt(s2 / cols.size)
    return _finish(
        geometry,
        "curve_fit",
        float(centre[2] - centre[0]),
        0.0,
        float(centre[1]),
        sigma_centre,
        dip_rad,
        cols,
        rows,
        residuals,
        beta=params[0],
        sigma_beta=math.sqrt(cov[0, 0]),
        pitch=params[1],
        sigma_pitch=math.sqrt(cov[1, 1]),
    )


def undistort_points(geometry: CameraGeometry, cols, rows):
    """Edge points moved to where an ideal pinhole camera of the same fx, fy, cx, cy would see them.

    Returns
    -------
    tuple of ndarray
        (columns, rows) undistorted; the input as it is for a camera without distortion. [px]
    """
    cols, rows = np.asarray(cols, float), np.asarray(rows, float)
    if not geometry.distorted or cols.size == 0:
        return cols, rows
    k = np.array([[geometry.fx_px, 0.0, geometry.cx_px], [0.0, geometry.fy_px, geometry.cy_px], [0.0, 0.0, 1.0]])
    dist = np.array([geometry.k1, geometry.k2, geometry.p1, geometry.p2])
    pts = cv2.undistortPoints(np.column_stack([cols, rows]).reshape(-1, 1, 2), k, dist, P=k).reshape(-1, 2)
    return pts[:, 0], pts[:, 1]


def sea_sky(
    image, geometry: CameraGeometry, dip_rad=0.0, edges: EdgePoints | None = None, seed=0, threshold_px=None, **options
) -> HorizonFit:
    """The horizon as the boundary of a sky region over a sea region, robust to what covers it.

    Parameters
    ----------
    image : ndarray
        (H, W) grey or (H, W, 3) BGR image: colour helps tell sky from sea.
    geometry : CameraGeometry
        Its distortion coefficients, where given, undistort the boundary points before the fit.
    edges
        Unused (the boundary points come from the region model); accepted so every detector
        shares one call.
    threshold_px : float, optional
        RANSAC consensus distance; by default max(1.5, H / 400). [px]

    Returns
    -------
    HorizonFit
        Least-squares line through the inliers of :func:`app.models.horizon_sea_sky.sea_sky_boundary`,
        sigma from the residuals with their correlated part (:func:`residual_model`), and its
        :class:`FitQuality`.

    Raises
    ------
    HorizonNotFound
        No region-model line bounds sky over sea, or the line is below the documented quality
        (:func:`assess`).
    """
    try:
        boundary = sea_sky_boundary(image, threshold_px, seed)
    except ValueError as exc:
        raise HorizonNotFound(str(exc)) from None
    cols, rows = undistort_points(geometry, boundary.columns_px, boundary.rows_px)
    fit = _line_fit(geometry, cols, rows, dip_rad, "sea_sky")
    return assess(fit, geometry, boundary=boundary)


_METHODS = {"sea_sky": sea_sky, "two_point": two_point, "line_fit": line_fit, "robust": robust, "curve_fit": curve_fit}


def detect(image, geometry: CameraGeometry, method: str, dip_rad=0.0, edges: EdgePoints | None = None, **options) -> HorizonFit:
    """Run one of :data:`PHOTO_DETECTORS` on an image, grey (colour for sea_sky); see each detector."""
    if method not in _METHODS:
        raise ValueError(f"unknown detector {method!r}; choose from {PHOTO_DETECTORS}")
    return _METHODS[method](image, geometry, dip_rad, edges=edges, **options)


def detect_all(
    image, geometry: CameraGeometry, methods=DETECTORS, dip_rad=0.0, **edge_options
) -> dict[str, HorizonFit | HorizonNotFound]:
    """Every requested detector on one image, the edge search done once; failures are returned, not raised."""
    edges = edge_points(image, **edge_options)
    results: dict[str, HorizonFit | HorizonNotFound] = {}
    for method in methods:
        try:
            results[method] = detect(image, geometry, method, dip_rad, edges=edges)
        except HorizonNotFound as exc:
            results[method] = exc
    return results
