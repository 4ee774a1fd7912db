"""The survey-impact analysis: what a roll and pitch sigma does to soundings, order by order of IHO S-44.

:func:`assess` fills the result from two sigmas (the horizon analysis calls it with its own);
:func:`plots` draws it. :mod:`app.services.survey.impact` answers ``POST /api/v1/survey/impact``.
"""

import numpy as np

from app.cache import LRUCache
from app.models import survey as m
from app.models.attitude_sensors import REFERENCE_SENSORS
from app.schemas import survey as s
from app.schemas.plots import PlotData, Series, plot_values

STANDARD = "IHO S-44 Edition 6.0.0 (September 2020), Table 1; 95 % levels of section 2.7"
PLOT_IDS = ("survey_tvu_depth", "survey_thu_depth", "survey_sensors")
DEPTH_POINTS = 200
CAMERA_LABEL = "This camera"


def _share_text(share: float) -> str:
    return f"{100.0 * share:.3g} %"


_EVERY_ORDER = m.SurveyOrder(
    "every",
    "every order",
    *(np.array([getattr(o, f) for o in m.S44_ORDERS]) for f in ("tvu_a_m", "tvu_b", "thu_constant_m", "thu_depth_fraction")),
)
"""The orders of :data:`m.S44_ORDERS` as one order whose limits are arrays: the model's closed forms broadcast, so one
call gives every order's limit (element i is order i's, the same number as a call with that order alone)."""
_ORDER_INDEX = {o.key: i for i, o in enumerate(m.S44_ORDERS)}


class _Geometry:
    """The request's geometry in radians, and the attitude terms of one pair of sigmas; every order's limits are
    computed at once, on first use."""

    def __init__(self, options: s.SurveyOptions, roll_sigma_deg: float, pitch_sigma_deg: float):
        self.depth = options.depth_m
        self.theta = np.radians(options.beam_angle_deg)
        self.pitch = np.radians(options.pitch_deg)
        self.share = options.budget_share
        self.sr = np.radians(roll_sigma_deg)
        self.sp = np.radians(pitch_sigma_deg)
        self.method = options.thu_method
        self._depths = self._angles = self._budgets = None

    def attitude(self, depth=None) -> m.AttitudeUncertainty:
        return m.attitude_uncertainty(self.depth if depth is None else depth, self.theta, self.pitch, self.sr, self.sp)

    def budgets(self, order: m.SurveyOrder) -> tuple[float, float]:
        """The order's TVU and THU limits at the survey depth. [m]"""
        if self._budgets is None:
            self._budgets = m.tvu_limit(_EVERY_ORDER, self.depth), m.thu_limit(_EVERY_ORDER, self.depth)
        i = _ORDER_INDEX[order.key]
        return float(self._budgets[0][i]), float(self._budgets[1][i])

    def depth_limits(self, order: m.SurveyOrder) -> tuple[float, float]:
        if self._depths is None:
            args = (_EVERY_ORDER, self.share, self.theta, self.pitch, self.sr, self.sp)
            self._depths = m.max_depth_tvu(*args), m.max_depth_thu(*args, method=self.method)
        i = _ORDER_INDEX[order.key]
        return float(self._depths[0][i]), float(self._depths[1][i])

    def angle_limits(self, order: m.SurveyOrder) -> tuple[float, float]:
        if self._angles is None:
            tvu = m.max_beam_angle_tvu(_EVERY_ORDER, self.share, self.depth, self.pitch, self.sr, self.sp)
            # the THU angle by one vectorised bisection over the orders' allowances
            allowance = self.share * m.thu_limit(_EVERY_ORDER, self.depth) / self.depth
            self._angles = tvu, np.atleast_1d(m.beam_angle_within(allowance, self.pitch, self.sr, self.sp, self.method))
        i = _ORDER_INDEX[order.key]
        return float(self._angles[0][i]), float(self._angles[1][i])


