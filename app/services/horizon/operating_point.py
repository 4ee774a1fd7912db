"""The operating point: roll and pitch sigma of the horizon method at one height and sea state, and the
inverse question, which heights and lenses a survey order allows.

The horizon analysis, the survey impact and ``POST /api/v1/horizon/operating-point`` and
``/requirement`` all take their sigma from :func:`evaluate`, so the page's headline, its survey section
and the API tell one story.
"""

from functools import lru_cache

import numpy as np

from app.catalog import CameraCatalog
from app.errors import InputError
from app.models import field_budget as fb
from app.models import operating_point as op
from app.models import survey as sm
from app.models.camera import PinholeCamera
from app.models.horizon_error import diagonal_rotation
from app.models.sea_state import describe_sea_state, sea_state_wave_height_m
from app.schemas import operating_point as s
from app.schemas.plots import HeatmapData
from app.services.cameras import focal_range_mm, resolve_camera

FACTOR_LABELS = {
    "pixel": "the pixel",
    "waves": "the waves on the horizon",
    "focal_length": "the focal length's error",
    "refraction": "refraction (the dip's k)",
    "height": "the height's error (the dip)",
    "principal_point": "the principal point's calibration",
    "distortion": "residual lens distortion",
    "boresight": "the camera's boresight (mounting)",
    "sync": "time synchronisation",
    "rolling_shutter": "the rolling-shutter readout",
    "motion_blur": "motion during the exposure",
    "dip_anomaly": "the dip anomaly over the sea",
    "wobble": "refraction wobble and haze along the horizon",
    "detection": "the detector's error along the horizon",
}
REQUIREMENT_HEIGHTS = 60
REQUIREMENT_FOCALS = 12


def sea(req) -> tuple[float, str, int | None]:
    """The wave height in force, what it is, and the Douglas state it came from (None: typed in)."""
    if req.wave_height_m is not None:
        return req.wave_height_m, f"wave height {req.wave_height_m:g} m, typed in", None
    state = 4 if req.sea_state is None else req.sea_state
    return sea_state_wave_height_m(state), describe_sea_state(state), state


def lowest_valid_height_m(wave_height_m: float) -> float:
    """The height at or below which the camera sees crests, not the horizon (:data:`op.VALID_HEIGHT_PER_WAVE`). [m]"""
    return op.VALID_HEIGHT_PER_WAVE * wave_height_m


def check_height(req, wave_height_m: float) -> None:
    """Refuse an operating height where the horizon model does not hold (crests hide the horizon)."""
    lowest = lowest_valid_height_m(wave_height_m)
    if req.height_m <= lowest:
        raise InputError(
            ("height_m",),
            f"must be above {lowest:g} m, twice the wave height ({wave_height_m:g} m): lower down the "
            "crests hide the horizon and f·L/d no longer describes its image",
            "height_below_waves",
        )


def field_terms(req) -> fb.FieldTerms | None:
    """The plan's field budget inputs in SI units, or None for the paper's idealised budget."""
    if getattr(req, "budget", "paper") == "paper":
        return None

    def rate(deg_s):
        return None if deg_s is None else float(np.radians(deg_s))

    return fb.FieldTerms(
        principal_point_px=req.principal_point_sigma_px,
        distortion_px=req.distortion_residual_px,
        boresight_roll_rad=float(np.radians(req.boresight_roll_sigma_deg)),
        boresight_pitch_rad=float(np.radians(req.boresight_pitch_sigma_deg)),
        sync_s=req.sync_sigma_ms / 1000.0,
        readout_s=req.readout_ms / 1000.0,
        exposure_s=req.exposure_ms / 1000.0,
        roll_rate_rad_s=rate(req.roll_rate_deg_s),
        pitch_rate_rad_s=rate(req.pitch_rate_deg_s),
        platform=req.platform,
        dip_anomaly_rad=float(np.radians(req.dip_anomaly_arcmin / 60.0)),
        wobble_rad=float(np.radians(req.wobble_arcmin / 60.0)),
        wobble_correlation_rad=float(np.radians(req.wobble_correlation_deg)),
        open_horizon_fraction=req.open_horizon_pct / 100.0,
        detector=req.detector,
        detection_px=req.detection_correlated_px,
    )


