"""Words drawn from the horizon numbers: recommendations and the paper's known discrepancies."""

from functools import lru_cache

import numpy as np

from app.models.attitude_sensors import REFERENCE_SENSORS
from app.models.camera import PinholeCamera
from app.models.horizon import sagitta_px
from app.models.horizon_rotation import rotated_slope_mean_error
from app.schemas import horizon as s
from app.schemas.operating_point import OperatingPointResult, RequirementResult
from app.schemas.plots import Discrepancy, Recommendation
from app.schemas.survey import OrderImpact, SurveyImpactResult
from app.services.horizon.operating_point import FACTOR_LABELS
from app.services.horizon.plots import INPUT_LABELS


def recommendations(
    cam: PinholeCamera,
    req: s.HorizonAnalysisRequest,
    sea: s.SeaStateOut,
    summary: s.AnalysisSummary,
    zoom_sweep: tuple[np.ndarray, np.ndarray] | None,
) -> list[Recommendation]:
    """The plan's advice. ``zoom_sweep``: the focal lengths over the zoom range [mm] and m_beta at the plan's slope
    over them [rad]; None for a fixed lens."""
    out: list[Recommendation] = []
    if zoom_sweep is not None:
        focal_sweep, sweep_m_beta = zoom_sweep
        lo, hi = float(focal_sweep[0]), float(focal_sweep[-1])
        m_hi = float(np.degrees(sweep_m_beta[-1]))
        best = summary.recommended_focal_length_mm
        if summary.focal_length_gain_pct < 0.05:
            text = f"Smallest m_β at β = {req.beta_deg:g}° over the zoom range: the {cam.focal_length_mm:g} mm in use. "
        else:
            text = (
                f"Smallest m_β at β = {req.beta_deg:g}° over the zoom range: f = {best:.3g} mm "
                f"({summary.focal_length_gain_pct:.1f}% below the {cam.focal_length_mm:g} mm in use). "
            )
        if abs(best - hi) > 1e-9:
            text += (
                f"The paper's advice, the longest focal length ({hi:g} mm), gives m_β = {m_hi:.4f}° here: with these "
                "input errors and this α convention a longer lens does not lower m_β, though it still gives the finest "
                "L and r_β (conclusion 2). "
            )
        text += (
            f"A longer lens narrows FOV_H (over {lo:g}-{hi:g} mm, see the trade-off plot): "
            "keep the horizon in view through the roll."
        )
        out.append(Recommendation(topic="Focal length", text=text))
    else:
        out.append(
            Recommendation(
                topic="Focal length",
                text=f"Fixed lens at {cam.focal_length_mm:g} mm. A longer lens lowers L and m_β (paper, conclusion 2) "
                "at the cost of field of view; the plots show other focal lengths on this body for comparison.",
            )
        )
    out.append(
        Recommendation(
            topic="Rotation",
            text=(
                f"{summary.rotation_advice} At that rotation eq. (3) gives "
                f"m_β = {summary.rotated_m_beta_deg:.4f}° at β = {req.beta_deg:g}°."
            ),
        )
    )
    if sea.wave_height_m > 0:
        above = req.height_max_m > summary.threshold_height_m
        out.append(
            Recommendation(
                topic="Sea state",
                text=f"With waves of {sea.wave_height_m:g} m the waves, not the pixel, limit the resolution below "
                f"h* = {summary.threshold_height_m:.1f} m (c_β > r_β)."
                + (
                    f" Above it the resolution is r_β = {summary.r_beta_deg:.4f}°."
                    if above
                    else " The whole planned height range lies below it: a finer camera will not help there."
                ),
            )
        )
    dominant = summary.dominant_input
    advice = {
        "focal_length": "calibrate the focal length (m_f) more precisely",
        "matrix_width": "the matrix width error dominates, which is unusual: check m_w",
        "alpha1": "locate the horizon on the edges to sub-pixel accuracy (m_α)",
        "alpha2": "locate the horizon on the edges to sub-pixel accuracy (m_α)",
    }[dominant]
    out.append(
        Recommendation(
            topic="Error budget",
            text=f"At β = {req.beta_deg:g}° the largest share of m_β comes from {INPUT_LABELS[dominant]}: {advice}.",
        )
    )
    better = [r.name for r in REFERENCE_SENSORS if summary.m_beta_deg < r.roll_pitch_rms_deg]
    worse = [r.name for r in REFERENCE_SENSORS if summary.m_beta_deg >= r.roll_pitch_rms_deg]
    out.append(
        Recommendation(
            topic="Against inertial sensors",
            text=f"m_β = {summary.m_beta_deg:.4f}° is better than {', '.join(better) or 'none'} and not better than "
            f"{', '.join(worse) or 'none'} of the reference INSs (roll & pitch RMS).",
        )
    )
    if summary.sagitta_px_at_max_height >= 1.0:
        out.append(
            Recommendation(
                topic="Horizon curvature",
                text=f"At {req.height_max_m:g} m the horizon bows by {summary.sagitta_px_at_max_height:.1f} px across the image "
                "(eq. (12)): measure the slope from the edge points only, or fit the circle, not a straight line.",
            )
        )
    return out