def _depth_limit(tvu: float, thu: float, share: float) -> s.Limit:
    if np.isinf(tvu) and np.isinf(thu):
        return s.Limit(
            value=None,
            limited_by=None,
            reason=f"attitude stays within {_share_text(share)} of both budgets "
            f"at every depth to {m.DEPTH_BOUND_M:,.0f} m (closed form)",
        )
    by, value = ("TVU", tvu) if tvu <= thu else ("THU", thu)
    return s.Limit(
        value=value,
        limited_by=by,
        reason=f"attitude {by} reaches {_share_text(share)} of the {by} limit at {value:.4g} m (closed form)",
    )


def _angle_limit(tvu: float, thu: float, share: float) -> s.Limit:
    for by, value in (("TVU", tvu), ("THU", thu)):
        if np.isnan(value):
            return s.Limit(
                value=None, limited_by=by, reason=f"attitude {by} exceeds {_share_text(share)} of the {by} limit already at nadir"
            )
    if np.isinf(tvu) and np.isinf(thu):
        return s.Limit(value=None, limited_by=None, reason="the beam angle does not change the attitude share at this pitch")
    by, value = ("TVU", tvu) if tvu <= thu else ("THU", thu)
    return s.Limit(
        value=float(np.degrees(value)),
        limited_by=by,
        reason=f"attitude {by} reaches {_share_text(share)} of the {by} limit at {np.degrees(value):.3g}° (closed form)",
    )


def _order_impact(
    g: _Geometry, attitude_95: tuple[float, float], order: m.SurveyOrder, angle_limits: bool = True
) -> s.OrderImpact:
    """One order's verdict on the attitude TVU and THU at 95 % (``attitude_95``, the same for every order). [m]"""
    tvu, thu = attitude_95
    tvu_max, thu_max = g.budgets(order)
    tvu_share, thu_share = tvu / tvu_max, thu / thu_max
    # a share equal to the budget to rounding counts as within it
    tol = 1e-12
    tvu_pass, thu_pass = tvu_share <= g.share + tol, thu_share <= g.share + tol
    return s.OrderImpact(
        order=order.key,
        name=order.name,
        tvu_attitude_m=tvu,
        thu_attitude_m=thu,
        tvu_limit_m=tvu_max,
        thu_limit_m=thu_max,
        tvu_share_pct=100.0 * tvu_share,
        thu_share_pct=100.0 * thu_share,
        tvu_pass=tvu_pass,
        thu_pass=thu_pass,
        passes=tvu_pass and thu_pass,
        max_depth=_depth_limit(*g.depth_limits(order), g.share),
        max_beam_angle=_angle_limit(*g.angle_limits(order), g.share)
        if angle_limits
        else s.Limit(value=None, limited_by=None, reason="not computed for the sensor ranking"),
    )


def _sensor(
    options: s.SurveyOptions, order: m.SurveyOrder, name: str, platform: str, roll: float, pitch: float, camera: bool
) -> s.SensorImpact:
    g = _Geometry(options, roll, pitch)
    row = _order_impact(g, _attitude_95(g, g.attitude()), order, angle_limits=False)  # the ranking shows the depth limit only
    return _sensor_of(row, name, platform, roll, pitch, camera)


def _sensor_of(row: s.OrderImpact, name: str, platform: str, roll: float, pitch: float, camera: bool) -> s.SensorImpact:
    """A sensor's line of the ranking from its verdict on the chosen order."""
    return s.SensorImpact(
        name=name,
        platform=platform,
        sigma_deg=roll,
        pitch_sigma_deg=pitch,
        is_camera=camera,
        tvu_attitude_m=row.tvu_attitude_m,
        thu_attitude_m=row.thu_attitude_m,
        tvu_share_pct=row.tvu_share_pct,
        thu_share_pct=row.thu_share_pct,
        passes=row.passes,
        max_depth_m=row.max_depth.value,
    )


def _attitude_95(g: _Geometry, att: m.AttitudeUncertainty) -> tuple[float, float]:
    return float(att.tvu_95_m), float(att.thu_95(g.method))


