"""Roll and pitch sigma at an operating point: the threshold height, the sea-state behaviour, the paper's real
resolution, hand-worked pitch terms and a Monte Carlo of the single-camera pitch measurement."""

import math

import numpy as np
import pytest

from app.models import earth
from app.models import field_budget as fb
from app.models import operating_point as op
from app.models.camera import field_of_view
from app.models.horizon import slope_resolution, threshold_height, wave_resolution
from app.models.horizon_error import default_input_errors, slope_mean_error
from app.models.horizon_rotation import rotated_slope_mean_error
from app.models.sea_state import sea_state_wave_height_m

FC220 = (6.16, 4.62, 4000, 3000)  # W, H [mm], n_p, n_rows [px]; f = 5 mm
MAVIC3E = (17.3, 13.0, 5280, 3956)  # f = 12.3 mm
DEG = math.pi / 180.0


def _sigma(camera, f, height_m, wave_m, **kw):
    return op.roll_pitch_sigma(*camera, f, kw.pop("rotation_rad", 0.0), height_m, wave_m, **kw)


# --- the edge-location error ------------------------------------------------------------------------


@pytest.mark.parametrize(("camera", "f"), [(FC220, 5.0), (MAVIC3E, 12.3), ((6.16, 4.62, 4000, 3000), 14.0)])
@pytest.mark.parametrize("wave_m", [0.5, 1.0, 2.5, 6.0])
def test_wave_part_equals_pixel_part_at_the_threshold_height(camera, f, wave_m):
    l = camera[1] / camera[3]
    h_star = float(threshold_height(wave_m, l, f))
    total, pixel, wave = op.edge_error_mm(l, f, wave_m, earth.horizon_distance(h_star))
    assert float(wave) == pytest.approx(float(pixel), rel=1e-12)
    assert float(total) == pytest.approx(math.sqrt(2.0) * l, rel=1e-12)
    assert float(op.edge_error_mm(l, f, wave_m, earth.horizon_distance(h_star), "max")[0]) == pytest.approx(l, rel=1e-12)
    p = _sigma(camera, f, h_star, wave_m)
    assert float(p.threshold_height_m) == pytest.approx(h_star, rel=1e-12)
    assert float(p.edge_waves_mm) == pytest.approx(float(p.edge_pixel_mm), rel=1e-12)


def test_edge_error_hand_worked_fc220_1m_sea_state_4():
    """h = 1 m: d = sqrt(2 x 6 378 000 x 1 / 0.84) = 3 896.9 m; f L / d = 5 x 2.5 / 3896.9 = 3.2077e-3 mm, 2.08 px
    of l = 1.54e-3 mm (the issue: 'the wave term is twice the pixel term'); quadrature 2.31 px, max 2.08 px."""
    l = 4.62 / 3000
    d = float(earth.horizon_distance(1.0))
    assert d == pytest.approx(3896.9, abs=0.1)
    total, pixel, wave = op.edge_error_mm(l, 5.0, 2.5, d)
    assert float(wave) / l == pytest.approx(2.0829, abs=1e-3)
    assert float(total) / l == pytest.approx(math.hypot(1.0, 2.0829), abs=1e-3)
    assert float(op.edge_error_mm(l, 5.0, 2.5, d, "max")[0]) / l == pytest.approx(2.0829, abs=1e-3)


# --- roll against the sea state ---------------------------------------------------------------------


def test_roll_grows_with_sea_state_at_1m_and_hardly_at_200m_fc220():
    states = range(0, 6)
    waves = [sea_state_wave_height_m(s) for s in states]
    low = [float(_sigma(FC220, 5.0, 1.0, L).roll_sigma_rad) for L in waves]
    high = [float(_sigma(FC220, 5.0, 200.0, L).roll_sigma_rad) for L in waves]
    assert all(b > a for a, b in zip(low[1:], low[2:], strict=False))
    assert low[4] > 2.0 * low[0]  # sea state 4 at 1 m: waves twice the pixel
    h_star = float(threshold_height(2.5, 4.62 / 3000, 5.0))
    # 200 m is 46 h*: roll^2 = m_pix^2 (1 + (h*/h) x alpha share), so the excess stays under h* / (2 h) = 1.1 %
    assert high[4] / high[0] - 1.0 <= h_star / (2 * 200.0) * (1 + 1e-9)
    assert high[4] / high[0] - 1.0 < 0.012
    assert _sigma(FC220, 5.0, 1.0, 2.5).roll_limited_by == "waves"
    assert _sigma(FC220, 5.0, 200.0, 2.5).roll_limited_by == "pixel"


