"""With field errors on: each detector's measured sigma beside the planner's field budget for the
same plan, with the rendered terms alone, and a sentence saying whether they agree and, where not, why."""

import math

import numpy as np

from app.models.camera import PinholeCamera
from app.schemas import lab as s
from app.services.horizon import operating_point
from app.services.lab.core import LabPlan, MonteCarloResult, added_sigma, std_standard_error
from app.services.lab.plan import field_on, operating_request, plan_pitch_rad

AGREE_SE = 2.0
"""A measured sigma agrees with the planner's within this many of the Monte Carlo's standard errors. [-]"""
RENDERED_TERMS = ("principal_point", "distortion", "rolling_shutter", "wobble")
"""The field budget's terms the renderer draws (:class:`app.models.horizon_render.FieldErrors`)."""
TERM_LIMITS = {
    "wobble": "the budget's wobble is the small-angle line of app/models/field_budget.py: it leaves out the 1/cos(azimuth) by "
    "which an elevation moves the image towards the frame's sides (about 1.17x for two points in a 63° view)",
    "distortion": "the budget takes the residual as a field correlated over half the chord; a field of another correlation "
    "length tilts and moves the line by other shares",
    "principal_point": "the budget takes the horizon's bow as a parabola of the planner's sagitta",
    "rolling_shutter": "the budget adds the in-plane and the skew terms in quadrature at the plan's roll",
}
"""Where each rendered term's budget formula is an approximation, for a verdict that disagrees."""


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _field_verdict(
    label: str,
    axis: str,
    measured: float,
    se: float,
    planner: float,
    added: float,
    added_se: float,
    terms: dict[str, float],
    baseline: float,
    rest: float,
) -> tuple[str, bool, bool]:
    """One sentence: whether the measured sigma agrees with the planner's field sigma, else by how much and why not."""
    g = lambda v: f"{v:.2g}°" if math.isfinite(v) else "—"  # noqa: E731
    agrees = math.isfinite(measured) and abs(measured - planner) <= AGREE_SE * se
    terms_total = math.hypot(*terms.values()) if terms else 0.0
    terms_agree = math.isfinite(added) and abs(added - terms_total) <= AGREE_SE * added_se
    names = ", ".join(operating_point.FACTOR_LABELS[t] for t in terms) or "none"
    head = f"{label}, {axis}: σ {g(measured)} ± {g(se)} with the field errors"
    if agrees:
        text = (
            f"{head} agrees with the planner's field σ {g(planner)} "
            f"within the Monte Carlo's uncertainty (ratio {measured / planner:.2f})"
        )
    elif math.isfinite(measured):
        text = (
            f"{head} is {measured / planner:.3g} times the planner's field σ {g(planner)}, {abs(measured - planner) / se:.1f} "
            "standard errors apart"
        )
    else:
        return f"{label}, {axis}: no σ (too few images with the horizon found).", False, False
    text += f". The field errors alone add {g(added)} ± {g(added_se)} where the planner's terms ({names}) give {g(terms_total)}"
    if terms_agree:
        text += ", in agreement"
    else:
        limits = "; ".join(TERM_LIMITS[t] for t in terms)
        text += f": {added / terms_total:.3g}× ({limits})" if terms_total > 0 else ""
    if not agrees:
        why = (
            "the planner puts a whole pixel on each edge point, "
            "which the renderer's sub-pixel edges on clean synthetic images beat "
            "(a property of the renderer, not of real images)"
            if baseline < rest
            else "the rendered noise, blur, haze or waves move the edge by more than the planner's pixel and waves"
        )
        text += (
            f"; the rest of the σ, {g(baseline)} on the same images without the field errors, is {g(rest)} in the planner: {why}"
        )
    return text + ".", agrees, terms_agree


def checks(rendered: PinholeCamera, req: s.LabRequest, plan: LabPlan, main: MonteCarloResult) -> list[s.FieldCheck]:
    """With field errors on: each detector's roll and pitch beside the field budget of the same plan, its rendered terms alone."""
    if not field_on(req):
        return []
    pitch_deg = math.degrees(plan_pitch_rad(plan))
    planner = {
        d: operating_point.sigmas(
            rendered, operating_request(req, plan.wave_height_m, plan.height_m, d, pitch_deg), plan.wave_height_m
        )
        for d in ("line_fit", "two_point")
    }
    rows = []
    for name, st in main.methods.items():
        detector = "two_point" if name == "two_point" else "line_fit"
        p = planner[detector]
        for axis, total, comps, errors, paired, base in (
            ("roll", p.roll_sigma_rad, p.roll_components, st.errors_rad, st.paired_errors_rad, st.base_errors_rad),
            (
                "pitch",
                p.pitch_sigma_rad,
                p.pitch_components,
                st.pitch_errors_rad,
                st.paired_pitch_errors_rad,
                st.base_pitch_errors_rad,
            ),
        ):
            terms = {t: math.degrees(float(comps[t])) for t in RENDERED_TERMS if float(comps[t]) > 0.0}
            planner_deg = math.degrees(float(total))
            rest = math.sqrt(max(planner_deg**2 - sum(v * v for v in terms.values()), 0.0))
            measured = math.degrees(float(np.std(errors, ddof=1))) if errors.size > 1 else math.nan
            se = math.degrees(std_standard_error(errors))
            added, added_se = (math.degrees(v) for v in added_sigma(paired, base))
            baseline = math.degrees(float(np.std(base, ddof=1))) if base.size > 1 else math.nan
            verdict, agrees, terms_agree = _field_verdict(
                s.METHOD_LABELS[name], axis, measured, se, planner_deg, added, added_se, terms, baseline, rest
            )
            rows.append(
                s.FieldCheck(
                    method=name,
                    label=s.METHOD_LABELS[name],
                    axis=axis,
                    detector=detector,
                    measured_deg=_finite(measured),
                    measured_se_deg=_finite(se),
                    planner_deg=planner_deg,
                    ratio=measured / planner_deg if math.isfinite(measured) and planner_deg > 0 else None,
                    agrees=agrees,
                    added_deg=_finite(added),
                    added_se_deg=_finite(added_se),
                    planner_terms_deg=math.hypot(*terms.values()) if terms else 0.0,
                    terms_deg=terms,
                    terms_agree=terms_agree,
                    baseline_deg=_finite(baseline),
                    planner_rest_deg=rest,
                    verdict=verdict,
                )
            )
    return rows