_SURVEY_FIELDS = tuple(s.SurveyOptions.model_fields)
_REFERENCE_ROWS: LRUCache[list[s.SensorImpact]] = LRUCache(64)
"""The reference INSs' rows by survey geometry and order: they do not depend on the camera, its height or the sea, so
a new plan with the same survey takes them from here (rows are never mutated)."""


def _reference_rows(options: s.SurveyOptions, order: m.SurveyOrder) -> list[s.SensorImpact]:
    key = (order.key, *(getattr(options, n) for n in _SURVEY_FIELDS))
    return _REFERENCE_ROWS.get_or_compute(
        key,
        lambda: [
            _sensor(options, order, r.name, r.platform, r.roll_pitch_rms_deg, r.roll_pitch_rms_deg, False)
            for r in REFERENCE_SENSORS
        ],
    )


def order_impact(roll_sigma_deg: float, pitch_sigma_deg: float, options: s.SurveyOptions, order_key: str) -> s.OrderImpact:
    """One order's verdict on a pair of sigmas, as :func:`assess` gives it, without its beam-angle limit (a row of
    the comparison needs no more)."""
    g = _Geometry(options, roll_sigma_deg, pitch_sigma_deg)
    return _order_impact(g, _attitude_95(g, g.attitude()), m.ORDERS_BY_KEY[order_key], angle_limits=False)


def assess(
    roll_sigma_deg: float, pitch_sigma_deg: float, options: s.SurveyOptions, order_key: str, sigma_source: str
) -> s.SurveyImpactResult:
    """Attitude-induced TVU and THU of a sounding, judged against every S-44 order."""
    g = _Geometry(options, roll_sigma_deg, pitch_sigma_deg)
    att = g.attitude()
    attitude_95 = _attitude_95(g, att)
    orders = [_order_impact(g, attitude_95, o) for o in m.S44_ORDERS]
    chosen = m.ORDERS_BY_KEY[order_key]
    selected = next(o for o in orders if o.order == order_key)
    # the camera's line of the ranking is its verdict on the chosen order, computed above
    sensors = [_sensor_of(selected, CAMERA_LABEL, "camera", roll_sigma_deg, pitch_sigma_deg, True)]
    sensors += _reference_rows(options, chosen)
    terms = {
        n: float(getattr(att, n))
        for n in (
            "vertical_roll_m",
            "vertical_pitch_m",
            "horizontal_roll_m",
            "horizontal_pitch_m",
            "vertical_m",
            "horizontal_m",
            "horizontal_major_m",
        )
    }
    return s.SurveyImpactResult(
        roll_sigma_deg=roll_sigma_deg,
        pitch_sigma_deg=pitch_sigma_deg,
        sigma_source=sigma_source,
        depth_m=options.depth_m,
        beam_angle_deg=options.beam_angle_deg,
        pitch_deg=options.pitch_deg,
        order=order_key,
        budget_share=options.budget_share,
        attitude=s.AttitudeTerms(**terms, tvu_attitude_m=attitude_95[0], thu_attitude_m=attitude_95[1]),
        orders=orders,
        selected=selected,
        sensors=sensors,
        coverage_vertical=m.VERTICAL_COVERAGE_95,
        coverage_horizontal=attitude_95[1] / float(att.horizontal_major_m)
        if att.horizontal_major_m > 0
        else m.HORIZONTAL_COVERAGE_95,
        thu_method=g.method,
        plot_ids=list(PLOT_IDS),
        standard=STANDARD,
        notes=[
            "Attitude terms of the Hare-Godin-Mayer (1995) TPU model, roll and pitch errors independent; "
            "the rest of the budget is left to the sonar or LiDAR, sound speed, heave, tide, positioning, latency and alignment.",
            "95 %: TVU = 1.96 σ (1D). THU: "
            + (
                "the radius that holds 95 % of the two-dimensional normal of the horizontal error ellipse, computed numerically "
                "(2.45 σ for a circle, down to 1.96 σ_major for a thin ellipse); S-44 section 2.7's 2.45 σ_major is exact only "
                "for a circular error and over-states an elliptical one (thu_method 'circular_2.45')."
                if g.method == "ellipse"
                else "2.45 σ of the major axis of the horizontal error ellipse, as S-44 section 2.7 states; "
                "it bounds the true 95 % radius from above when roll and pitch differ "
                "(thu_method 'ellipse' computes that radius)."
            ),
            "Orders 1a and 1b have the same TVU and THU limits; they differ in feature detection and coverage.",
        ],
    )