@pytest.mark.parametrize("convention", ["geometric", "paper"])
def test_pixel_limited_roll_is_eq3_with_the_convention_default_errors(convention):
    """No waves: roll is eq. (3) with one pixel each and eq. (14)'s distance of the convention."""
    w, h, n_p, n_rows = FC220
    beta = 5 * DEG
    distance = "paper" if convention == "paper" else "geometric"
    # the edge point of a horizon through the centre, seen from the projection centre: (w/2) tan(beta) along
    # an edge whose mid-point lies sqrt(f^2 + w^2/4) away ("geometric"; the paper's distance ignores it)
    alpha = math.atan((w / 2) * math.tan(beta) / math.hypot(5.0, w / 2))
    errors = default_input_errors(w, n_p, h / n_rows, w, 5.0, distance, alpha_rad=alpha)
    expected = slope_mean_error(beta, w, 5.0, errors, convention)
    p = _sigma(FC220, 5.0, 50.0, 0.0, roll_rad=beta, convention=convention)
    assert float(p.roll_sigma_rad) == pytest.approx(float(expected.total), rel=1e-14)
    assert float(p.roll_components["waves"]) == 0.0


@pytest.mark.parametrize("h_over_h_star", [10.0, 100.0, 1e4])
def test_roll_tends_to_the_pixel_limited_m_beta_well_above_h_star(h_over_h_star):
    l, f, wave = 4.62 / 3000, 5.0, 0.5
    h = h_over_h_star * float(threshold_height(wave, l, f))
    pixel_only = float(_sigma(FC220, f, h, 0.0).roll_sigma_rad)
    roll = float(_sigma(FC220, f, h, wave).roll_sigma_rad)
    assert 0.0 < roll / pixel_only - 1.0 <= 0.5 / h_over_h_star * (1 + 1e-9)


def test_max_combination_is_the_papers_real_resolution():
    """'max': above h* the pixel alone (r_beta), below it the waves alone, the alpha terms scaled by
    c_beta / r_beta (Figure 15). m_f = m_w = 0 to isolate the alpha terms."""
    l, f, wave = 4.62 / 3000, 5.0, 2.5
    h_star = float(threshold_height(wave, l, f))
    pixel_only = float(_sigma(FC220, f, 10.0, 0.0, combination="max", m_f_mm=0.0, m_w_mm=0.0).roll_sigma_rad)
    above = float(_sigma(FC220, f, 2 * h_star, wave, combination="max", m_f_mm=0.0, m_w_mm=0.0).roll_sigma_rad)
    assert above == pytest.approx(pixel_only, rel=1e-14)
    h = 0.25 * h_star
    below = _sigma(FC220, f, h, wave, combination="max", m_f_mm=0.0, m_w_mm=0.0)
    ratio = float(wave_resolution(h, wave, field_of_view(6.16, f)) / np.arctan(slope_resolution(l, 6.16, f)))
    assert float(below.roll_sigma_rad) / pixel_only == pytest.approx(ratio, rel=1e-6)
    assert below.roll_limited_by == "waves" and float(below.roll_components["pixel"]) == 0.0


@pytest.mark.parametrize(
    "field", [None, fb.FieldTerms(), fb.FieldTerms(detector="two_point")], ids=["paper", "line_fit", "two_point"]
)
def test_components_add_in_quadrature_and_name_the_largest(field):
    factors = op.PAPER_FACTORS if field is None else op.FACTORS
    for h in (5.5, 20.0, 120.0):  # above twice the 2.5 m waves
        for rig in op.RIGS:
            p = _sigma(
                MAVIC3E, 12.3, h, 2.5, roll_rad=3 * DEG, pitch_slope_rad=2 * DEG, rig=rig, rotation_rad=20 * DEG, field=field
            )
            for total, parts, limited in (
                (p.roll_sigma_rad, p.roll_components, p.roll_limited_by),
                (p.pitch_sigma_rad, p.pitch_components, p.pitch_limited_by),
            ):
                assert set(parts) <= set(factors) and set(op.PAPER_FACTORS) - {"refraction", "height"} <= set(parts)
                assert math.sqrt(sum(float(v) ** 2 for v in parts.values())) == pytest.approx(float(total), rel=1e-12)
                assert limited == max(parts, key=lambda n: float(parts[n]))


def test_rotated_roll_without_waves_is_the_generalised_eq3():
    w, h, n_p, n_rows = MAVIC3E
    for psi in (10 * DEG, 36.9 * DEG, 70 * DEG):
        p = _sigma(MAVIC3E, 12.3, 100.0, 0.0, roll_rad=4 * DEG, rotation_rad=psi)
        expected = rotated_slope_mean_error(4 * DEG, w, h, n_p, n_rows, 12.3, psi)
        assert float(p.roll_sigma_rad) == pytest.approx(float(expected.total), rel=1e-14)