@lru_cache(maxsize=8)
def _fig6(fov_deg: float, model: str) -> float:
    """Figure 6's case, h = 200 m and p_H = 4000 at the paper's k and R: the sagitta in pixels (the same four numbers in
    every plan's discrepancies, so computed once). [px]"""
    return float(sagitta_px(200.0, np.radians(fov_deg), 4000, model=model))


@lru_cache(maxsize=64)
def _eq14_m_beta(camera: PinholeCamera, beta_deg: float, rotation_deg: float, convention: str, rho: float, m_f_mm: float):
    """m_beta of eq. (3) with one pixel at the edge point's own distance and at the printed one: they depend on the
    camera and the slope alone, so a new height, sea or survey takes them from this cache. [rad]"""
    args = (
        np.radians(beta_deg),
        camera.sensor_width_mm,
        camera.sensor_height_mm,
        camera.image_width_px,
        camera.image_height_px,
        camera.focal_length_mm,
        np.radians(rotation_deg),
    )
    kw = dict(convention=convention, alpha_correlation=rho, m_f_mm=m_f_mm)
    consistent = float(rotated_slope_mean_error(*args, distance="geometric", **kw).total)
    printed = float(rotated_slope_mean_error(*args, distance="paper", **kw).total)
    return consistent, printed


def _eq14_note(req: s.HorizonAnalysisRequest, camera: PinholeCamera) -> str:
    consistent, printed = _eq14_m_beta(
        camera, req.beta_deg, req.rotation_deg, req.alpha_convention, req.alpha_correlation, camera.m_f_mm(req.m_f_mm)
    )
    used = "the edge point's own distance" if req.alpha_convention == "geometric" else "the printed distance (paper convention)"
    return (
        "Eq. (14) takes one pixel at √(w²+f²) from the projection centre, but eq. (1)'s edge point lies e = √(f²+w²/4) "
        "from it, and one pixel there, at an edge angle α off the mid-line, subtends l·cos²α/e. "
        f"The planner uses {used}. For this plan the consistent distance gives m_β = {np.degrees(consistent):.4f}°, "
        f"the printed one {np.degrees(printed):.4f}° ({100 * (consistent / printed - 1):+.0f} %)."
    )