def _field_term_list(req, point) -> list[s.FieldTerm]:
    """The field inputs in force, each with what its default rests on (the model constants' docstrings, in short)."""
    if req.budget == "paper":
        return []
    typed = "typed in" if req.roll_rate_deg_s is not None or req.pitch_rate_deg_s is not None else ""
    rates = (
        f"roll {np.degrees(float(point.roll_rate_rad_s.flat[0])):.2g}°/s, "
        f"pitch {np.degrees(float(point.pitch_rate_rad_s.flat[0])):.2g}°/s ("
        f"{typed or ('gimbal-stabilised UAV' if req.platform == 'uav' else 'small USV riding the peak wave of a developed sea')})"
    )
    rows = [
        (
            "principal_point",
            "Principal point σ (c_x, c_y)",
            f"{req.principal_point_sigma_px:g} px",
            "a checkerboard calibration's formal σ, typically 0.3-2 px; judgement, moderate confidence",
        ),
        (
            "distortion",
            "Residual distortion (RMS reprojection)",
            f"{req.distortion_residual_px:g} px",
            "Zhang (2000), IEEE TPAMI 22(11): about 0.3 px on real data; moderate confidence",
        ),
        (
            "boresight",
            "Boresight σ (roll, pitch)",
            f"{req.boresight_roll_sigma_deg:g}°, {req.boresight_pitch_sigma_deg:g}°",
            "patch-test resolution 0.01-0.05° (IHO C-13 Manual on Hydrography, ch. 3); moderate confidence",
        ),
        (
            "sync",
            "Synchronisation and latency σ",
            f"{req.sync_sigma_ms:g} ms",
            "software time-stamping jitter, ms to tens of ms; low confidence",
        ),
        (
            "rolling_shutter",
            "Rolling-shutter readout",
            f"{req.readout_ms:g} ms",
            "Vautherin et al. (2016), ISPRS Annals III-3: 30-75 ms on consumer UAV cameras; moderate confidence",
        ),
        ("motion_blur", "Exposure", f"{req.exposure_ms:g} ms", "daylight over the sea at ISO 100, f/2.8-4; moderate confidence"),
        (
            "sync",
            "Angular rates",
            rates,
            "platform default (app/models/field_budget.py); low confidence" if not typed else "typed in",
        ),
        (
            "dip_anomaly",
            "Dip anomaly σ",
            f"{req.dip_anomaly_arcmin:g}′",
            "Tschudin (2016), Applied Optics 55(12): observed dips at sea depart by arcminutes; low to moderate confidence",
        ),
        (
            "wobble",
            "Refraction wobble and haze σ",
            f"{req.wobble_arcmin:g}′ over {req.wobble_correlation_deg:g}°",
            "Grishin & Maslov (2017), J. Navigation: daytime horizon direction unstable by 5-7′; low confidence",
        ),
        (
            "detection",
            "Detector's correlated edge error",
            f"{req.detection_correlated_px:g} px per end",
            "Agaoglu & Topaloglu (2025), The Visual Computer: median 0.83 px and 0.08° on the Singapore Maritime Dataset; "
            "moderate confidence",
        ),
        ("wobble", "Open horizon", f"{req.open_horizon_pct:g} %", "share of the horizon where open sea meets the sky"),
    ]
    return [s.FieldTerm(name=n, label=label, value=value, source=src) for n, label, value, src in rows]


def sigmas(camera: PinholeCamera, req, wave_height_m, height_m=None, focal_length_mm=None, rotation_rad=None, budget=None):
    """:func:`app.models.operating_point.roll_pitch_sigma` of a plan; height, f and rotation may be arrays.

    ``budget`` overrides the plan's ("paper" gives the idealised sigma)."""
    return op.roll_pitch_sigma(**_sigma_args(camera, req, wave_height_m, height_m, focal_length_mm, rotation_rad, budget))


def sigma_totals(camera: PinholeCamera, req, wave_height_m, height_m=None, focal_length_mm=None, rotation_rad=None):
    """The roll and pitch sigma of :func:`sigmas` alone (:func:`app.models.operating_point.roll_pitch_sigma_totals`). [rad]"""
    return op.roll_pitch_sigma_totals(**_sigma_args(camera, req, wave_height_m, height_m, focal_length_mm, rotation_rad, None))