def test_dual_rig_pitch_is_the_side_cameras_slope_and_carries_no_dip():
    p = _sigma(FC220, 5.0, 30.0, 1.25, roll_rad=2 * DEG, pitch_slope_rad=2 * DEG, rig="dual")
    assert float(p.pitch_sigma_rad) == pytest.approx(float(p.roll_sigma_rad), rel=1e-14)
    assert float(p.pitch_components["refraction"]) == float(p.pitch_components["height"]) == 0.0


# --- pitch, one forward camera ----------------------------------------------------------------------


@pytest.mark.parametrize("model", earth.DIP_MODELS)
@pytest.mark.parametrize("height_m", [2.5, 120.0])
def test_pitch_dip_terms_are_finite_differences_of_the_dip_times_the_sigmas(model, height_m):
    k, sk, sh = 0.16, 0.05, 0.3
    p = _sigma(MAVIC3E, 12.3, height_m, 1.0, refraction_k=k, refraction_k_sigma=sk, height_sigma_m=sh, dip_model=model)

    def dip(h, kk):
        # the sensitivity is physics: the effective-radius dip, whichever model draws the dip shown
        r = earth.EARTH_RADIUS_M / (1.0 - kk)
        return math.atan(math.sqrt(h * (2.0 * r + h)) / r)  # acos(r / (r + h)), without its cancellation

    d_dk = (dip(height_m, k + 1e-6) - dip(height_m, k - 1e-6)) / 2e-6
    d_dh = (dip(height_m * (1 + 1e-6), k) - dip(height_m * (1 - 1e-6), k)) / (2e-6 * height_m)
    assert float(p.pitch_components["refraction"]) == pytest.approx(abs(d_dk) * sk, rel=1e-5)
    assert float(p.pitch_components["height"]) == pytest.approx(abs(d_dh) * sh, rel=1e-5)


def test_pitch_hand_worked_mavic3e_120m():
    """l = 13 / 3956 = 3.2862e-3 mm, f = 12.3 mm: one edge pixel is 2.6717e-4 rad; the line's centre from two
    independent edge points is 1/sqrt(2) of it, 1.8892e-4 rad = 0.01082 deg (cos^2 of the 0.32 deg dip is
    1 - 3e-5). Dip 120 m, k = 0.16: sqrt(2 h (1 - k) / R) = 5.6222e-3 rad; d dip / dk = -dip / (2 (1 - k)), so
    sigma_k = 0.08 gives 2.677e-4 rad = 0.01534 deg; sigma_h = 0.5 m gives dip / (2 h) x 0.5 = 1.171e-5 rad."""
    p = _sigma(MAVIC3E, 12.3, 120.0, 2.5)
    assert math.degrees(float(p.pitch_components["pixel"])) == pytest.approx(0.01082, abs=5e-5)
    assert float(p.pitch_components["refraction"]) == pytest.approx(2.677e-4, rel=2e-3)
    assert float(p.pitch_components["height"]) == pytest.approx(1.171e-5, rel=2e-3)
    assert p.pitch_limited_by == "refraction"


def test_what_limits_pitch_for_a_mavic3e_at_120m_and_at_2m_in_sea_state_4():
    high = _sigma(MAVIC3E, 12.3, 120.0, sea_state_wave_height_m(4))
    low = _sigma(MAVIC3E, 12.3, 2.0, sea_state_wave_height_m(4))
    assert high.pitch_limited_by == "refraction"
    assert low.pitch_limited_by == "waves"
    assert low.roll_limited_by == "waves" and high.roll_limited_by == "pixel"
    # at 2 m the waves are 1.70 px: 12.3 x 2.5 / 5 511 m = 5.58e-3 mm against l = 3.29e-3 mm
    assert float(low.edge_waves_mm / low.edge_pixel_mm) == pytest.approx(1.698, abs=0.005)


