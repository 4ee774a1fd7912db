"""The horizon-tilt analysis: one function per endpoint, each filling a result model.

The same :func:`analysis` result feeds the JSON API, the page and the PDF report.
"""

from dataclasses import dataclass

import numpy as np

from app.cache import LRUCache
from app.catalog import CameraCatalog
from app.models import earth
from app.models.attitude_sensors import REFERENCE_SENSORS
from app.models.camera import PinholeCamera, field_of_view
from app.models.horizon import sagitta_m, sagitta_px, slope_resolution, threshold_height
from app.models.horizon_error import INPUTS, edge_angles, matrix_chord
from app.models.horizon_rotation import (
    rotated_slope_geometry,
    rotated_slope_mean_error,
    rotated_slope_monte_carlo,
    usable_chord,
)
from app.models.uncertainty import Propagation
from app.schemas import horizon as s
from app.services import survey as survey_service
from app.services.cameras import camera_summary, focal_range_mm, resolve_camera
from app.services.horizon import advice as horizon_advice
from app.services.horizon import operating_point
from app.services.horizon import plots as horizon_plots
from app.services.horizon import rotation as rotation_advice

FOCAL_CURVES = 6
"""Number of focal lengths of the m_beta(beta) family (Figure 19)."""
ANALYSIS_MC_SAMPLES = 10_000


def _deg(x):
    return np.degrees(x)


def _chord(camera: PinholeCamera, rotation_deg: float) -> float:
    return float(matrix_chord(camera.sensor_width_mm, camera.sensor_height_mm, np.radians(rotation_deg)))


def resolution(catalog: CameraCatalog, req: s.HorizonResolutionRequest) -> s.HorizonResolutionResult:
    camera = resolve_camera(catalog, req.camera, req.focal_length_mm)
    chord = _chord(camera, req.rotation_deg)
    return s.HorizonResolutionResult(
        camera_name=camera.name,
        focal_length_mm=camera.focal_length_mm,
        fov_h_deg=float(_deg(field_of_view(chord, camera.focal_length_mm))),
        r_beta_deg=float(_deg(slope_resolution(camera.pixel_size_mm, chord, camera.focal_length_mm))),
        pixel_size_um=camera.pixel_size_mm * 1000.0,
        chord_width_mm=chord,
    )


def threshold(catalog: CameraCatalog, req: s.ThresholdRequest) -> s.ThresholdResult:
    camera = resolve_camera(catalog, req.camera, req.focal_length_mm)
    h_star = float(
        threshold_height(req.wave_height_m, camera.pixel_size_mm, camera.focal_length_mm, req.refraction_k, req.earth_radius_m)
    )
    return s.ThresholdResult(
        threshold_height_m=h_star,
        threshold_distance_m=float(earth.horizon_distance(h_star, req.refraction_k, req.earth_radius_m)),
        r_beta_deg=float(_deg(slope_resolution(camera.pixel_size_mm, camera.sensor_width_mm, camera.focal_length_mm))),
        wave_height_m=req.wave_height_m,
    )


def sagitta(catalog: CameraCatalog, req: s.SagittaRequest) -> s.SagittaResult:
    if req.camera is not None:
        camera = resolve_camera(catalog, req.camera, req.focal_length_mm)
        fov, p_h = camera.fov_h_rad, camera.image_width_px
    else:
        fov, p_h = np.radians(req.fov_h_deg), req.image_width_px
    k, r, model = req.refraction_k, req.earth_radius_m, req.dip_model
    return s.SagittaResult(
        sagitta_m=float(sagitta_m(req.height_m, fov, k, r, model)),
        sagitta_px=float(sagitta_px(req.height_m, fov, p_h, k, r, model)),
        horizon_distance_m=float(earth.horizon_distance(req.height_m, k, r)),
        horizon_circle_radius_m=float(earth.horizon_circle_radius(req.height_m, k, r, model)),
        dip_deg=float(_deg(earth.horizon_dip(req.height_m, k, r, model))),
        fov_h_deg=float(_deg(fov)),
        dip_model=model,
    )


def operating_point_analysis(catalog: CameraCatalog, req: s.OperatingPointRequest) -> s.OperatingPointResult:
    return operating_point.operating_point(catalog, req)


def requirement(catalog: CameraCatalog, req: s.RequirementRequest) -> s.RequirementResult:
    return operating_point.requirement(catalog, req)