def discrepancies(req: s.HorizonAnalysisRequest, camera: PinholeCamera, edge_pair: str = "left_right") -> list[Discrepancy]:
    out = [
        Discrepancy(
            topic="Eq. (1)",
            text="The printed eq. (1) puts (tan α1 + tan α2) under the square root; "
            "the planner uses the geometric reading β = atan(√(w²+4f²)(tan α1 + tan α2)/(2w)), whose "
            "derivatives are the printed eq. (3).",
        ),
        Discrepancy(
            topic="Eqs. (12)-(14), dip and sagitta",
            text="The printed eq. (12) multiplies only the first term by "
            "p_H (the planner multiplies the whole numerator). More: eqs. (11)-(14) place the refracted horizon distance "
            "of eq. (6) on the true Earth radius, which over-states the dip and the sagitta by about 1/√(1−k) "
            f"({100 * (1 / np.sqrt(1 - req.refraction_k) - 1):.0f} % at k = {req.refraction_k:g}). By default the planner "
            "projects the tangent cone of the Earth of radius R/(1−k), the model eq. (6) rests on (dip_model "
            "'effective_radius'; 'paper' keeps eqs. (11)-(14)). Figure 6's prose numbers (h = 200 m, p_H = 4000) "
            f"are one slip, eq. (12) with sin(FOV_H/2) missing from its denominator: 'eight pixels at 120°' is "
            f"{_fig6(120, 'paper') * np.sin(np.radians(60)):.2f} px that way and 'one pixel at 30°' "
            f"{_fig6(30, 'paper') * np.sin(np.radians(15)):.2f} px; the tangent cone, the consistent geometry, gives "
            f"{_fig6(120, 'effective_radius'):.2f} and {_fig6(30, 'effective_radius'):.2f} px, the paper's formula "
            f"{_fig6(120, 'paper'):.2f} and {_fig6(30, 'paper'):.2f} px, so neither print is evidence for either model.",
        ),
        Discrepancy(topic="Eq. (14), edge-angle error", text=_eq14_note(req, camera)),
    ]
    if req.alpha_convention == "paper":
        out.append(
            Discrepancy(
                topic="α convention",
                text="'paper': eq. (3) evaluated at α1 = α2 = β, the only choice "
                "that reproduces the paper's m_β, though a horizon of slope β through the image centre "
                "meets the edges at tan α = w tan β / √(w²+4f²).",
            )
        )
    else:
        out.append(
            Discrepancy(
                topic="α convention",
                text="'geometric' (default): eq. (3) evaluated at the edge angles "
                "of a horizon through the image centre. The paper's published m_β are reproduced only "
                "with α1 = α2 = β (choose 'paper').",
            )
        )
    out.append(
        Discrepancy(
            topic="Fig. 16",
            text="The quoted extremes (Sony ≤ 0.012°, FC220 0.021°) are about √2 larger "
            "than eq. (3) with eqs. (13)-(14); they match only with the α1 and α2 errors fully correlated "
            "(α correlation = 1).",
        )
    )
    out.append(
        Discrepancy(
            topic="Conclusion 4 (longest focal length)",
            text="Eq. (3) with the default errors of "
            "eqs. (13)-(14) lowers m_β with f only when evaluated at α1 = α2 = β and for slopes above "
            "about 10° (FC350, 4→14 mm at β = 15°: −22%, the paper's 'about 25%'); at β = 0-5°, and at "
            "every β with geometric edge angles, m_β grows with f. The planner reports the focal length "
            "that its numbers favour.",
        )
    )
    if edge_pair == "top_bottom":
        out.append(
            Discrepancy(
                topic="Slope past the matrix corner",
                text=f"At β = {req.beta_deg:g}° (rotation "
                f"{req.rotation_deg:g}°) the horizon through the image centre crosses the top and bottom "
                "edges, not the left and right ones eq. (1) assumes; the planner applies the same "
                "construction along the other side of the matrix.",
            )
        )
    if "ILCE-7RM2" in camera.name:
        out.append(
            Discrepancy(
                topic="Sony ILCE-7RM2 width",
                text="Table 2's r_β = 0.0081° fits a matrix width of 35.9 mm "
                "(Sony's specification, used here) but its FOV_H = 53.91° fits 35.6 mm (the planner "
                "gives 54.3°). The paper is not self-consistent.",
            )
        )
    return out


CLOSE_TO_LIMIT = 0.9
"""A verdict within budget but above this share of the allowed budget is shown as close to the limit (amber)."""


