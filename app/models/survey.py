"""What an attitude error does to a sounding, and the IHO S-44 orders it is judged against.

An echosounder or bathymetric LiDAR beam leaves the vehicle at the beam angle theta across the
track; an error in roll (pitch) turns the beam about the along- (across-) track axis, so the sounding
lands in the wrong place and at the wrong depth. The propagation is the attitude part of the
Hare-Godin-Mayer (1995) model that hydrographic TPU software uses (CARIS HIPS, Qimera).

Angles are in radians, lengths in metres. Every function broadcasts over its arguments.

IHO S-44 Edition 6.0.0 (International Hydrographic Organization, *Standards for Hydrographic
Surveys*, September 2020), Table 1, limits at the 95 % confidence level:
TVU = sqrt(a^2 + (b d)^2); THU = constant + fraction * d. The numbers of :data:`S44_ORDERS` were
checked against two public, independent transcriptions of Table 1 (the order tables of the
DanCress "IHO S-44 Order Specification Calculator" and of a Canadian crowd-sourced-bathymetry
processing module, ``tvu_order_map`` / ``thu_order_map``); the S-44 text itself (section 2.7,
"Confidence Level", in the IHO's Metanorma source of Edition 6) fixes the 95 % level at 1.96
standard deviations for 1D quantities (depth) and 2.45 for 2D quantities (position). That 2.45 is
exact only for a circular error; the horizontal attitude error is an ellipse, so the planner uses
by default the radius that holds 95 % of the elliptical normal (:func:`radius_95`), which lies
between 1.96 and 2.4477 sigma of the major axis, and keeps 2.45 sigma_major as a named option.
"""

from dataclasses import dataclass

import numpy as np

from app.models.error_ellipse import disc_coverage, ellipse_axes, radius_95

__all__ = [
    "DEPTH_BOUND_M",
    "HORIZONTAL_COVERAGE_95",
    "ORDERS_BY_KEY",
    "S44_ORDERS",
    "THU_95_METHODS",
    "VERTICAL_COVERAGE_95",
    "AttitudeUncertainty",
    "SurveyOrder",
    "attitude_uncertainty",
    "disc_coverage",
    "max_beam_angle_thu",
    "max_beam_angle_tvu",
    "max_depth_thu",
    "max_depth_tvu",
    "radius_95",
    "slant_range",
    "thu_limit",
    "tvu_limit",
]
"""The public API; the 95 % radius of an error ellipse lives in :mod:`app.models.error_ellipse`."""

VERTICAL_COVERAGE_95 = 1.96
"""95 % coverage factor of a 1D normal error (depth): S-44 Ed. 6.0.0, section 2.7. [-]"""
HORIZONTAL_COVERAGE_95 = 2.45
"""95 % coverage factor of a 2D circular normal error (position): S-44 Ed. 6.0.0, section 2.7. [-]"""
DEPTH_BOUND_M = 12_000.0
"""Deepest sounding the depth limits search to; a limit beyond it counts as never reached. [m]"""
THU_95_METHODS = ("ellipse", "circular_2.45")
"""How the 95 % horizontal uncertainty is taken from the error ellipse: "ellipse", the radius of the
circle that holds 95 % of the elliptical normal (:func:`radius_95`, the default); "circular_2.45",
2.45 sigma of the major axis, S-44's circular factor (an upper bound)."""


@dataclass(frozen=True)
class SurveyOrder:
    """One order of IHO S-44 Ed. 6.0.0, Table 1 (limits at 95 % confidence)."""

    key: str
    name: str
    tvu_a_m: float
    """TVU part that does not vary with depth. [m]"""
    tvu_b: float
    """TVU coefficient of the depth-dependent part. [-]"""
    thu_constant_m: float
    """THU part that does not vary with depth. [m]"""
    thu_depth_fraction: float
    """THU share of the depth (0.05 is '5 % of depth'). [-]"""


