"""The star-altitude analysis (Bobkiewicz): one function per endpoint, each filling a result model.

The same :func:`analysis` result feeds the JSON API and the page.

How section 2 is applied to one planned altitude h:

- the body and the horizon point lie symmetric about the array middle on a line at ``direction_deg``
  to the rows, each f tan(h/2) from the middle (the placement 2.10 asks for);
- point factors (diffraction, pixel placement, flatness, pixel size) are errors of each end, the two
  ends added in quadrature; distance factors (row skew, tilt, principal point, focal length) are
  errors of the distance itself;
- the tilt lies in the plane of the line (its worst direction) and the focus splits the line
  ``split_ratio`` : 1, the observer's imperfect halving of section 2.5;
- the focal length comes from two stars ``calibration_distance_deg`` apart placed the same way;
- totals by :func:`app.models.celestial_errors.combine`; in a comparative measurement an array-wide
  factor leaves the change it undergoes when both points move ``comparative_mismatch_px`` along the line.
"""

import numpy as np

from app.cache import LRUCache
from app.catalog import CameraCatalog
from app.errors import InputError
from app.models import celestial as geo
from app.models import celestial_errors as err
from app.models.camera import PinholeCamera
from app.models.uncertainty import monte_carlo
from app.schemas import celestial as s
from app.services.cameras import camera_summary, resolve_camera
from app.services.celestial import advice as celestial_advice
from app.services.celestial import plots as celestial_plots

ASSUMED_F_NUMBER = 2.8
"""Aperture used when neither the request nor the camera gives one: D = f / 2.8."""
MC_SAMPLES = 20_000
MIN_FOCAL_LENGTH_PX = 10.0
"""Below this the pinhole model of a camera means nothing. [px]"""


def _arcmin(rad) -> float:
    return float(np.degrees(rad) * 60.0)


def angular_distance(req: s.AngularDistanceRequest) -> s.AngularDistanceResult:
    pp = req.principal_point_px
    pts = [(p.x_px - (pp.x_px if pp else 0.0), p.y_px - (pp.y_px if pp else 0.0)) for p in req.points]
    (x1, y1), (x2, y2) = pts
    d = float(geo.angular_distance(x1, y1, x2, y2, req.focal_length_px))
    vectors = geo.unit_vectors([x1, x2], [y1, y2], req.focal_length_px)
    return s.AngularDistanceResult(
        distance_deg=float(np.degrees(d)),
        distance_arcmin=_arcmin(d),
        unit_vectors=[[float(c) for c in v] for v in vectors],
        points_from_principal_point=[list(p) for p in pts],
    )


def _aperture(req: s.BudgetRequest, camera: PinholeCamera) -> tuple[float, str]:
    if req.aperture_mm is not None:
        return req.aperture_mm, "request"
    if camera.aperture_mm is not None:
        return camera.aperture_mm, "camera"
    return camera.focal_length_mm / ASSUMED_F_NUMBER, "assumed f/2.8"


def edge_radius_px(camera: PinholeCamera, direction_rad: float) -> float:
    """Distance from the array middle to its edge along a direction. [px]"""
    c, sn = abs(np.cos(direction_rad)), abs(np.sin(direction_rad))
    along_rows = camera.image_width_px / 2.0 / c if c > 1e-12 else np.inf
    along_cols = camera.image_height_px / 2.0 / sn if sn > 1e-12 else np.inf
    return float(min(along_rows, along_cols))


def _half_length(camera: PinholeCamera, angle_deg: float, direction_rad: float, field: str, what: str) -> float:
    f = camera.focal_length_px
    edge = edge_radius_px(camera, direction_rad)
    max_deg = float(np.degrees(2.0 * np.arctan(edge / f)))
    if angle_deg > max_deg:
        raise InputError(
            (field,),
            f"{what} of {angle_deg:g}° does not fit on the sensor: placed symmetric about the middle along "
            f"{np.degrees(direction_rad):g}° to the rows, its ends fall outside; at most {max_deg:.2f}° fits",
            "outside_sensor",
        )
    return float(f * np.tan(np.radians(angle_deg) / 2.0))