def _slope_inputs(camera: PinholeCamera, options: s.ErrorOptions, focal_length_mm=None, rotation_deg=None):
    """The camera, its rotation and the plan's error options as :func:`rotated_slope_geometry` takes them:
    the options' overrides, else the camera's calibrated m_f, else one pixel (eqs. (13)-(14), in the
    geometric convention the angle one pixel subtends at the edge point)."""
    f = camera.focal_length_mm if focal_length_mm is None else focal_length_mm
    psi = np.radians(options.rotation_deg if rotation_deg is None else rotation_deg)
    m_f = camera.m_f_mm(options.m_f_mm)
    camera_args = (camera.sensor_width_mm, camera.sensor_height_mm, camera.image_width_px, camera.image_height_px, f, psi)
    return camera_args, dict(
        m_f_mm=m_f, m_w_mm=options.m_w_mm, m_alpha_rad=options.m_alpha_rad, convention=options.alpha_convention
    )


def slope_error_curve(camera: PinholeCamera, options: s.ErrorOptions, beta_deg, focal_length_mm=None, rotation_deg=None):
    """m_beta of one camera over slopes ``beta_deg`` [deg] with a plan's error options: eq. (3) generalised
    to the two points where the horizon crosses the (rotated) matrix boundary.

    It is eq. (3) itself while the horizon crosses the left and right edges of an unrotated matrix, and
    covers slopes past the matrix corner (top and bottom edges). The input errors are those of
    :func:`_slope_inputs`. ``focal_length_mm`` and ``rotation_deg`` may be arrays (sweeps); everything
    broadcasts. Returns the :class:`~app.models.uncertainty.Propagation` [rad].
    """
    camera_args, errors = _slope_inputs(camera, options, focal_length_mm, rotation_deg)
    return rotated_slope_mean_error(
        np.radians(np.asarray(beta_deg, dtype=float)), *camera_args, **errors, alpha_correlation=options.alpha_correlation
    )


def slope_monte_carlo_deg(camera: PinholeCamera, options: s.ErrorOptions, beta_deg: float, samples: int, seed: int) -> float:
    """Standard deviation of eq. (1) drawn with the plan's input errors, on the same geometry as
    :func:`slope_error_curve` (the side the horizon crosses as w, the slope to it). [deg]"""
    camera_args, errors = _slope_inputs(camera, options)
    return float(
        _deg(
            rotated_slope_monte_carlo(
                np.radians(beta_deg),
                *camera_args,
                **errors,
                alpha_correlation=options.alpha_correlation,
                samples=samples,
                seed=seed,
            )
        )
    )


def _mean_error(camera: PinholeCamera, options: s.ErrorOptions, beta_deg: float, p: Propagation | None = None):
    """The key m_beta of a plan; ``p``: its :func:`slope_error_curve` at ``beta_deg``, if already computed."""
    psi, beta = np.radians(options.rotation_deg), np.radians(beta_deg)
    chord = float(usable_chord(camera.sensor_width_mm, camera.sensor_height_mm, psi, beta))
    camera_args, errors = _slope_inputs(camera, options)
    # eq. (1)'s w is the matrix side the horizon spans (the height past the corner), its slope taken to that side
    g = rotated_slope_geometry(beta, *camera_args, **errors)
    across, slope = float(g.across_mm), float(g.slope_rad)
    p = slope_error_curve(camera, options, beta_deg) if p is None else p
    return s.HorizonMeanErrorResult(
        m_beta_deg=float(_deg(p.total)),
        components_deg=s.HorizonComponents(**{n: float(_deg(p.components[n])) for n in INPUTS}),
        contribution_pct=s.HorizonComponents(**{n: float(p.contribution_pct[n]) for n in INPUTS}),
        input_errors=s.HorizonInputErrorsOut(
            m_f_mm=float(g.errors.m_f_mm), m_w_mm=float(g.errors.m_w_mm), m_alpha_rad=float(g.errors.m_alpha_rad)
        ),
        alpha_deg=float(_deg(edge_angles(slope, across, camera.focal_length_mm, options.alpha_convention))),
        chord_width_mm=chord,
        focal_length_mm=camera.focal_length_mm,
        edge_pair=str(g.edge_pair),
    )


def mean_error(catalog: CameraCatalog, req: s.HorizonMeanErrorRequest) -> s.HorizonMeanErrorResult:
    camera = resolve_camera(catalog, req.camera, req.focal_length_mm)
    return _mean_error(camera, req, req.beta_deg)