S44_ORDERS: tuple[SurveyOrder, ...] = (
    SurveyOrder("exclusive", "Exclusive Order", 0.15, 0.0075, 1.0, 0.0),
    SurveyOrder("special", "Special Order", 0.25, 0.0075, 2.0, 0.0),
    SurveyOrder("1a", "Order 1a", 0.5, 0.013, 5.0, 0.05),
    SurveyOrder("1b", "Order 1b", 0.5, 0.013, 5.0, 0.05),
    SurveyOrder("2", "Order 2", 1.0, 0.023, 20.0, 0.10),
)
"""IHO S-44 Edition 6.0.0 (Sept 2020), Table 1. Orders 1a and 1b share their uncertainty limits;
they differ in feature detection and coverage, which attitude does not touch."""

ORDERS_BY_KEY = {o.key: o for o in S44_ORDERS}


def tvu_limit(order: SurveyOrder, depth_m):
    """Maximum allowable total vertical uncertainty of an S-44 order.

    Parameters
    ----------
    order : SurveyOrder
    depth_m : array_like
        Depth d. [m]

    Returns
    -------
    array_like
        TVU_max(d) = sqrt(a^2 + (b d)^2), at 95 % confidence. [m]

    Notes
    -----
    IHO S-44 Ed. 6.0.0 (2020), Table 1 and section 2.
    """
    d = np.asarray(depth_m, dtype=float)
    return np.sqrt(order.tvu_a_m**2 + (order.tvu_b * d) ** 2)


def thu_limit(order: SurveyOrder, depth_m):
    """Maximum allowable total horizontal uncertainty of an S-44 order.

    Parameters
    ----------
    order : SurveyOrder
    depth_m : array_like
        Depth d. [m]

    Returns
    -------
    array_like
        THU_max(d) = constant + fraction * d, at 95 % confidence. [m]

    Notes
    -----
    IHO S-44 Ed. 6.0.0 (2020), Table 1.
    """
    d = np.asarray(depth_m, dtype=float)
    return order.thu_constant_m + order.thu_depth_fraction * d


@dataclass(frozen=True)
class AttitudeUncertainty:
    """Standard uncertainties (1 sigma) of one sounding due to roll and pitch errors. [m]

    ``horizontal_m`` is the radial (root-sum-square) sigma of the two horizontal axes;
    ``horizontal_major_m`` the sigma along the major axis of the horizontal error ellipse.
    """

    vertical_roll_m: np.ndarray
    vertical_pitch_m: np.ndarray
    horizontal_roll_m: np.ndarray
    horizontal_pitch_m: np.ndarray
    vertical_m: np.ndarray
    horizontal_m: np.ndarray
    horizontal_major_m: np.ndarray
    horizontal_minor_m: np.ndarray

    @property
    def tvu_95_m(self) -> np.ndarray:
        """Vertical uncertainty at 95 %: 1.96 sigma (S-44 section 2.7). [m]"""
        return VERTICAL_COVERAGE_95 * self.vertical_m

    @property
    def thu_95_m(self) -> np.ndarray:
        """Horizontal uncertainty at 95 %: the radius holding 95 % of the error ellipse. [m]

        :meth:`thu_95` with the default method "ellipse".
        """
        return self.thu_95()

    def thu_95(self, method: str = "ellipse") -> np.ndarray:
        """Horizontal uncertainty at 95 % by one of :data:`THU_95_METHODS`. [m]

        "ellipse": :func:`radius_95` of the two axis sigmas, the exact 95 % radius. "circular_2.45":
        2.45 sigma of the major axis (S-44 section 2.7 assumes equal sigmas on both axes; with the
        larger one it is an upper bound, up to 25 % above the ellipse's radius for a flat ellipse).
        """
        return _thu_95(self.horizontal_major_m, self.horizontal_minor_m, method)


def _thu_95(sigma_major, sigma_minor, method):
    if method == "ellipse":
        return radius_95(sigma_major, sigma_minor)
    if method == "circular_2.45":
        return HORIZONTAL_COVERAGE_95 * np.asarray(sigma_major, dtype=float)
    raise ValueError(f"unknown THU method {method!r}; expected one of {THU_95_METHODS}")


def slant_range(depth_m, beam_angle_rad):
    """Slant range of a beam to the bottom. [m]

    Hare-Godin-Mayer (1995): R = D / cos(theta), D the depth below the transducer and theta the
    beam angle from nadir, across the track.
    """
    return np.asarray(depth_m, dtype=float) / np.cos(beam_angle_rad)