class _Budget:
    """The factors of section 2 for one camera and one planned altitude."""

    def __init__(self, camera: PinholeCamera, req: s.BudgetRequest):
        if camera.focal_length_px < MIN_FOCAL_LENGTH_PX:
            raise InputError(
                ("focal_length_mm",),
                f"the focal length is {camera.focal_length_px:.3g} px; it must be at least "
                f"{MIN_FOCAL_LENGTH_PX:g} px (focal length over pixel size)",
                "focal_length_too_short",
            )
        self.camera, self.req = camera, req
        self.f = camera.focal_length_px
        self.theta = np.radians(req.direction_deg)
        self.u = np.array([np.cos(self.theta), np.sin(self.theta)])
        self.r = _half_length(camera, req.altitude_deg, self.theta, "altitude_deg", "an altitude")
        self.r_cal = _half_length(
            camera, req.calibration_distance_deg, self.theta, "calibration_distance_deg", "a calibration distance"
        )
        self.beta = np.radians(req.altitude_deg) / 2.0
        self.edge_px = edge_radius_px(camera, self.theta)
        self.aperture_mm, self.aperture_source = _aperture(req, camera)
        self.pixel_um = camera.pixel_size_mm * 1000.0
        self.tilt = np.radians(req.tilt_deg)
        self.skew = np.radians(req.row_skew_deg)
        far = 2.0 * self.r / (1.0 + req.split_ratio)
        self.parts = (far, req.split_ratio * far)
        if self.tilt > 0 and req.split_ratio * far >= self.f / np.sin(self.tilt):
            raise InputError(
                ("tilt_deg",),
                f"an array tilted by {req.tilt_deg:g}° reaches the plane of the objective "
                f"{self.f / np.sin(self.tilt):.0f} px from the focus, inside this altitude's line",
                "tilt_too_large",
            )
        self.dist_error = np.radians(req.calibration_distance_error_arcmin / 60.0)
        if req.comparative_mismatch_px >= self.parts[1]:
            raise InputError(
                ("comparative_mismatch_px",),
                f"a miss of {req.comparative_mismatch_px:g} px is not smaller than the "
                f"shorter part of the line ({self.parts[1]:.0f} px): that is no comparative measurement",
                "mismatch_too_large",
            )

    def points(self, shift_px: float = 0.0):
        p1 = self.u * (self.r + shift_px)
        p2 = self.u * (-self.r + shift_px)
        return p1, p2

    # array-wide factors as functions of a shift of both points along the line (comparative residuals)
    def ends(self, shifts) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """x1, y1, x2, y2 of the two points moved along the line by each of ``shifts`` (:meth:`points` of each)."""
        s = np.asarray(shifts, dtype=float)
        (ux, uy), near, far = self.u, self.r + s, -self.r + s
        return ux * near, uy * near, ux * far, uy * far

    def skew_rad(self, shifts) -> np.ndarray:
        """The skew's distance error with both points moved by each of ``shifts``, in one call. [rad]"""
        return err.row_skew_distance_error_rad(*self.ends(shifts), self.skew, self.f)

    def flatness_point_rad(self, shift=0.0) -> np.ndarray:
        p1, p2 = self.points(shift)
        return err.flatness_angle_rad(np.array([np.hypot(*p1), np.hypot(*p2)]), self.req.flatness_um, self.pixel_um, self.f)

    def flatness_rad(self) -> float:
        """The two points' errors in quadrature."""
        return float(np.hypot(*self.flatness_point_rad()))

    def flatness_residual_rad(self, shift: float) -> float:
        """What is left of the flatness errors, point by point, when both points move by ``shift``."""
        return float(np.hypot(*(self.flatness_point_rad(shift) - self.flatness_point_rad())))

    def tilt_rad(self, shift=0.0):
        far, near = self.parts
        return float(err.tilt_distance_error_rad(far + shift, near - shift, self.tilt, self.f))

    def principal_point_px(self, shifts) -> np.ndarray:
        """The principal point's distance error with both points moved by each of ``shifts``, in one call. [px]"""
        dx, dy = self.req.principal_point_dx_px, self.req.principal_point_dy_px
        return err.principal_point_error_px(*self.ends(shifts), dx, dy, self.f)

    def calibration(self):
        (x1, y1), (x2, y2) = self.u * self.r_cal, -self.u * self.r_cal
        prop = geo.focal_length_calibration_error(x1, y1, x2, y2, self.f, self.req.location_error_px, self.dist_error)
        n = self.req.calibrations
        sigma_f = float(prop.total) / np.sqrt(n)
        mc = _calibration_monte_carlo(
            (float(x1), float(y1), float(x2), float(y2)),
            float(np.radians(self.req.calibration_distance_deg)),
            self.req.location_error_px,
            float(self.dist_error),
        )
        (b1, c1), (b2, c2) = self.points()
        dd_df = float(geo.angular_distance_partials(b1, c1, b2, c2, self.f)["f"])
        return sigma_f, mc / np.sqrt(n), abs(dd_df) * sigma_f, [[float(x1), float(y1)], [float(x2), float(y2)]]