def _sigma_args(camera: PinholeCamera, req, wave_height_m, height_m, focal_length_mm, rotation_rad, budget) -> dict:
    field = None if budget == "paper" else field_terms(req)
    return dict(
        sensor_width_mm=camera.sensor_width_mm,
        sensor_height_mm=camera.sensor_height_mm,
        image_width_px=camera.image_width_px,
        image_height_px=camera.image_height_px,
        focal_length_mm=camera.focal_length_mm if focal_length_mm is None else focal_length_mm,
        rotation_rad=np.radians(req.rotation_deg) if rotation_rad is None else rotation_rad,
        height_m=req.height_m if height_m is None else height_m,
        wave_height_m=wave_height_m,
        roll_rad=np.radians(req.beta_deg),
        pitch_slope_rad=np.radians(req.pitch_deg),
        rig=req.rig,
        refraction_k=req.refraction_k,
        refraction_k_sigma=req.refraction_k_sigma,
        height_sigma_m=req.height_sigma_m,
        earth_radius_m=req.earth_radius_m,
        convention=req.alpha_convention,
        alpha_correlation=req.alpha_correlation,
        m_f_mm=camera.m_f_mm(req.m_f_mm),
        m_w_mm=req.m_w_mm,
        combination=req.wave_combination,
        dip_model=req.dip_model,
        field=field,
    )


def _attitude(sigma_rad, components: dict, shares: dict, limited_by: str, method: str) -> s.AttitudeSigma:
    comps = {k: float(np.degrees(v)) for k, v in components.items()}
    return s.AttitudeSigma(
        sigma_deg=float(np.degrees(sigma_rad)),
        components_deg=comps,
        contribution_pct={k: float(v) for k, v in shares.items()},
        limited_by=str(limited_by),
        method=method,
    )


@lru_cache(maxsize=512)
def _pixel_limited_roll_deg(w, h, n_p, n_rows, f, rotation_deg, beta_deg, convention, rho, m_f_mm, m_w_mm) -> float:
    """m_beta of the paper's eq. (3) with the pixel alone: it depends on the camera and its errors, not on the height or
    the sea, so a new height or sea state takes it from this cache. [deg]"""
    roll, _ = op.roll_pitch_sigma_totals(
        w,
        h,
        n_p,
        n_rows,
        f,
        np.radians(rotation_deg),
        100.0,
        0.0,
        roll_rad=np.radians(beta_deg),
        convention=convention,
        alpha_correlation=rho,
        m_f_mm=m_f_mm,
        m_w_mm=m_w_mm,
    )
    return float(np.degrees(roll))


def evaluate(camera: PinholeCamera, req) -> s.OperatingPointResult:
    """Roll and pitch sigma of the plan ``req`` (an operating-point request or a whole horizon plan)."""
    wave, description, _ = sea(req)
    check_height(req, wave)
    p = sigmas(camera, req, wave)
    pixel_limited = _pixel_limited_roll_deg(
        camera.sensor_width_mm,
        camera.sensor_height_mm,
        camera.image_width_px,
        camera.image_height_px,
        camera.focal_length_mm,
        req.rotation_deg,
        req.beta_deg,
        req.alpha_convention,
        req.alpha_correlation,
        camera.m_f_mm(req.m_f_mm),
        req.m_w_mm,
    )
    l = camera.pixel_size_mm
    h_star = float(p.threshold_height_m)
    detector = "two_point" if req.budget == "paper" else req.detector
    reading = "a line fitted along the horizon" if detector == "line_fit" else "the two edge points, eq. (3)"
    pitch_method = (
        f"the side camera's horizon slope, from {reading}"
        if req.rig == "dual"
        else f"the horizon's vertical position in the image, pitch = atan(y / f) − dip, from {reading}"
    )
    combination = (
        "in quadrature (independent errors)"
        if req.wave_combination == "quadrature"
        else "as the larger of the two (the paper’s max(r_β, c_β))"
    )
    dip_model = (
        "effective Earth radius R/(1−k), the model of eq. (6)"
        if req.dip_model == "effective_radius"
        else "the paper’s eqs. (11)-(14)"
    )
    notes = [
        f"Edge-location error: the pixel and the image of the wave height at the horizon distance (f·L_wave/d), "
        f"combined {combination}; "
        "L_wave is the Douglas-scale wave height the paper's c_β uses. At the threshold height h* the two are equal.",
        f"Dip and sagitta: {dip_model}; "
        f"k = {req.refraction_k:g} ± {req.refraction_k_sigma:g}, height ± {req.height_sigma_m:g} m.",
        (
            "Field budget: eq. (3) and the dip, plus calibration, mounting, timing, atmosphere and the detector, "
            "combined by Gauss propagation; "
            f"the paper's idealised model alone gives roll σ {np.degrees(float(p.ideal_roll_sigma_rad)):.3g}°, "
            f"pitch σ {np.degrees(float(p.ideal_pitch_sigma_rad)):.3g}°."
            if req.budget == "field"
            else "The paper's idealised budget (budget 'paper'): two edge points, eq. (3), the waves and the dip; "
            "no calibration, mounting, timing or atmospheric terms. "
            "Published field trials lie well above it (see /validation, Field trials)."
        ),
    ]
    return s.OperatingPointResult(
        camera_name=camera.name,
        focal_length_mm=camera.focal_length_mm,
        rotation_deg=req.rotation_deg,
        height_m=req.height_m,
        wave_height_m=wave,
        sea_description=description,
        rig=req.rig,
        budget=req.budget,
        detector=detector,
        roll_sigma_deg=float(np.degrees(p.roll_sigma_rad)),
        pitch_sigma_deg=float(np.degrees(p.pitch_sigma_rad)),
        ideal_roll_sigma_deg=float(np.degrees(p.ideal_roll_sigma_rad)),
        ideal_pitch_sigma_deg=float(np.degrees(p.ideal_pitch_sigma_rad)),
        roll_rate_deg_s=float(np.degrees(p.roll_rate_rad_s)),
        pitch_rate_deg_s=float(np.degrees(p.pitch_rate_rad_s)),
        factor_labels={k: FACTOR_LABELS[k] for k in {**p.roll_components, **p.pitch_components}},
        field_terms=_field_term_list(req, p),
        roll=_attitude(
            p.roll_sigma_rad,
            p.roll_components,
            p.roll_contribution_pct,
            p.roll_limited_by,
            f"the horizon slope, from {reading}, with the edge errors above",
        ),
        pitch=_attitude(p.pitch_sigma_rad, p.pitch_components, p.pitch_contribution_pct, p.pitch_limited_by, pitch_method),
        horizon_distance_m=float(p.horizon_distance_m),
        dip_deg=float(np.degrees(p.dip_rad)),
        threshold_height_m=h_star,
        regime="waves" if req.height_m < h_star else "pixel",
        edge_error=s.EdgeError(
            total_px=float(p.edge_error_mm / l), pixel_px=float(p.edge_pixel_mm / l), waves_px=float(p.edge_waves_mm / l)
        ),
        pixel_limited_m_beta_deg=pixel_limited,
        wave_combination=req.wave_combination,
        notes=notes,
    )