def survey_margin(survey: SurveyImpactResult) -> tuple[float, float, str]:
    """The chosen order's share used (the larger of TVU and THU), the share allowed [%], and 'pass', 'close' or 'fail'."""
    return order_margin(survey.selected, survey.budget_share)


def order_margin(chosen: OrderImpact, budget_share: float) -> tuple[float, float, str]:
    """:func:`survey_margin` of one order's verdict and the budget share [-]."""
    used = max(chosen.tvu_share_pct, chosen.thu_share_pct)
    allowed_pct = 100.0 * budget_share
    return used, allowed_pct, "fail" if not chosen.passes else ("close" if used > CLOSE_TO_LIMIT * allowed_pct else "pass")


def verdict(
    point: OperatingPointResult,
    survey: SurveyImpactResult,
    need: RequirementResult,
    summary: s.AnalysisSummary,
    req: s.HorizonAnalysisRequest,
    largest_changes: list[str],
) -> s.Verdict:
    """The page's first screen: sigma at the operating point, the orders it allows, what limits it and what to change."""
    share = f"{100 * survey.budget_share:.3g} %"
    allowed = [o.name for o in survey.orders if o.passes]
    budget = "field budget" if point.budget == "field" else "the paper's idealised budget"
    headline = (
        f"{point.camera_name} at f = {point.focal_length_mm:.3g} mm, {point.height_m:g} m above the sea, "
        f"{point.sea_description}: roll σ = {point.roll_sigma_deg:.3g}°, pitch σ = {point.pitch_sigma_deg:.3g}° (1σ, {budget})."
    )
    if point.budget == "field":
        headline += (
            f" The paper's idealised model gives roll σ {point.ideal_roll_sigma_deg:.2g}°, "
            f"pitch σ {point.ideal_pitch_sigma_deg:.2g}°."
        )
    limits = f"Roll is limited by {FACTOR_LABELS[point.roll.limited_by]}, pitch by {FACTOR_LABELS[point.pitch.limited_by]}. " + (
        f"Below h* = {point.threshold_height_m:.3g} m the waves' image ({point.edge_error.waves_px:.2g} px) outweighs the pixel."
        if point.regime == "waves"
        else f"Above h* = {point.threshold_height_m:.3g} m the pixel, not the waves, sets the edge error."
    )
    changes: list[str] = list(largest_changes)
    if point.regime == "waves" and "waves" not in (point.roll.limited_by, point.pitch.limited_by):
        changes.append(f"Fly higher: above {point.threshold_height_m:.3g} m the waves no longer dominate the edge error.")
    if summary.recommended_focal_length_mm > point.focal_length_mm * 1.001 and summary.focal_length_gain_pct > 1:
        changes.append(
            f"Lens: f = {summary.recommended_focal_length_mm:.3g} mm lowers the pixel-limited m_β by "
            f"{summary.focal_length_gain_pct:.0f} %."
        )
    if summary.rotation_gain_pct > 1 and abs(req.rotation_deg - summary.recommended_rotation_deg) > 0.5:
        changes.append(
            f"Rotation: turn the camera {summary.recommended_rotation_deg:.1f}° about its optical axis "
            f"({summary.rotation_gain_pct:.0f} % lower m_β over the expected slopes)."
        )
    if req.rig == "single" and point.pitch.limited_by == "height":
        changes.append("Rig: a side-looking second camera reads pitch from a slope, free of the dip and its refraction.")
    if not survey.selected.passes:
        changes.append(need.statement)
    used, allowed_pct, margin = survey_margin(survey)
    return s.Verdict(
        used_pct=used,
        allowed_pct=allowed_pct,
        margin=margin,
        margin_text=f"uses {used:.3g} % of the {allowed_pct:.3g} % allowed",
        headline=headline,
        orders_allowed=allowed,
        selected_order=survey.selected.name,
        selected_passes=survey.selected.passes,
        limits=limits
        + f" Attitude may take {share} of each S-44 budget at D = {survey.depth_m:g} m, θ = {survey.beam_angle_deg:g}°.",
        changes=changes,
    )