def _horizontal_covariance(depth_m, beam_angle_rad, pitch_rad, roll_sigma_rad, pitch_sigma_rad):
    """Covariance (along x, across y) of the sounding position due to roll and pitch errors. [m^2]

    Differentials of the exact beam geometry x = R cos(theta+phi) sin P, y = R sin(theta+phi):
    roll moves the sounding by R (-sin(theta) sin P, cos(theta)) per radian, pitch by (D cos P, 0).
    """
    r = slant_range(depth_m, beam_angle_rad)
    d = np.asarray(depth_m, dtype=float)
    sr2, sp2 = np.square(roll_sigma_rad), np.square(pitch_sigma_rad)
    sin_t, cos_t = np.sin(beam_angle_rad), np.cos(beam_angle_rad)
    sin_p, cos_p = np.sin(pitch_rad), np.cos(pitch_rad)
    sxx = sr2 * (r * sin_t * sin_p) ** 2 + sp2 * (d * cos_p) ** 2
    syy = sr2 * (r * cos_t) ** 2
    sxy = -sr2 * (r * sin_t * sin_p) * (r * cos_t)
    return sxx, syy, sxy


def attitude_uncertainty(depth_m, beam_angle_rad, pitch_rad, roll_sigma_rad, pitch_sigma_rad) -> AttitudeUncertainty:
    """Vertical and horizontal uncertainty of a sounding caused by roll and pitch errors.

    Parameters
    ----------
    depth_m : array_like
        Depth D below the transducer, measured in the vehicle's unpitched frame. [m]
    beam_angle_rad : array_like
        Beam angle theta from nadir, across the track. [rad]
    pitch_rad : array_like
        Pitch P of the vehicle. [rad]
    roll_sigma_rad, pitch_sigma_rad : array_like
        Standard uncertainties of roll and pitch. [rad]

    Returns
    -------
    AttitudeUncertainty
        1-sigma components and totals. [m]

    Notes
    -----
    Hare, Godin, Mayer (1995), the attitude terms of the multibeam TPU model, with R = D / cos(theta):

    - vertical from roll:    sigma_z^2 = sigma_roll^2 R^2 sin^2(theta) cos^2(P)
    - vertical from pitch:   sigma_z^2 = sigma_pitch^2 R^2 cos^2(theta) sin^2(P)
    - horizontal from roll:  sigma_h^2 = sigma_roll^2 R^2 (1 - cos^2(P) sin^2(theta))
    - horizontal from pitch: sigma_h^2 = sigma_pitch^2 D^2 cos^2(P)

    Roll and pitch errors are taken as independent. For small angles and P = 0 these are
    D tan(theta) sigma_roll (vertical) and D sigma (horizontal). The model takes D = R cos(theta),
    the depth before pitching; the pitched depth is D cos(P), 0.4 % less at P = 5 deg.
    """
    r = slant_range(depth_m, beam_angle_rad)
    d = np.asarray(depth_m, dtype=float)
    sr, sp = np.asarray(roll_sigma_rad, dtype=float), np.asarray(pitch_sigma_rad, dtype=float)
    sin_t, cos_t = np.sin(beam_angle_rad), np.cos(beam_angle_rad)
    sin_p, cos_p = np.sin(pitch_rad), np.cos(pitch_rad)
    v_roll = sr * r * np.abs(sin_t * cos_p)
    v_pitch = sp * r * np.abs(cos_t * sin_p)
    h_roll = sr * r * np.sqrt(np.clip(1.0 - (cos_p * sin_t) ** 2, 0.0, None))
    h_pitch = sp * d * np.abs(cos_p)
    major, minor = ellipse_axes(*_horizontal_covariance(d, beam_angle_rad, pitch_rad, sr, sp))
    return AttitudeUncertainty(
        vertical_roll_m=v_roll,
        vertical_pitch_m=v_pitch,
        horizontal_roll_m=h_roll,
        horizontal_pitch_m=h_pitch,
        vertical_m=np.hypot(v_roll, v_pitch),
        horizontal_m=np.hypot(h_roll, h_pitch),
        horizontal_major_m=major,
        horizontal_minor_m=minor,
    )