CHEAPEST_CHANGE = {
    "boresight": (
        "calibrate the camera's boresight to 0.01° (a patch test, or against a reference INS)",
        {"boresight_roll_sigma_deg": 0.01, "boresight_pitch_sigma_deg": 0.01},
    ),
    "principal_point": ("calibrate the principal point to 0.3 px", {"principal_point_sigma_px": 0.3}),
    "distortion": ("recalibrate the lens to an RMS reprojection error of 0.1 px", {"distortion_residual_px": 0.1}),
    "sync": ("synchronise the camera to 1 ms (a hardware trigger or a PPS-disciplined clock)", {"sync_sigma_ms": 1.0}),
    "rolling_shutter": ("use a global-shutter camera, or correct each row's time for the readout", {"readout_ms": 0.0}),
    "motion_blur": ("shorten the exposure to 0.25 ms", {"exposure_ms": 0.25}),
    "dip_anomaly": ("read pitch from a second, side-looking camera (dual rig): a slope is free of the dip", {"rig": "dual"}),
    "refraction": ("read pitch from a second, side-looking camera (dual rig): a slope is free of the dip", {"rig": "dual"}),
    "height": ("measure the height above the water to 0.1 m (RTK with a tide model)", {"height_sigma_m": 0.1}),
    "wobble": ("average the horizon over 10 frames (if the shimmer changes from frame to frame, it falls by √10)", None),
    "waves": ("fly higher: above h* the waves no longer dominate the edge error", None),
    "detection": (
        "a detector with sub-pixel edges along the sea-sky boundary, or more pixels across the view of the horizon",
        None,
    ),
    "pixel": ("a longer focal length or a finer sensor", None),
    "focal_length": ("calibrate the focal length more precisely (m_f)", None),
}
"""For the largest term of roll or pitch, the cheapest change and the plan fields it sets (None: no what-if)."""


SCALED_BY = {
    "boresight": {"roll": "boresight_roll_sigma_deg", "pitch": "boresight_pitch_sigma_deg"},
    "principal_point": "principal_point_sigma_px",
    "distortion": "distortion_residual_px",
    "sync": "sync_sigma_ms",
    "rolling_shutter": "readout_ms",
    "motion_blur": "exposure_ms",
    "height": "height_sigma_m",
    "wobble": "wobble_arcmin",
}
"""Terms proportional to one plan input (their partial does not depend on it): a change of that input scales the
term alone, so the sigma after it follows from the components, without a new run."""