_CALIBRATIONS: LRUCache[float] = LRUCache(64)
"""Monte Carlo sigmas of the focal-length calibration by its inputs: they depend on the camera and the calibration
(the stars' distance, its error, the location error), not on the altitude measured, so a new altitude, direction
or array error takes its draw from here."""


def _calibration_monte_carlo(
    points_px: tuple[float, float, float, float], distance_rad: float, location_px: float, distance_error_rad: float
) -> float:
    """Standard deviation of the focal length calibrated from two stars at ``points_px`` (x1, y1, x2, y2) a known
    ``distance_rad`` apart, :data:`MC_SAMPLES` draws of both errors (seed 0). [px]"""

    def draw() -> float:
        x1, y1, x2, y2 = points_px
        _, sigma = monte_carlo(
            lambda x1, y1, x2, y2, distance: geo.calibrate_focal_length_px(x1, y1, x2, y2, distance),
            means={"x1": x1, "y1": y1, "x2": x2, "y2": y2, "distance": distance_rad},
            sigmas={"x1": location_px, "y1": location_px, "x2": location_px, "y2": location_px, "distance": distance_error_rad},
            samples=MC_SAMPLES,
        )
        return sigma

    return _CALIBRATIONS.get_or_compute((points_px, distance_rad, location_px, distance_error_rad), draw)


MAP_SETS = 32
_MAPS: LRUCache[list] = LRUCache(MAP_SETS)
"""The principal-point maps (Fig. 9) by camera and grid size, all they read: a new altitude or error leaves them."""


def _maps(camera: PinholeCamera, req: s.CelestialAnalysisRequest) -> list:
    return _MAPS.get_or_compute((camera, req.map_points), lambda: celestial_plots.maps(camera, req))


def _factor(
    fid: str, name: str, per: str, error_arcmin: float, error_px, altitude_arcmin, comparative_arcmin, note: str
) -> s.Factor:
    c = err.FACTOR_CLASSES[fid]
    return s.Factor(
        id=fid,
        name=name,
        section=c.section,
        kind=c.kind,
        extent=c.extent,
        per=per,
        error_arcmin=error_arcmin,
        error_px=None if error_px is None else float(error_px),
        altitude_arcmin=altitude_arcmin,
        comparative_arcmin=comparative_arcmin,
        note=note,
    )


