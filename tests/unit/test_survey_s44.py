"""IHO S-44 Ed. 6.0.0 Table 1 as cited, and the depth / beam-angle limits against brute-force searches."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.models import survey as m
from app.models.attitude_sensors import REFERENCE_SENSORS

DEG = math.pi / 180.0


# --- IHO S-44 Edition 6.0.0 (2020), Table 1 --------------------------------------------------------


def test_table1_coefficients_iho_s44_ed6():
    table = {o.key: (o.tvu_a_m, o.tvu_b, o.thu_constant_m, o.thu_depth_fraction) for o in m.S44_ORDERS}
    assert table == {
        "exclusive": (0.15, 0.0075, 1.0, 0.0),
        "special": (0.25, 0.0075, 2.0, 0.0),
        "1a": (0.5, 0.013, 5.0, 0.05),
        "1b": (0.5, 0.013, 5.0, 0.05),
        "2": (1.0, 0.023, 20.0, 0.10),
    }
    assert [o.name for o in m.S44_ORDERS] == ["Exclusive Order", "Special Order", "Order 1a", "Order 1b", "Order 2"]


@pytest.mark.parametrize(
    "key, depth, tvu, thu",
    [
        # hand-worked: sqrt(a^2 + (b d)^2) and c + p d
        ("exclusive", 10.0, 0.1677051, 1.0),  # sqrt(0.0225 + 0.005625)
        ("special", 40.0, 0.3905125, 2.0),  # sqrt(0.0625 + 0.09)
        ("1a", 100.0, 1.3928388, 10.0),  # sqrt(0.25 + 1.69); 5 + 5
        ("1b", 20.0, 0.5635601, 6.0),  # sqrt(0.25 + 0.0676); 5 + 1
        ("2", 100.0, 2.5079872, 30.0),  # sqrt(1 + 5.29); 20 + 10
    ],
)
def test_limits_at_depth_iho_s44_ed6(key, depth, tvu, thu):
    order = m.ORDERS_BY_KEY[key]
    assert m.tvu_limit(order, depth) == pytest.approx(tvu, abs=1e-7)
    assert m.thu_limit(order, depth) == pytest.approx(thu, abs=1e-12)


def test_coverage_factors_s44_section_2_7():
    assert m.VERTICAL_COVERAGE_95 == 1.96
    assert m.HORIZONTAL_COVERAGE_95 == 2.45  # kept as the "circular_2.45" option; the default is the ellipse's radius
    assert m.THU_95_METHODS == ("ellipse", "circular_2.45")


def test_reference_sensors_are_the_shared_list():
    # the sensors of Naus 2019 section 1 live in one place; the survey service takes them from there
    from app.schemas.survey import SurveyOptions
    from app.services import survey as service

    result = service.assess(0.02, 0.02, SurveyOptions(), "1a", "typed in")
    assert [r.name for r in result.sensors[1:]] == [r.name for r in REFERENCE_SENSORS]
    assert [r.sigma_deg for r in result.sensors[1:]] == [0.05, 0.012, 0.01, 0.015, 0.2, 0.1]


# --- limits: closed forms against brute force -------------------------------------------------------

CASES = [
    # share, beam angle [deg], pitch [deg], roll sigma [deg], pitch sigma [deg]
    (1 / 3, 45.0, 0.0, 0.2, 0.2),
    (1 / 3, 60.0, 5.0, 0.1, 0.05),
    (0.5, 30.0, -8.0, 0.05, 0.3),
    (1.0, 70.0, 2.0, 0.5, 0.5),
    (0.25, 10.0, 15.0, 0.02, 0.4),
]
DEPTHS = np.geomspace(0.01, m.DEPTH_BOUND_M, 100_001)


def _largest_passing(grid, passes):
    """Largest grid value such that every smaller value passes; inf if all pass, nan if the first fails."""
    fails = np.flatnonzero(~passes)
    if fails.size == 0:
        return math.inf
    return math.nan if fails[0] == 0 else float(grid[fails[0] - 1])


@pytest.mark.parametrize("order", m.S44_ORDERS, ids=lambda o: o.key)
@pytest.mark.parametrize("share, theta_deg, pitch_deg, sr_deg, sp_deg", CASES)
def test_depth_limits_match_a_brute_force_search(order, share, theta_deg, pitch_deg, sr_deg, sp_deg):
    th, p, sr, sp = theta_deg * DEG, pitch_deg * DEG, sr_deg * DEG, sp_deg * DEG
    a = m.attitude_uncertainty(DEPTHS, th, p, sr, sp)
    for closed, attitude, limit in (
        (m.max_depth_tvu(order, share, th, p, sr, sp), a.tvu_95_m, m.tvu_limit(order, DEPTHS)),
        (m.max_depth_thu(order, share, th, p, sr, sp), a.thu_95_m, m.thu_limit(order, DEPTHS)),
        (m.max_depth_thu(order, share, th, p, sr, sp, "circular_2.45"), a.thu_95("circular_2.45"), m.thu_limit(order, DEPTHS)),
    ):
        brute = _largest_passing(DEPTHS, attitude <= share * limit)
        if math.isinf(brute):
            assert math.isinf(closed)
        else:
            step = brute * (DEPTHS[1] / DEPTHS[0] - 1)
            assert closed == pytest.approx(brute, abs=2 * step)


ANGLES = np.linspace(0.0, 89.999, 200_000) * DEG


@pytest.mark.parametrize("order", m.S44_ORDERS, ids=lambda o: o.key)
@pytest.mark.parametrize("depth", [5.0, 40.0, 300.0])
@pytest.mark.parametrize("share, _theta, pitch_deg, sr_deg, sp_deg", CASES)
def test_beam_angle_limits_match_a_brute_force_search(order, depth, share, _theta, pitch_deg, sr_deg, sp_deg):
    p, sr, sp = pitch_deg * DEG, sr_deg * DEG, sp_deg * DEG
    a = m.attitude_uncertainty(depth, ANGLES, p, sr, sp)
    for closed, attitude, limit in (
        (m.max_beam_angle_tvu(order, share, depth, p, sr, sp), a.tvu_95_m, m.tvu_limit(order, depth)),
        (m.max_beam_angle_thu(order, share, depth, p, sr, sp), a.thu_95_m, m.thu_limit(order, depth)),
        (
            m.max_beam_angle_thu(order, share, depth, p, sr, sp, "circular_2.45"),
            a.thu_95("circular_2.45"),
            m.thu_limit(order, depth),
        ),
    ):
        brute = _largest_passing(ANGLES, attitude <= share * limit)
        closed = float(closed)
        if math.isnan(brute):
            assert math.isnan(closed)
        elif math.isinf(brute):
            # never fails below 90 deg: either truly unlimited or a limit in the last grid step
            assert math.isinf(closed) or closed >= ANGLES[-2]
        else:
            assert closed == pytest.approx(brute, abs=2 * (ANGLES[1] - ANGLES[0]))


def _thu_angle_by_bisection(allowance, pitch, sr, sp, halvings=60):
    """The widest beam angle whose 95 % THU per metre (the module's own attitude_uncertainty) stays within the
    allowance, by plain bisection over [0, 90 deg]: slow, and independent of the secant the model uses."""
    lo, hi = np.zeros_like(allowance), np.full_like(allowance, 0.5 * math.pi)
    for _ in range(halvings):
        mid = 0.5 * (lo + hi)
        ok = m.attitude_uncertainty(1.0, mid, pitch, sr, sp).thu_95_m <= allowance
        lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
    return lo


def test_thu_beam_angle_matches_a_bisection_on_random_plans():
    rng = np.random.default_rng(2026)
    n = 2000
    sr, sp = np.exp(rng.uniform(np.log(1e-5), np.log(0.1), (2, n)))
    pitch = rng.uniform(-0.6, 0.6, n)
    nadir = m.attitude_uncertainty(1.0, 0.0, pitch, sr, sp).thu_95_m
    allowance = nadir * np.exp(rng.uniform(0.01, 4.0, n))  # above the nadir radius: a limit between 0 and 90 deg
    got = m.beam_angle_within(allowance, pitch, sr, sp)
    want = _thu_angle_by_bisection(allowance, pitch, sr, sp)
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-13)
    # each element alone gives what the vectorised call gives
    for i in rng.choice(n, 20, replace=False):
        assert float(m.beam_angle_within(allowance[i], pitch[i], sr[i], sp[i])) == pytest.approx(got[i], rel=1e-12)


def test_no_depth_limit_when_attitude_grows_slower_than_the_allowance():
    # Order 2 allows b = 0.023 per metre; a third of it is 0.00767, far above 1.96 tan(10 deg) 0.01 deg
    order = m.ORDERS_BY_KEY["2"]
    assert math.isinf(m.max_depth_tvu(order, 1 / 3, 10 * DEG, 0.0, 0.01 * DEG, 0.01 * DEG))
    assert math.isinf(m.max_depth_thu(order, 1 / 3, 10 * DEG, 0.0, 0.01 * DEG, 0.01 * DEG))


def test_hand_worked_depth_limit_exclusive_order():
    # theta = 45 deg, P = 0, sigma = 0.2 deg: attitude TVU = 1.96 * D * 3.490659e-3 = 6.841691e-3 D;
    # a third of sqrt(0.15^2 + (0.0075 D)^2): D^2 (6.841691e-3^2 - 0.0025^2) = 0.05^2 -> D = 7.8511 m
    order = m.ORDERS_BY_KEY["exclusive"]
    assert m.max_depth_tvu(order, 1 / 3, 45 * DEG, 0.0, 0.2 * DEG, 0.2 * DEG) == pytest.approx(7.8511, abs=1e-4)
    # THU: the horizontal error is a circle of sigma D x 3.490659e-3: 2.4477468 x 3.490659e-3 D = 8.544250e-3 D
    # against 1 m / 3 -> D = 39.0126 m; with S-44's rounded 2.45: 8.552114e-3 D -> D = 38.977 m
    assert m.max_depth_thu(order, 1 / 3, 45 * DEG, 0.0, 0.2 * DEG, 0.2 * DEG) == pytest.approx(39.0126, abs=1e-4)
    assert m.max_depth_thu(order, 1 / 3, 45 * DEG, 0.0, 0.2 * DEG, 0.2 * DEG, "circular_2.45") == pytest.approx(38.977, abs=1e-3)


def test_exceeded_at_nadir_is_nan_and_angle_free_is_inf():
    order = m.ORDERS_BY_KEY["exclusive"]
    # pitch 20 deg with a 2 deg pitch sigma already spends the vertical budget at nadir
    assert math.isnan(m.max_beam_angle_tvu(order, 1 / 3, 50.0, 20 * DEG, 0.01 * DEG, 2 * DEG))
    # P = 0: the horizontal roll term is D sigma at every angle
    assert math.isinf(m.max_beam_angle_thu(order, 1 / 3, 50.0, 0.0, 0.01 * DEG, 0.01 * DEG))


# --- properties ------------------------------------------------------------------------------------

orders = st.sampled_from(m.S44_ORDERS)
shares = st.floats(0.05, 1.0)
angles = st.floats(0.0, 80.0)
pitches = st.floats(-20.0, 20.0)
sigmas = st.floats(0.005, 2.0)


@settings(max_examples=200, deadline=None)
@given(orders, shares, angles, pitches, sigmas, sigmas)
def test_share_at_the_depth_limit_is_the_budget_share(order, share, theta_deg, pitch_deg, sr_deg, sp_deg):
    th, p, sr, sp = theta_deg * DEG, pitch_deg * DEG, sr_deg * DEG, sp_deg * DEG
    for limit_fn, value, bound in (
        (m.max_depth_tvu, lambda d: m.attitude_uncertainty(d, th, p, sr, sp).tvu_95_m, lambda d: m.tvu_limit(order, d)),
        (m.max_depth_thu, lambda d: m.attitude_uncertainty(d, th, p, sr, sp).thu_95_m, lambda d: m.thu_limit(order, d)),
    ):
        d = float(limit_fn(order, share, th, p, sr, sp))
        if math.isinf(d):
            assert value(m.DEPTH_BOUND_M) <= share * bound(m.DEPTH_BOUND_M) * (1 + 1e-9)
        else:
            assert value(d) == pytest.approx(share * bound(d), rel=1e-9)
            assert value(1.01 * d) > share * bound(1.01 * d)


@settings(max_examples=200, deadline=None)
@given(st.floats(0.1, 12_000.0), angles, pitches, sigmas, sigmas)
def test_symmetric_in_pitch_sign_and_linear_in_depth(depth, theta_deg, pitch_deg, sr_deg, sp_deg):
    th, p, sr, sp = theta_deg * DEG, pitch_deg * DEG, sr_deg * DEG, sp_deg * DEG
    a = m.attitude_uncertainty(depth, th, p, sr, sp)
    b = m.attitude_uncertainty(depth, th, -p, sr, sp)
    c = m.attitude_uncertainty(2 * depth, th, p, sr, sp)
    for name in ("vertical_m", "horizontal_m", "horizontal_major_m"):
        assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-12, abs=1e-15)
        assert getattr(c, name) == pytest.approx(2 * getattr(a, name), rel=1e-12, abs=1e-15)
    # the major axis lies between the mean axis and the radial sigma
    assert a.horizontal_m / math.sqrt(2) * (1 - 1e-12) <= a.horizontal_major_m <= a.horizontal_m * (1 + 1e-12)