def _after(camera: PinholeCamera, req, wave: float, axis: str, att: s.AttitudeSigma, update: dict) -> float:
    """The axis' sigma after the change ``update`` of the plan. [deg]"""
    field = SCALED_BY.get(att.limited_by)
    name = field.get(axis) if isinstance(field, dict) else field
    if name is not None and set(update) <= set(SCALED_BY_FIELDS) and getattr(req, name) > 0:
        term = att.components_deg[att.limited_by]
        scaled = term * update[name] / getattr(req, name)
        return float(np.sqrt(max(att.sigma_deg**2 - term**2, 0.0) + scaled**2))
    roll, pitch = sigma_totals(camera, req.model_copy(update=update), wave)
    return float(np.degrees(roll if axis == "roll" else pitch))


SCALED_BY_FIELDS = {n for v in SCALED_BY.values() for n in (v.values() if isinstance(v, dict) else (v,))}


def what_to_change(camera: PinholeCamera, req, point: s.OperatingPointResult) -> list[str]:
    """The cheapest change for the largest term of roll and of pitch, with the sigma it gives."""
    wave, _, _ = sea(req)
    out: list[str] = []
    for axis, att in (("roll", point.roll), ("pitch", point.pitch)):
        words, update = CHEAPEST_CHANGE[att.limited_by]
        share = att.contribution_pct.get(att.limited_by, 0.0)
        if update is None and att.limited_by == "wobble":
            update = {"wobble_arcmin": req.wobble_arcmin / np.sqrt(10.0)}
        text = f"{axis.capitalize()} is {share:.0f} % {FACTOR_LABELS[att.limited_by]}: {words}"
        if update:
            text += f", {axis} σ {att.sigma_deg:.3g}° → {_after(camera, req, wave, axis, att, update):.3g}°"
        if text not in out:
            out.append(text + ".")
    return out


def operating_point(catalog: CameraCatalog, req) -> s.OperatingPointResult:
    return evaluate(resolve_camera(catalog, req.camera, req.focal_length_mm), req)


def attitude_share(order: sm.SurveyOrder, req, roll_sigma_rad, pitch_sigma_rad):
    """Largest share of the order's TVU and THU limits taken by attitude, for arrays of sigmas. [-]"""
    att = sm.attitude_uncertainty(
        req.depth_m, np.radians(req.beam_angle_deg), np.radians(req.pitch_deg), roll_sigma_rad, pitch_sigma_rad
    )
    return np.maximum(
        att.tvu_95_m / sm.tvu_limit(order, req.depth_m), att.thu_95(req.thu_method) / sm.thu_limit(order, req.depth_m)
    )


def allowed_sigma_deg(order: sm.SurveyOrder, req) -> float | None:
    """The equal roll and pitch sigma at which attitude takes exactly the budget share (attitude is linear in it)."""
    one = float(attitude_share(order, req, np.radians(1.0), np.radians(1.0)))
    return req.budget_share / one if one > 0 else None


def _candidates(
    focals: np.ndarray, rotations: list[float], heights: np.ndarray, ok: np.ndarray, roll: np.ndarray, pitch: np.ndarray
) -> list[s.Candidate]:
    """Per rotation and focal length (the first two axes of ``ok``, ``roll`` and ``pitch``), the lowest and highest
    height of ``heights`` that fits, with roll and pitch sigma at the lowest; Nones where none fits."""
    fits = ok.any(axis=-1)
    first = np.argmax(ok, axis=-1)
    last = ok.shape[-1] - 1 - np.argmax(ok[..., ::-1], axis=-1)
    low, high = heights[first].tolist(), heights[last].tolist()
    roll_deg = np.degrees(np.take_along_axis(roll, first[..., None], axis=-1)[..., 0]).tolist()
    pitch_deg = np.degrees(np.take_along_axis(pitch, first[..., None], axis=-1)[..., 0]).tolist()
    return [
        s.Candidate(
            focal_length_mm=f,
            rotation_deg=psi_deg,
            min_height_m=low[r][i] if fits[r, i] else None,
            max_height_m=high[r][i] if fits[r, i] else None,
            roll_sigma_deg=roll_deg[r][i] if fits[r, i] else None,
            pitch_sigma_deg=pitch_deg[r][i] if fits[r, i] else None,
        )
        for r, psi_deg in enumerate(rotations)
        for i, f in enumerate(focals.tolist())
    ]