@pytest.mark.parametrize(
    ("height_m", "wave_m", "roll_deg", "pitch_deg", "rho", "sigma_h"),
    [
        (120.0, 2.5, 2.0, 3.0, 0.0, 0.5),
        (20.0, 1.25, -5.0, -4.0, 0.4, 0.5),
        (2.0, 2.5, 1.0, 8.0, 0.0, 0.1),
        (60.0, 1.25, 25.0, 0.0, 0.0, 0.5),
    ],
)
def test_single_rig_pitch_matches_a_monte_carlo_of_the_measurement(height_m, wave_m, roll_deg, pitch_deg, rho, sigma_h):
    """Draw k, h, f and both edge points' errors; image the horizon of the drawn dip at the true pitch; fit the
    line through the two edge points; recover pitch = atan(d / f_hat) - dip(k0, h0). Tolerance 1 %: 4e5 draws
    estimate a standard deviation to 0.11 %, and the dip's curvature in k and h adds well under 0.5 %."""
    w, hs, n_p, n_rows = MAVIC3E
    f, k0, sk, samples = 12.3, 0.16, 0.08, 400_000
    rng = np.random.default_rng(5)
    beta, pitch = roll_deg * DEG, pitch_deg * DEG
    l = hs / n_rows
    k = k0 + sk * rng.standard_normal(samples)
    h = height_m + sigma_h * rng.standard_normal(samples)
    r_eff = earth.EARTH_RADIUS_M / (1.0 - k)
    dip_true = np.arccos(r_eff / (r_eff + h))
    r0 = earth.EARTH_RADIUS_M / (1.0 - k0)
    dip_assumed = math.acos(r0 / (r0 + height_m))
    wave_image = f * wave_m / math.sqrt(2.0 * earth.EARTH_RADIUS_M * height_m / (1.0 - k0))
    along = math.hypot(l, wave_image / math.cos(beta))  # one edge point, along the side edge
    cov = along**2 * np.array([[1.0, -rho], [-rho, 1.0]])
    errors = rng.multivariate_normal([0.0, 0.0], cov, size=samples)
    offset = f * np.tan(pitch + dip_true)  # the line's distance from the image centre
    y_left = offset / math.cos(beta) - (w / 2) * math.tan(beta) + errors[:, 0]
    y_right = offset / math.cos(beta) + (w / 2) * math.tan(beta) + errors[:, 1]
    slope = np.arctan2(y_right - y_left, w)
    distance = 0.5 * (y_left + y_right) * np.cos(slope)
    f_hat = f + l * rng.standard_normal(samples)
    recovered = np.arctan(distance / f_hat) - dip_assumed
    p = _sigma(
        MAVIC3E,
        f,
        height_m,
        wave_m,
        roll_rad=beta,
        pitch_slope_rad=pitch,
        alpha_correlation=rho,
        refraction_k_sigma=sk,
        height_sigma_m=sigma_h,
    )
    assert float(np.std(recovered - pitch, ddof=1)) == pytest.approx(float(p.pitch_sigma_rad), rel=0.01)


# --- the requirement grid ---------------------------------------------------------------------------


def test_requirement_grid_is_the_pointwise_operating_point():
    heights = np.geomspace(1.0, 300.0, 7)
    focals = np.array([12.3, 24.0, 50.0])
    rotations = np.radians([0.0, 20.0, 36.9])
    grid = op.requirement_grid(*MAVIC3E, heights, focals, rotations, 1.25, roll_rad=2 * DEG, rig="single")
    assert grid.point.roll_sigma_rad.shape == grid.point.pitch_sigma_rad.shape == (7, 3, 3)
    assert grid.point.pitch_limited_by.shape == (7, 3, 3)
    for i, h in enumerate(heights):
        for j, f in enumerate(focals):
            for n, psi in enumerate(rotations):
                one = _sigma(MAVIC3E, f, h, 1.25, roll_rad=2 * DEG, rotation_rad=psi)
                assert grid.point.roll_sigma_rad[i, j, n] == pytest.approx(float(one.roll_sigma_rad), rel=1e-14)
                assert grid.point.pitch_sigma_rad[i, j, n] == pytest.approx(float(one.pitch_sigma_rad), rel=1e-14)
                assert grid.point.pitch_limited_by[i, j, n] == one.pitch_limited_by


def test_unknown_rig_and_combination_are_refused():
    with pytest.raises(ValueError, match="rig"):
        _sigma(FC220, 5.0, 10.0, 1.0, rig="triple")
    with pytest.raises(ValueError, match="combination"):
        _sigma(FC220, 5.0, 10.0, 1.0, combination="sum")


@pytest.mark.parametrize("rig", op.RIGS)
@pytest.mark.parametrize(
    "field", [None, fb.FieldTerms(), fb.FieldTerms(detector="two_point")], ids=["paper", "line_fit", "two_point"]
)
def test_sigma_totals_are_the_full_computation_bit_for_bit(rig, field):
    """The grid's sigma-only path: the same roll and pitch sigma, to the last bit, over heights x f x rotations."""
    args = (
        6.4,
        4.8,
        1280,
        960,
        np.array([[4.0], [9.0]]),
        np.radians([0.0, 17.0, 36.87]),
        np.geomspace(2.0, 300.0, 7)[:, None, None],
    )
    options = dict(roll_rad=np.radians(3.0), pitch_slope_rad=np.radians(-2.0), rig=rig, alpha_correlation=0.3, field=field)
    full = op.roll_pitch_sigma(*args, 0.4, **options)
    roll, pitch = op.roll_pitch_sigma_totals(*args, wave_height_m=0.4, **options)
    assert roll.shape == pitch.shape == (7, 2, 3)
    assert np.array_equal(roll, full.roll_sigma_rad) and np.array_equal(pitch, full.pitch_sigma_rad)
    assert np.all(roll > 0) and np.all(pitch > 0)