def max_depth_tvu(order: SurveyOrder, share, beam_angle_rad, pitch_rad, roll_sigma_rad, pitch_sigma_rad):
    """Deepest sounding whose attitude TVU stays within a share of the order's TVU limit.

    Parameters
    ----------
    order : SurveyOrder
    share : array_like
        Share s of the TVU budget attitude may take (1/3 leaves two thirds to the rest). [-]
    beam_angle_rad, pitch_rad, roll_sigma_rad, pitch_sigma_rad : array_like
        As in :func:`attitude_uncertainty`. [rad]

    Returns
    -------
    array_like
        Depth limit; inf where attitude stays within the share at every depth up to
        :data:`DEPTH_BOUND_M`. [m]

    Notes
    -----
    Closed form. The attitude TVU is 1.96 g D, linear in depth (g: vertical sigma per metre of
    depth); 1.96 g D <= s sqrt(a^2 + b^2 D^2) gives D_max = s a / sqrt((1.96 g)^2 - (s b)^2), and no
    limit when 1.96 g <= s b.
    """
    g = attitude_uncertainty(1.0, beam_angle_rad, pitch_rad, roll_sigma_rad, pitch_sigma_rad).vertical_m
    k, s = VERTICAL_COVERAGE_95 * g, np.asarray(share, dtype=float)
    excess = k**2 - (s * order.tvu_b) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.where(excess > 0, s * order.tvu_a_m / np.sqrt(np.where(excess > 0, excess, 1.0)), np.inf)
    return np.where(d > DEPTH_BOUND_M, np.inf, d)


def max_depth_thu(order: SurveyOrder, share, beam_angle_rad, pitch_rad, roll_sigma_rad, pitch_sigma_rad, method="ellipse"):
    """Deepest sounding whose attitude THU stays within a share of the order's THU limit.

    Parameters
    ----------
    method : {"ellipse", "circular_2.45"}
        :data:`THU_95_METHODS`, as in :meth:`AttitudeUncertainty.thu_95`.

    Returns
    -------
    array_like
        Depth limit; inf where never reached up to :data:`DEPTH_BOUND_M`. [m]

    Notes
    -----
    Closed form. The attitude THU is g D, linear in depth: both axis sigmas scale with D, so their
    ratio, and with it the 95 % factor of :func:`radius_95`, does not change (g: the 95 % radius per
    metre of depth; 2.45 sigma_major per metre for "circular_2.45"). g D <= s (c + p D) gives
    D_max = s c / (g - s p), and no limit when g <= s p.
    """
    a = attitude_uncertainty(1.0, beam_angle_rad, pitch_rad, roll_sigma_rad, pitch_sigma_rad)
    k, s = a.thu_95(method), np.asarray(share, dtype=float)
    excess = k - s * order.thu_depth_fraction
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.where(excess > 0, s * order.thu_constant_m / np.where(excess > 0, excess, 1.0), np.inf)
    return np.where(d > DEPTH_BOUND_M, np.inf, d)


def max_beam_angle_tvu(order: SurveyOrder, share, depth_m, pitch_rad, roll_sigma_rad, pitch_sigma_rad):
    """Widest beam angle whose attitude TVU stays within a share of the order's TVU limit.

    Returns
    -------
    array_like
        Beam-angle limit [rad]; inf where the beam angle does not matter (no roll error or
        pitch of 90 deg), nan where the share is exceeded already at nadir.

    Notes
    -----
    Closed form. With u = s TVU_max(D) / (1.96 D), the condition
    sigma_r^2 tan^2(theta) cos^2 P + sigma_p^2 sin^2 P <= u^2 gives
    tan^2(theta_max) = (u^2 - sigma_p^2 sin^2 P) / (sigma_r^2 cos^2 P).
    """
    d = np.asarray(depth_m, dtype=float)
    u = np.asarray(share, dtype=float) * tvu_limit(order, d) / (VERTICAL_COVERAGE_95 * d)
    room = u**2 - (np.asarray(pitch_sigma_rad) * np.sin(pitch_rad)) ** 2
    slope = (np.asarray(roll_sigma_rad) * np.cos(pitch_rad)) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        theta = np.arctan(np.sqrt(np.where(room >= 0, room, 0.0) / slope))
    return np.where(room < 0, np.nan, np.where(slope > 0, theta, np.inf))