def monte_carlo(catalog: CameraCatalog, req: s.MonteCarloRequest) -> s.MonteCarloResult:
    camera = resolve_camera(catalog, req.camera, req.focal_length_mm)
    analytic = _mean_error(camera, req, req.beta_deg)
    std = slope_monte_carlo_deg(camera, req, req.beta_deg, req.samples, req.seed)
    return s.MonteCarloResult(m_beta_deg=std, analytic_m_beta_deg=analytic.m_beta_deg, samples=req.samples, seed=req.seed)


def _sea_state(req) -> s.SeaStateOut:
    wave, description, state = operating_point.sea(req)
    return s.SeaStateOut(douglas=state, description=description, wave_height_m=wave)


def _focal_lengths(camera: PinholeCamera, zoom: tuple[float, float] | None, count: int) -> tuple[np.ndarray, bool]:
    """Focal lengths of the zoom curves: the zoom range, or 0.5-2 f for a fixed lens (other lenses)."""
    if zoom is not None:
        return np.linspace(zoom[0], zoom[1], count), True
    return np.linspace(0.5 * camera.focal_length_mm, 2.0 * camera.focal_length_mm, count), False


ROTATIONS_DEG = np.linspace(0.0, 90.0, 91)
"""Rotations about the optical axis of the m_beta(psi) curve. [deg]"""
SLOPE_PARTS = 32
"""Slope parts kept (:func:`_slopes`, :func:`_at_beta` and their curves): a plan that changes only its height, sea,
survey or field inputs takes them from the cache."""
_SLOPES: LRUCache["_Slopes"] = LRUCache(SLOPE_PARTS)
_AT_BETA: LRUCache["_AtBeta"] = LRUCache(SLOPE_PARTS)
_SLOPE_CURVES: LRUCache["_SlopeCurves"] = LRUCache(SLOPE_PARTS)
_ROTATION_CURVES: LRUCache[np.ndarray] = LRUCache(SLOPE_PARTS)
_REQUIREMENTS: LRUCache[s.RequirementResult] = LRUCache(SLOPE_PARTS)
"""The page's requirement (heights x focal lengths x rotations for the plan's order) by its question, which does not
hold the operating height: a new height takes it from here."""


def _frozen(x: np.ndarray) -> np.ndarray:
    x = np.asarray(x)
    x.flags.writeable = False
    return x


@dataclass(frozen=True)
class _Slopes:
    """What the key numbers and the advice take from the camera, its zoom and the plan's eq. (3) options over the
    slopes [0, beta_max] alone: not from the slope of interest, the height, the sea or the survey. Shared between
    results: read only."""

    focal_sweep: np.ndarray
    is_zoom: bool
    rotation: rotation_advice.RotationAdvice


@dataclass(frozen=True)
class _SlopeCurves:
    """The curves over the slopes that only the plots draw (:func:`_slope_curves`), with the same key as
    :class:`_Slopes`. Shared between results: read only."""

    curve: Propagation
    """m_beta over the plan's slopes (Figure 16). [rad]"""
    family: list[np.ndarray]
    """m_beta over the slopes at each of :data:`FOCAL_CURVES` focal lengths (Figure 19). [rad]"""
    focal_family: np.ndarray


@dataclass(frozen=True)
class _AtBeta:
    """What the key numbers and the advice take from the camera and the eq. (3) options at the plan's slope beta
    (still not from the height, the sea or the survey). Shared between results: read only."""

    key: s.HorizonMeanErrorResult
    monte_carlo_m_beta_deg: float
    sweep_m_beta: np.ndarray
    """m_beta at beta over :attr:`_Slopes.focal_sweep`. [rad]"""
    rotated_m_beta_deg: float
    best_focal_length_mm: float
    best_focal_m_beta_deg: float


def _slope_key(camera: PinholeCamera, zoom, req: s.HorizonAnalysisRequest, *names: str) -> tuple:
    return (camera, zoom, *(getattr(req, n) for n in s.ErrorOptions.model_fields), *(getattr(req, n) for n in names))


def _slopes(camera: PinholeCamera, zoom, req: s.HorizonAnalysisRequest) -> _Slopes:
    def compute() -> _Slopes:
        # Zoom trade-off (Figures 9, 17-18) and rotation about the optical axis (conclusion 4): the horizon at
        # slope beta runs at psi + beta to the rows, so the best psi depends on the slopes expected, [-beta_max, beta_max].
        focal_sweep, is_zoom = _focal_lengths(camera, zoom, 60)
        conv, rho = req.alpha_convention, req.alpha_correlation
        rotation = rotation_advice.advise(camera, req.beta_max_deg, conv, rho, req.m_f_mm, req.m_w_mm, req.m_alpha_rad)
        return _Slopes(focal_sweep=_frozen(focal_sweep), is_zoom=is_zoom, rotation=rotation)

    return _SLOPES.get_or_compute(_slope_key(camera, zoom, req, "beta_max_deg", "beta_points"), compute)