def _budget(camera: PinholeCamera, req: s.BudgetRequest) -> tuple[s.BudgetResult, _Budget]:
    b = _Budget(camera, req)
    f, beta, e = b.f, b.beta, req.location_error_px
    d_mis = req.comparative_mismatch_px
    sqrt2 = np.sqrt(2.0)

    u = float(err.diffraction_rad(req.wavelength_nm, b.aperture_mm))
    placement = float(err.resolving_power_rad(beta, f, req.placement_error_px)) if req.placement_error_px > 0 else 0.0
    pixel = float(err.resolving_power_rad(beta, f, e))
    edge_beta = np.arctan(b.edge_px / f)
    # each array-wide factor as it is and with both points moved by the comparative mismatch (its residual)
    skew, skew_mismatch = b.skew_rad((0.0, d_mis)).tolist()
    pp_px, pp_mismatch = b.principal_point_px((0.0, d_mis)).tolist()
    flat, tilt = b.flatness_rad(), b.tilt_rad()
    sigma_f, mc_sigma_f, focal_rad, stars = b.calibration()
    far, near = b.parts

    factors = [
        _factor(
            "diffraction",
            "Optics: diffraction bound u",
            "point",
            _arcmin(u),
            u * f,
            sqrt2 * _arcmin(u),
            sqrt2 * _arcmin(u),
            f"eq. (3) at {req.wavelength_nm:g} nm, D = {b.aperture_mm:.3g} mm ({b.aperture_source}); two points, in quadrature",
        ),
        _factor(
            "pixel_placement",
            "Pixel-centre placement",
            "point",
            _arcmin(np.arctan(req.placement_error_px / f)),
            req.placement_error_px,
            sqrt2 * _arcmin(placement),
            sqrt2 * _arcmin(placement),
            "2.2: two orders below the pixel size",
        ),
        _factor(
            "row_skew",
            "Non-perpendicular pixel rows",
            "distance",
            abs(_arcmin(skew)),
            err.row_skew_shift_px(b.r, b.skew),
            abs(_arcmin(skew)),
            abs(_arcmin(skew_mismatch - skew)),
            "2.3: shift at the body's distance from the middle; none on a distance along an edge",
        ),
        _factor(
            "flatness",
            "Flatness of the array",
            "point",
            _arcmin(flat) / sqrt2,
            err.flatness_shift_px(req.flatness_um, b.pixel_um, beta),
            _arcmin(flat),
            _arcmin(b.flatness_residual_rad(d_mis)),
            f"2.4: half of {req.flatness_um:g} µm off the plane, at {np.degrees(beta):.1f}° from the focus",
        ),
        _factor(
            "array_tilt",
            "Tilt of the array to the optical axis",
            "distance",
            abs(_arcmin(tilt)),
            float(err.tilt_distance_error_px(far, near, b.tilt, f)),
            abs(_arcmin(tilt)),
            abs(_arcmin(b.tilt_rad(d_mis) - tilt)),
            f"eqs. (4)-(5): {req.tilt_deg:g}° in the plane of the line, "
            f"parts {far:.0f} and {near:.0f} px either side of the focus",
        ),
        _factor(
            "pixel_size",
            "Pixel size (location to half a pixel)",
            "point",
            _arcmin(err.resolving_power_rad(0.0, f, e)),
            e,
            sqrt2 * _arcmin(pixel),
            sqrt2 * _arcmin(pixel),
            f"2.6 near the focus; in the altitude eq. (6) at {np.degrees(beta):.1f}°, two points in quadrature",
        ),
        _factor(
            "resolving_power_edge",
            "Resolving power at the field edge",
            "point",
            _arcmin(err.resolving_power_rad(edge_beta, f, e)),
            e,
            None,
            None,
            f"eq. (6) at the edge, {np.degrees(edge_beta):.1f}° from the focus; counted in pixel size",
        ),
        _factor(
            "principal_point",
            "Principal point away from the array middle",
            "distance",
            abs(_arcmin(pp_px / f)),
            abs(pp_px),
            abs(_arcmin(pp_px / f)),
            abs(_arcmin((pp_mismatch - pp_px) / f)),
            f"eqs. (7)-(8): focus at ({req.principal_point_dx_px:g}, {req.principal_point_dy_px:g}) px from the middle",
        ),
        _factor(
            "focal_length",
            "Focal length from a two-star calibration",
            "distance",
            _arcmin(focal_rad),
            sigma_f,
            _arcmin(focal_rad),
            _arcmin(focal_rad),
            f"2.10: stars {req.calibration_distance_deg:g}° apart, {req.calibrations} calibration(s); σ_f = {sigma_f:.2f} px",
        ),
    ]
    in_total = {x.id: x.altitude_arcmin for x in factors if x.altitude_arcmin is not None}
    residuals = {x.id: x.comparative_arcmin for x in factors if x.extent == "array"}
    totals = err.combine(in_total, residuals)
    dominant = max(in_total, key=lambda k: in_total[k])
    geometry = s.Geometry(
        focal_length_px=f,
        body_px=[float(v) for v in b.points()[0]],
        horizon_px=[float(v) for v in b.points()[1]],
        half_length_px=b.r,
        field_angle_deg=float(np.degrees(beta)),
        max_altitude_deg=float(np.degrees(2 * edge_beta)),
        calibration_stars_px=stars,
        aperture_mm=b.aperture_mm,
        aperture_source=b.aperture_source,
    )
    result = s.BudgetResult(
        factors=factors,
        total_arcmin=totals.total_arcmin,
        total_worst_case_arcmin=totals.worst_case_arcmin,
        total_comparative_arcmin=totals.comparative_arcmin,
        random_arcmin=totals.random_arcmin,
        systematic_arcmin=totals.systematic_arcmin,
        demand_arcmin=req.demand_arcmin,
        meets_demand=totals.comparative_arcmin <= req.demand_arcmin,
        meets_demand_uncalibrated=totals.total_arcmin <= req.demand_arcmin,
        dominant_factor=dominant,
        focal_length_sigma_px=sigma_f,
        focal_length_monte_carlo_sigma_px=float(mc_sigma_f) if np.isfinite(mc_sigma_f) else None,
        geometry=geometry,
    )
    return result, b