def max_beam_angle_thu(order: SurveyOrder, share, depth_m, pitch_rad, roll_sigma_rad, pitch_sigma_rad, method="ellipse"):
    """Widest beam angle whose attitude THU stays within a share of the order's THU limit.

    Parameters
    ----------
    method : {"ellipse", "circular_2.45"}
        :data:`THU_95_METHODS`.

    Returns
    -------
    array_like
        Beam-angle limit [rad]; inf where the beam angle does not matter (P = 0 or no roll
        error: roll then moves the sounding by D sigma_roll whatever the angle), nan where the
        share is exceeded already at nadir.

    Notes
    -----
    Per metre of depth, with t = tan(theta), the covariance is Sxx = sigma_r^2 t^2 sin^2 P +
    sigma_p^2 cos^2 P, Syy = sigma_r^2, Sxy = -sigma_r^2 t sin P, and the allowance is the radius
    L = s THU_max(D) / D. Its determinant sigma_r^2 sigma_p^2 cos^2 P does not depend on t while the
    trace grows, so the major axis grows and the ellipse flattens; the 95 % radius a F(b / a) grows
    with it (F - 2 rho F' >= 0 for the factor F of the ratio rho).

    "circular_2.45", closed form: 2.45 sigma_major <= L while L'^2 >= Syy, L'^2 >= Sxx(0) and
    det(L'^2 I - S) >= 0 (L' = L / 2.45), that is
    t^2 <= (L'^2 - sigma_p^2 cos^2 P)(L'^2 - sigma_r^2) / (sigma_r^2 sin^2 P L'^2).
    "ellipse": the angle where :func:`disc_coverage` of the circle of radius L falls to 95 %, the root
    of the squared 95 % radius less L^2 over t^2 (:func:`beam_angle_within`).
    """
    d = np.asarray(depth_m, dtype=float)
    allowance = np.asarray(share, dtype=float) * thu_limit(order, d) / d
    return beam_angle_within(allowance, pitch_rad, roll_sigma_rad, pitch_sigma_rad, method)