def _slope_curves(camera: PinholeCamera, zoom, req: s.HorizonAnalysisRequest) -> _SlopeCurves:
    def compute() -> _SlopeCurves:
        beta_deg = np.degrees(np.linspace(0.0, np.radians(req.beta_max_deg), req.beta_points))
        focal_family, _ = _focal_lengths(camera, zoom, FOCAL_CURVES)
        family = slope_error_curve(camera, req, beta_deg[None, :], focal_length_mm=focal_family[:, None]).total
        curve = slope_error_curve(camera, req, beta_deg)
        return _SlopeCurves(
            curve=Propagation(
                _frozen(curve.total),
                {n: _frozen(v) for n, v in curve.components.items()},
                {n: _frozen(v) for n, v in curve.contribution_pct.items()},
            ),
            family=[_frozen(row) for row in family],
            focal_family=_frozen(focal_family),
        )

    return _SLOPE_CURVES.get_or_compute(_slope_key(camera, zoom, req, "beta_max_deg", "beta_points"), compute)


def _at_beta(camera: PinholeCamera, zoom, req: s.HorizonAnalysisRequest, slopes: _Slopes) -> _AtBeta:
    def compute() -> _AtBeta:
        # one call over the focal sweep, then the plan's focal length unrotated and at the advised rotation
        n, f = len(slopes.focal_sweep), camera.focal_length_mm
        focals = np.append(slopes.focal_sweep, [f, f])
        rotations = np.append(np.full(n + 1, req.rotation_deg), slopes.rotation.rotation_deg)
        at = slope_error_curve(camera, req, req.beta_deg, focal_length_mm=focals, rotation_deg=rotations)
        sweep, rotated = at.total[:n], at.total[n + 1]
        f_best = float(slopes.focal_sweep[np.argmin(sweep)]) if slopes.is_zoom else camera.focal_length_mm
        here = Propagation(
            at.total[n], {k: v[n] for k, v in at.components.items()}, {k: v[n] for k, v in at.contribution_pct.items()}
        )
        key = _mean_error(camera, req, req.beta_deg, here)
        # the best focal length is often the one in use (the long end of a zoom): its m_beta is then the key's
        best = camera.with_focal_length(f_best)
        return _AtBeta(
            key=key,
            monte_carlo_m_beta_deg=slope_monte_carlo_deg(camera, req, req.beta_deg, ANALYSIS_MC_SAMPLES, 0),
            sweep_m_beta=_frozen(sweep),
            rotated_m_beta_deg=float(np.degrees(rotated)),
            best_focal_length_mm=f_best,
            best_focal_m_beta_deg=key.m_beta_deg if best == camera else _mean_error(best, req, req.beta_deg).m_beta_deg,
        )

    key = _slope_key(camera, zoom, req, "beta_max_deg", "beta_points", "beta_deg")
    return _AT_BETA.get_or_compute(key, compute)


def _rotation_curve(camera: PinholeCamera, zoom, req: s.HorizonAnalysisRequest) -> np.ndarray:
    """m_beta at the plan's slope over :data:`ROTATIONS_DEG`, for the plot of Figure 30 alone. [rad]"""
    key = _slope_key(camera, zoom, req, "beta_deg")
    return _ROTATION_CURVES.get_or_compute(
        key, lambda: _frozen(slope_error_curve(camera, req, req.beta_deg, rotation_deg=ROTATIONS_DEG).total)
    )