def camera_of(catalog: CameraCatalog, req: s.BudgetRequest) -> PinholeCamera:
    """The catalog or custom camera of the request, or the one it gives in pixels."""
    pc = req.pixel_camera
    if pc is None:
        return resolve_camera(catalog, req.camera, req.focal_length_mm)
    if {"camera", "focal_length_mm"} & req.model_fields_set:
        raise InputError(("pixel_camera",), "give either camera (and focal_length_mm) or pixel_camera, not both", "camera_twice")
    mm = pc.pixel_size_um / 1000.0
    return PinholeCamera(
        "Camera given in pixels",
        pc.image_width_px * mm,
        pc.image_height_px * mm,
        pc.image_width_px,
        pc.image_height_px,
        pc.focal_length_px * mm,
    )


def error_budget(catalog: CameraCatalog, req: s.BudgetRequest) -> s.BudgetResult:
    camera = camera_of(catalog, req)
    return _budget(camera, req)[0]


def _calculator(camera: PinholeCamera, req: s.CelestialAnalysisRequest, budget: s.BudgetResult) -> s.Calculator:
    w, h = camera.image_width_px, camera.image_height_px
    cx, cy = w / 2.0, h / 2.0
    body, horizon = budget.geometry.body_px, budget.geometry.horizon_px
    given = [req.calc_x1_px, req.calc_y1_px, req.calc_x2_px, req.calc_y2_px]
    default = [cx + body[0], cy - body[1], cx + horizon[0], cy - horizon[1]]
    values = [d if g is None else g for g, d in zip(given, default)]
    for name, v, limit in zip(("calc_x1_px", "calc_y1_px", "calc_x2_px", "calc_y2_px"), values, (w, h, w, h)):
        if not 0.0 <= v <= limit:
            raise InputError((name,), f"{name} = {v:g} px lies outside the {w} x {h} px sensor (0-{limit} px)", "outside_sensor")
    x1, y1, x2, y2 = values[0] - cx, cy - values[1], values[2] - cx, cy - values[3]
    f = camera.focal_length_px
    d = float(geo.angular_distance(x1, y1, x2, y2, f))
    dx, dy = req.principal_point_dx_px, req.principal_point_dy_px
    d_true = float(geo.angular_distance(x1 + dx, y1 + dy, x2 + dx, y2 + dy, f))
    return s.Calculator(
        points_px=[[values[0], values[1]], [values[2], values[3]]],
        principal_point_px=[cx, cy],
        distance_deg=float(np.degrees(d)),
        distance_arcmin=_arcmin(d),
        offset_focus_distance_deg=float(np.degrees(d_true)),
        principal_point_error_px=float(err.principal_point_error_px(x1, y1, x2, y2, dx, dy, f)),
    )


def analysis(catalog: CameraCatalog, req: s.CelestialAnalysisRequest, plots: bool = True) -> s.CelestialAnalysisResult:
    """The whole star-altitude plan. ``plots=False`` leaves the plot and map lists empty: the JSON API without
    ``include=plots``."""
    camera = camera_of(catalog, req)
    budget, b = _budget(camera, req)
    red = geo.observed_altitude(
        req.altitude_deg, req.height_m, req.refraction_k, req.temperature_c, req.pressure_hpa, req.earth_radius_m
    )
    reduction = s.Reduction(
        measured_altitude_deg=req.altitude_deg,
        dip_arcmin=float(red["dip_arcmin"]),
        apparent_altitude_deg=float(red["apparent_altitude_deg"]),
        refraction_arcmin=float(red["refraction_arcmin"]),
        observed_altitude_deg=float(red["observed_altitude_deg"]),
        observed_error_arcmin=budget.total_comparative_arcmin,
    )
    return s.CelestialAnalysisResult(
        camera=camera_summary(catalog, req.camera if req.pixel_camera is None else None, camera),
        budget=budget,
        reduction=reduction,
        calculator=_calculator(camera, req, budget),
        verdict=celestial_advice.verdict(budget),
        plots=celestial_plots.plots(camera, req, budget, reduction) if plots else [],
        maps=_maps(camera, req) if plots else [],
        recommendations=celestial_advice.recommendations(req, budget),
        discrepancies=celestial_advice.discrepancies(camera, req),
    )