def requirement(catalog: CameraCatalog, req) -> s.RequirementResult:
    """Heights, focal lengths and rotations at which roll and pitch sigma fit the order's budget share."""
    return requirement_for(resolve_camera(catalog, req.camera, req.focal_length_mm), focal_range_mm(catalog, req.camera), req)


def requirement_for(camera: PinholeCamera, zoom: tuple[float, float] | None, req) -> s.RequirementResult:
    """:func:`requirement` of a camera already resolved, with its zoom range (None: a fixed lens)."""
    if req.height_max_m <= req.height_min_m:
        raise InputError(("height_max_m",), "the highest height searched must be above the lowest", "height_range")
    order = sm.ORDERS_BY_KEY[req.order]
    wave, _, _ = sea(req)
    focals = np.linspace(zoom[0], zoom[1], REQUIREMENT_FOCALS) if zoom else np.array([camera.focal_length_mm])
    lowest = lowest_valid_height_m(wave)
    if req.height_max_m <= lowest:
        raise InputError(
            ("height_max_m",),
            f"must be above {lowest:g} m, twice the wave height: lower down the crests hide the horizon",
            "height_below_waves",
        )
    heights = np.geomspace(max(req.height_min_m, lowest * 1.0001), req.height_max_m, REQUIREMENT_HEIGHTS)
    w, hs = camera.sensor_width_mm, camera.sensor_height_mm
    rotations = sorted({0.0, float(np.degrees(diagonal_rotation(w, hs)))})
    # one broadcast call over rotation x focal length x height (element for element the same numbers as a call per rotation)
    roll, pitch = sigma_totals(
        camera,
        req,
        wave,
        height_m=heights[None, None, :],
        focal_length_mm=focals[None, :, None],
        rotation_rad=np.radians(np.array(rotations))[:, None, None],
    )
    roll = np.broadcast_to(roll, (len(rotations), len(focals), len(heights)))
    pitch = np.broadcast_to(pitch, roll.shape)
    shares = attitude_share(order, req, roll, pitch)
    ok = shares <= req.budget_share
    share_maps = dict(zip(rotations, shares))
    candidates = _candidates(focals, rotations, heights, ok, roll, pitch)
    workable = [c for c in candidates if c.min_height_m is not None]
    best = min(workable, key=lambda c: (c.min_height_m, -c.focal_length_mm, c.rotation_deg)) if workable else None
    allowed = allowed_sigma_deg(order, req)
    share_pct = f"{100 * req.budget_share:.3g} %"
    if best is None:
        statement = (
            f"No height between {req.height_min_m:g} and {req.height_max_m:g} m, focal length or rotation of this camera keeps "
            f"attitude within {share_pct} of {order.name} at {req.depth_m:g} m and {req.beam_angle_deg:g}° "
            f"(that needs roll and pitch σ ≤ {allowed:.3g}°)."
        )
    else:
        upper = "" if best.max_height_m >= heights[-1] else f" up to {best.max_height_m:.3g} m"
        statement = (
            f"{order.name} at {req.depth_m:g} m and {req.beam_angle_deg:g}° (attitude ≤ {share_pct}, σ ≤ {allowed:.3g}°): "
            f"fly from {best.min_height_m:.3g} m{upper} with f = {best.focal_length_mm:.3g} mm"
            f"{f', rotated {best.rotation_deg:.1f}° about the optical axis' if best.rotation_deg else ''}."
        )
    psi_map = best.rotation_deg if best else rotations[-1]
    heat = (
        HeatmapData(
            id="requirement_map",
            title=f"Share of the {order.name} budget taken by attitude (ψ = {psi_map:.1f}°)",
            x_title="Camera height h [m]",
            y_title="Focal length f [mm]",
            z_title="Share of the budget [%]",
            x=[float(v) for v in heights],
            y=[float(v) for v in focals],
            z=(100.0 * share_maps[psi_map]).round(3).tolist(),
            note=f"Heights spaced geometrically; the budget share {share_pct} is the limit.",
        )
        if len(focals) > 1
        else None
    )
    return s.RequirementResult(
        order=req.order,
        order_name=order.name,
        feasible=best is not None,
        statement=statement,
        allowed_sigma_deg=allowed,
        candidates=candidates,
        best=best,
        map=heat,
    )