def analysis(catalog: CameraCatalog, req: s.HorizonAnalysisRequest, plots: bool = True) -> s.HorizonAnalysisResult:
    """The whole horizon plan. ``plots=False`` leaves the plot lists empty and skips what only the plots draw (the
    curves over the slopes and rotations, the survey's curves over depth): the JSON API without ``include=plots``."""
    camera = resolve_camera(catalog, req.camera, req.focal_length_mm)
    zoom = focal_range_mm(catalog, req.camera)
    k, radius = req.refraction_k, req.earth_radius_m
    sea = _sea_state(req)
    l, f = camera.pixel_size_mm, camera.focal_length_mm
    # The matrix length along the horizon and its field of view, computed once: the key numbers,
    # the plots, the advice and the report all take these (a rotated matrix measures along its chord).
    chord = _chord(camera, req.rotation_deg)
    fov = float(field_of_view(chord, f))
    pixels_along = chord / camera.pixel_pitch_x_mm

    slopes = _slopes(camera, zoom, req)
    at = _at_beta(camera, zoom, req, slopes)
    key, rotation = at.key, slopes.rotation

    # the operating point's sigma model gives h* too: computed once, for the key numbers, the plots and the advice
    point = operating_point.evaluate(camera, req)
    h_star = point.threshold_height_m
    s_c_max = float(sagitta_px(req.height_max_m, fov, pixels_along, k, radius, req.dip_model))
    dominant = max(INPUTS, key=lambda n: getattr(key.contribution_pct, n))

    r_beta_deg = float(np.degrees(slope_resolution(l, chord, f)))
    summary = s.AnalysisSummary(
        fov_h_deg=float(np.degrees(fov)),
        r_beta_deg=r_beta_deg,
        pixel_size_um=l * 1000.0,
        wave_height_m=sea.wave_height_m,
        threshold_height_m=h_star,
        m_beta_deg=key.m_beta_deg,
        monte_carlo_m_beta_deg=at.monte_carlo_m_beta_deg,
        monte_carlo_samples=ANALYSIS_MC_SAMPLES,
        recommended_focal_length_mm=at.best_focal_length_mm,
        focal_length_gain_pct=100.0 * (1.0 - at.best_focal_m_beta_deg / key.m_beta_deg) if key.m_beta_deg > 0 else 0.0,
        recommended_rotation_deg=rotation.rotation_deg,
        rotation_gain_pct=rotation.gain_pct,
        rotation_advice=rotation.text,
        rotated_m_beta_deg=at.rotated_m_beta_deg,
        diagonal_rotation_deg=rotation.diagonal_rotation_deg,
        edge_pair=key.edge_pair,
        sagitta_px_at_max_height=s_c_max,
        dominant_input=dominant,
    )
    survey = survey_service.assess(
        point.roll_sigma_deg,
        point.pitch_sigma_deg,
        req,
        req.survey_order,
        f"operating point: h = {req.height_m:g} m, {sea.description}, {req.rig} rig, "
        f"{'field budget' if req.budget == 'field' else 'the paper’s idealised budget'}",
    )
    need_req = requirement_request(req)
    need = _REQUIREMENTS.get_or_compute(
        (camera, zoom, need_req.model_dump_json()), lambda: operating_point.requirement_for(camera, zoom, need_req)
    )
    zoom_sweep = (slopes.focal_sweep, at.sweep_m_beta) if slopes.is_zoom else None
    drawn = []
    if plots:
        curves = _slope_curves(camera, zoom, req)
        ctx = horizon_plots.PlotInputs(
            camera=camera,
            req=req,
            sea=sea,
            h=np.linspace(req.height_min_m, req.height_max_m, req.height_points),
            beta=np.linspace(0.0, np.radians(req.beta_max_deg), req.beta_points),
            chord=chord,
            fov=fov,
            pixels_along=pixels_along,
            curve=curves.curve,
            family=curves.family,
            focal_family=curves.focal_family,
            focal_sweep=slopes.focal_sweep,
            sweep_m_beta=at.sweep_m_beta,
            is_zoom=slopes.is_zoom,
            psi=np.radians(ROTATIONS_DEG),
            rot_m_beta=_rotation_curve(camera, zoom, req),
            h_star=h_star,
            r_beta_deg=r_beta_deg,
        )
        drawn = horizon_plots.plots(ctx) + survey_service.plots(survey)
    return s.HorizonAnalysisResult(
        camera=camera_summary(catalog, req.camera, camera),
        sea_state=sea,
        summary=summary,
        mean_error=key,
        plots=drawn,
        reference_sensors=[s.ReferenceSensor(**vars(r)) for r in REFERENCE_SENSORS],
        recommendations=horizon_advice.recommendations(camera, req, sea, summary, zoom_sweep),
        discrepancies=horizon_advice.discrepancies(req, camera, key.edge_pair),
        verdict=horizon_advice.verdict(point, survey, need, summary, req, operating_point.what_to_change(camera, req, point)),
        operating_point=point,
        requirement=need,
        survey=survey,
    )


def requirement_request(req: s.HorizonAnalysisRequest) -> s.RequirementRequest:
    """The page's "what do I need for this order?" question, asked with the plan's own camera, sea and survey."""
    shared = set(s.RequirementRequest.model_fields) & set(type(req).model_fields) - {"height_min_m", "height_max_m"}
    return s.RequirementRequest(**{k: getattr(req, k) for k in shared}, order=req.survey_order)