def beam_angle_within(allowance, pitch_rad, roll_sigma_rad, pitch_sigma_rad, method="ellipse"):
    """Widest beam angle whose attitude THU per metre of depth stays within ``allowance``.

    :func:`max_beam_angle_thu` for an allowance L = share THU_max(D) / D given directly, so that the
    limits of several orders come from one vectorised call. [rad]

    Notes
    -----
    "ellipse": the root over t^2 = tan^2(theta) of R(t^2)^2 - L^2, R the 95 % radius (:func:`radius_95`)
    of the module's own covariance at that angle. The trace of the covariance grows linearly in t^2
    and R^2 is 3.84-5.99 times the major variance, which is 1/2-1 of the trace: that brackets the root
    within a factor of about 3, and R^2 is close to linear in t^2 over it. A secant from the bracket's
    ends (a step outside the shrinking bracket halves it) then converges in a handful of vectorised
    steps, to 1.3e-13 relative of a 60-halving bisection of the same function on 5000 random inputs
    (the 44 halvings used before: 1e-12).
    """
    allowance = np.asarray(allowance, dtype=float)
    if method == "circular_2.45":
        return _max_beam_angle_thu_circular(allowance / HORIZONTAL_COVERAGE_95, pitch_rad, roll_sigma_rad, pitch_sigma_rad)
    if method != "ellipse":
        raise ValueError(f"unknown THU method {method!r}; expected one of {THU_95_METHODS}")

    sr2 = np.square(np.asarray(roll_sigma_rad, dtype=float))
    growth = sr2 * np.sin(pitch_rad) ** 2
    nadir_trace = sr2 + np.square(np.asarray(pitch_sigma_rad, dtype=float)) * np.cos(pitch_rad) ** 2
    shape = np.broadcast(allowance, growth, nadir_trace).shape
    allowance, growth, nadir_trace = (np.broadcast_to(x, shape) for x in (allowance, growth, nadir_trace))

    def excess(t2):
        # the squared 95 % radius of the ellipse at tan^2(theta) = t2 less the allowance's square (increasing in t2)
        axes = ellipse_axes(*_horizontal_covariance(1.0, np.arctan(np.sqrt(t2)), pitch_rad, roll_sigma_rad, pitch_sigma_rad))
        return radius_95(*axes) ** 2 - allowance**2

    at_nadir_excess = excess(np.zeros(shape))
    at_nadir = at_nadir_excess <= 0
    angle_free = np.asarray(roll_sigma_rad) * np.sin(pitch_rad) == 0
    live = at_nadir & ~angle_free
    growth_live = np.where(live, growth, 1.0)
    # the trace sigma_major^2 + sigma_minor^2 is nadir_trace + growth t^2 and the 95 % radius lies between
    # 1.96 sigma_major and 2.4477 sigma_major, sigma_major^2 between half the trace and the trace: the root's bracket
    lo = np.where(live, np.maximum(0.0, (allowance**2 / _CIRCLE_FACTOR**2 - nadir_trace) / growth_live), 0.0)
    hi = np.where(live, np.maximum(lo, (2.0 * allowance**2 / _LINE_FACTOR**2 - nadir_trace) / growth_live), 1.0)
    g_lo = np.where(lo == 0, at_nadir_excess, excess(lo))
    g_hi = excess(hi)
    best, g_best = np.where(-g_lo < g_hi, lo, hi), np.minimum(-g_lo, g_hi)
    a, g_a, b, g_b = lo, g_lo, hi, g_hi
    done = ~live
    for _ in range(_SECANT_STEPS):
        with np.errstate(divide="ignore", invalid="ignore"):
            t2 = b - g_b * (b - a) / (g_b - g_a)
        # a step outside the shrinking bracket halves it instead; an element that has converged keeps its value
        t2 = np.where(done, b, np.where(np.isfinite(t2) & (t2 > lo) & (t2 < hi), t2, 0.5 * (lo + hi)))
        g = np.where(done, g_b, excess(t2))
        lo, hi = np.where(g <= 0, t2, lo), np.where(g <= 0, hi, t2)
        closer = np.abs(g) < g_best
        best, g_best = np.where(closer, t2, best), np.where(closer, np.abs(g), g_best)
        # converged: the step no longer moves the trace, or the squared radius no longer tells the points apart
        done |= (growth * np.abs(t2 - b) <= 1e-15 * (nadir_trace + growth * t2)) | (g == g_b) | (g == 0)
        a, g_a, b, g_b = b, g_b, t2, g
        if done.all():
            break
    return np.where(~at_nadir, np.nan, np.where(angle_free, np.inf, np.arctan(np.sqrt(best))))


_LINE_FACTOR = float(radius_95(1.0, 0.0))
"""The 95 % radius of a line, in sigma_major: its smallest over the axis ratios. [-]"""
_CIRCLE_FACTOR = float(radius_95(1.0, 1.0))
"""The 95 % radius of a circle, in sigma: its largest over the axis ratios. [-]"""
_SECANT_STEPS = 30
"""Most secant steps of :func:`beam_angle_within`: 5000 random plans (roll and pitch sigma 1e-5-0.1 rad, pitch
+-0.6 rad, allowances 0.8-55 times the nadir radius) converge within 11, most within 6."""


def _max_beam_angle_thu_circular(big_l, pitch_rad, roll_sigma_rad, pitch_sigma_rad):
    big_l2 = big_l**2
    sr2, sp2 = np.square(roll_sigma_rad), np.square(pitch_sigma_rad)
    room_across = big_l2 - sr2
    room_along = big_l2 - sp2 * np.cos(pitch_rad) ** 2
    slope = sr2 * np.sin(pitch_rad) ** 2 * big_l2
    ok = (room_across >= 0) & (room_along >= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        theta = np.arctan(np.sqrt(np.where(ok, room_across * room_along, 0.0) / slope))
    return np.where(~ok, np.nan, np.where(slope > 0, theta, np.inf))