_values = plot_values


def _limit_orders() -> list[tuple[str, m.SurveyOrder]]:
    """Orders with distinct limits, for the curves (1a and 1b share theirs)."""
    return [("Order 1a/1b" if o.key == "1a" else o.name, o) for o in m.S44_ORDERS if o.key != "1b"]


def plots(result: s.SurveyImpactResult) -> list[PlotData]:
    """Attitude TVU and THU over depth against each order's limit; the camera among the INSs."""
    top = min(m.DEPTH_BOUND_M, max(100.0, 5.0 * result.depth_m))
    depth = np.linspace(0.0, top, DEPTH_POINTS + 1)[1:]
    g = _Geometry(result, result.roll_sigma_deg, result.pitch_sigma_deg)
    att = g.attitude(depth)
    chosen = m.ORDERS_BY_KEY[result.order]
    share = result.budget_share
    at = f"θ = {result.beam_angle_deg:g}°, P = {result.pitch_deg:g}°, σ = {result.roll_sigma_deg:.3g}°"
    marker_x = [result.depth_m]

    def depth_plot(pid, what, attitude, limit, chosen_value):
        return PlotData(
            id=pid,
            title=f"Attitude {what} over depth against the S-44 limits",
            x_title="Depth D [m]",
            y_title=f"{what} at 95 % [m]",
            x=_values(depth),
            log_y=True,
            series=[Series(name=f"attitude {what} (camera)", values=_values(attitude))]
            + [Series(name=f"{label} limit", values=_values(limit(o, depth)), dash="dash") for label, o in _limit_orders()]
            + [
                Series(name=f"{_share_text(share)} of {chosen.name}", values=_values(share * limit(chosen, depth)), dash="dot"),
                Series(name=f"D = {result.depth_m:g} m", kind="markers", values=[chosen_value], x=marker_x),
            ],
            note=f"Attitude alone at {at}; {_share_text(share)} of {chosen.name} dotted. Limits: {STANDARD}.",
        )

    sensors = sorted(result.sensors, key=lambda r: r.sigma_deg)
    names = [f"{r.name} ({r.sigma_deg:.3g}°)" for r in sensors]
    return [
        depth_plot("survey_tvu_depth", "TVU", att.tvu_95_m, m.tvu_limit, result.attitude.tvu_attitude_m),
        depth_plot("survey_thu_depth", "THU", att.thu_95(result.thu_method), m.thu_limit, result.attitude.thu_attitude_m),
        PlotData(
            id="survey_sensors",
            title=f"Share of the {chosen.name} budget taken by attitude",
            x_title="Attitude source (roll & pitch σ)",
            y_title="Share of the S-44 budget [%]",
            x=names,
            series=[
                Series(name="TVU share", values=_values([r.tvu_share_pct for r in sensors]), kind="bar"),
                Series(name="THU share", values=_values([r.thu_share_pct for r in sensors]), kind="bar"),
                Series(name=f"budget share {_share_text(share)}", values=[100.0 * share] * len(names), kind="hline", dash="dot"),
            ],
            note=f"D = {result.depth_m:g} m, θ = {result.beam_angle_deg:g}°, P = {result.pitch_deg:g}°. "
            "Reference INSs of Naus et al. (2019), section 1, at their roll/pitch RMS.",
        ),
    ]
