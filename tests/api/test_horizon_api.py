"""The horizon API /api/v1/horizon/*, its JSON twin and page headers: numbers, and every kind of bad input."""

import math
from urllib.parse import urlencode

import pytest

API = "/api/v1/horizon"

# DJI FC220 typed in by hand: must give the same numbers as the catalog id (Naus 2019 Table 1).
FC220_INLINE = {
    "name": "My FC220",
    "sensor_width_mm": 6.16,
    "sensor_height_mm": 4.62,
    "image_width_px": 4000,
    "image_height_px": 3000,
    "focal_length_mm": 5.0,
}
R_EARTH, K = 6_378_000.0, 0.16


def _ok(client, endpoint: str, body: dict) -> dict:
    # the whole plan with its plots (a REST client gets them only when it asks: include=plots)
    r = client.post(f"{API}/{endpoint}" + ("?include=plots" if endpoint == "analysis" else ""), json=body)
    assert r.status_code == 200, r.text
    return r.json()


# --- happy paths ---------------------------------------------------------------------------------


def test_resolution_reproduces_table2_fc220(client):
    out = _ok(client, "resolution", {"camera": "dji-fc220"})
    assert out["r_beta_deg"] == pytest.approx(0.0168, abs=0.00005)  # Naus 2019 Table 2
    assert out["fov_h_deg"] == pytest.approx(63.27, abs=0.005)
    assert out["pixel_size_um"] == pytest.approx(1.54)
    assert out["chord_width_mm"] == pytest.approx(6.16)


def test_resolution_zoom_and_rotation(client):
    out = _ok(client, "resolution", {"camera": "dji-fc350", "focal_length_mm": 4})
    assert out["fov_h_deg"] == pytest.approx(75.19, abs=0.005)  # Naus 2019 Table 2
    diagonal = math.degrees(math.atan2(4.62, 6.16))
    rotated = _ok(client, "resolution", {"camera": "dji-fc350", "rotation_deg": diagonal})
    assert rotated["chord_width_mm"] == pytest.approx(math.hypot(6.16, 4.62))
    unrotated = _ok(client, "resolution", {"camera": "dji-fc350"})
    assert rotated["r_beta_deg"] < unrotated["r_beta_deg"]  # a longer chord resolves a finer slope
    assert unrotated["focal_length_mm"] == 14.0  # a zoom lens defaults to its longest focal length


def test_threshold_height_fc350_14mm_wave_2m(client):
    out = _ok(client, "threshold-height", {"camera": "dji-fc350", "focal_length_mm": 14, "wave_height_m": 2})
    assert out["threshold_height_m"] == pytest.approx(21.7, abs=0.1)  # Naus 2019 Table 3
    # at that height one pixel covers exactly the wave: d* = L f / l
    assert out["threshold_distance_m"] == pytest.approx(2.0 * 14.0 / (4.62 / 3000), rel=1e-9)
    assert out["r_beta_deg"] == pytest.approx(0.0147, abs=0.00005)


def test_sagitta_with_a_camera(client):
    # the paper's construction, eqs. (6) and (11): the refracted distance on the true Earth
    out = _ok(client, "sagitta", {"height_m": 200, "camera": "dji-fc220", "dip_model": "paper"})
    d = math.sqrt(2 * R_EARTH * 200) / math.sqrt(1 - K)
    h_r = d * R_EARTH / (200 + R_EARTH)
    assert out["horizon_distance_m"] == pytest.approx(d, rel=1e-12)
    assert out["horizon_circle_radius_m"] == pytest.approx(h_r, rel=1e-12)
    assert out["sagitta_m"] == pytest.approx(h_r * (1 - math.cos(math.radians(63.266) / 2)), rel=1e-4)
    assert out["fov_h_deg"] == pytest.approx(63.27, abs=0.005)
    assert 3.0 < out["sagitta_px"] < 6.0
    # the consistent model: the tangent cone of the Earth of radius R/(1-k); its dip is the sextant's,
    # sqrt(2 h (1-k) / R) to first order, and both the dip and the sagitta are smaller by about sqrt(1-k)
    cone = _ok(client, "sagitta", {"height_m": 200, "camera": "dji-fc220"})
    assert cone["dip_model"] == "effective_radius"
    assert math.radians(cone["dip_deg"]) == pytest.approx(math.sqrt(2 * 200 * (1 - K) / R_EARTH), rel=1e-4)
    assert cone["sagitta_px"] / out["sagitta_px"] == pytest.approx(math.sqrt(1 - K), rel=0.01)


def test_sagitta_with_fov_and_width_equals_camera(client):
    by_camera = _ok(client, "sagitta", {"height_m": 200, "camera": "dji-fc220"})
    by_fov = _ok(client, "sagitta", {"height_m": 200, "fov_h_deg": by_camera["fov_h_deg"], "image_width_px": 4000})
    assert by_fov["sagitta_px"] == pytest.approx(by_camera["sagitta_px"], rel=1e-12)
    wider = _ok(client, "sagitta", {"height_m": 200, "fov_h_deg": 120, "image_width_px": 4000})
    assert wider["sagitta_px"] > by_fov["sagitta_px"]


def test_mean_error_figure16_fc220(client):
    body = {"camera": "dji-fc220", "beta_deg": 0, "alpha_convention": "paper", "alpha_correlation": 1}
    out = _ok(client, "mean-error", body)
    assert out["m_beta_deg"] == pytest.approx(0.021, abs=0.0005)  # Naus 2019 Figure 16, NOTES.md
    assert sum(out["contribution_pct"].values()) == pytest.approx(100.0)
    assert out["input_errors"]["m_f_mm"] == pytest.approx(4.62 / 3000)  # eq. (13)-(14) defaults
    assert out["input_errors"]["m_w_mm"] == pytest.approx(6.16 / 4000)
    assert out["input_errors"]["m_alpha_rad"] == pytest.approx(math.atan((4.62 / 3000) / math.hypot(6.16, 5.0)))
    independent = _ok(client, "mean-error", {**body, "alpha_correlation": 0})
    assert out["m_beta_deg"] / independent["m_beta_deg"] == pytest.approx(math.sqrt(2), rel=1e-9)


def test_mean_error_conventions(client):
    paper = _ok(client, "mean-error", {"camera": "dji-fc350", "beta_deg": 15, "alpha_convention": "paper"})
    geometric = _ok(client, "mean-error", {"camera": "dji-fc350", "beta_deg": 15})
    assert paper["alpha_deg"] == pytest.approx(15.0)
    t = 6.16 * math.tan(math.radians(15)) / math.sqrt(6.16**2 + 4 * 14.0**2)
    assert geometric["alpha_deg"] == pytest.approx(math.degrees(math.atan(t)))


def test_monte_carlo_agrees_with_eq3(client):
    body = {"camera": "sony-ilce-7rm2", "beta_deg": 10, "samples": 200_000, "seed": 3}
    out = _ok(client, "monte-carlo", body)
    assert out["samples"] == 200_000 and out["seed"] == 3
    assert out["m_beta_deg"] == pytest.approx(out["analytic_m_beta_deg"], rel=0.02)
    assert out["analytic_m_beta_deg"] == _ok(client, "mean-error", {"camera": "sony-ilce-7rm2", "beta_deg": 10})["m_beta_deg"]
    assert _ok(client, "monte-carlo", body)["m_beta_deg"] == out["m_beta_deg"]  # seeded: reproducible


def test_analysis_default_plan(client):
    out = _ok(client, "analysis", {})
    sm = out["summary"]
    assert out["camera"]["camera_id"] == "dji-fc350" and out["camera"]["focal_length_mm"] == 14.0
    assert sm["fov_h_deg"] == pytest.approx(24.81, abs=0.005)  # Naus 2019 Table 2
    assert sm["r_beta_deg"] == pytest.approx(0.0147, abs=0.00005)
    # sea state 4 (upper bound 2.5 m): threshold height scales with the wave height squared from 21.77 m at 2 m
    assert sm["wave_height_m"] == 2.5
    assert sm["threshold_height_m"] == pytest.approx(21.769 * (2.5 / 2.0) ** 2, rel=1e-3)
    assert sm["monte_carlo_m_beta_deg"] == pytest.approx(sm["m_beta_deg"], rel=0.05)
    assert sm["diagonal_rotation_deg"] == pytest.approx(math.degrees(math.atan2(4.62, 6.16)))
    # the advice rests on a slope measured in pixel coordinates (NOTES.md section 4): over slopes of +-15 deg its
    # best rotation lies just past the diagonal, about 27 % below unrotated, and is the brute-force minimum of the
    # RMS of that slope's error, cos^2(phi) l / W across the side edges and sin^2(phi) l / H past the corner
    # (before, it pinned eq. (3)'s best rotation, short of the diagonal)
    psi = sm["recommended_rotation_deg"]
    assert sm["diagonal_rotation_deg"] < psi < 39 and 26 < sm["rotation_gain_pct"] < 28.5
    assert "pixel coordinates" in sm["rotation_advice"] and "eq. (3)" in sm["rotation_advice"]

    def rms(psi_deg):
        phi = [math.radians(psi_deg + b / 10) for b in range(-150, 151)]
        e = [math.cos(p) ** 2 / 6.16 if abs(math.tan(p)) <= 4.62 / 6.16 else math.sin(p) ** 2 / 4.62 for p in phi]
        return math.sqrt(sum(x * x for x in e) / len(e))

    assert rms(psi) < rms(psi - 3) and rms(psi) < rms(psi + 3) and rms(psi) < rms(sm["diagonal_rotation_deg"])
    assert sm["rotation_gain_pct"] == pytest.approx(100 * (1 - rms(psi) / rms(0)), abs=0.25)  # the page's RMS: 61 slopes
    assert len(out["plots"]) >= 10
    assert all(p["id"] for p in out["plots"])


def test_analysis_wave_height_overrides_sea_state(client):
    out = _ok(client, "analysis", {"camera": "dji-fc550raw", "wave_height_m": 2.0})
    assert out["sea_state"]["douglas"] is None
    assert out["summary"]["threshold_height_m"] == pytest.approx(4.2, abs=0.05)  # Naus 2019 Table 3


# --- an inline camera works wherever a catalog id does ------------------------------------------

ENDPOINT_BODIES = {
    "resolution": {},
    "threshold-height": {"wave_height_m": 1.5},
    "sagitta": {"height_m": 50},
    "mean-error": {"beta_deg": 7},
    "monte-carlo": {"beta_deg": 7, "samples": 5_000},
    "analysis": {"height_points": 50, "beta_points": 20},
}


@pytest.mark.parametrize("endpoint", list(ENDPOINT_BODIES))
def test_inline_camera_gives_the_catalog_numbers(client, endpoint):
    by_id = _ok(client, endpoint, {**ENDPOINT_BODIES[endpoint], "camera": "dji-fc220"})
    inline = _ok(client, endpoint, {**ENDPOINT_BODIES[endpoint], "camera": FC220_INLINE})
    if endpoint == "analysis":
        assert inline["camera"]["name"] == "My FC220" and inline["camera"]["camera_id"] is None
        by_id, inline = by_id["summary"], inline["summary"]
    for key, value in by_id.items():
        if isinstance(value, float):
            assert inline[key] == pytest.approx(value, rel=1e-12), key


# --- bad input: 422 naming the field and its bound ------------------------------------------------


def _error(client, endpoint: str, body: dict) -> list[dict]:
    # the whole plan with its plots (a REST client gets them only when it asks: include=plots)
    r = client.post(f"{API}/{endpoint}" + ("?include=plots" if endpoint == "analysis" else ""), json=body)
    assert r.status_code == 422, r.text
    return r.json()["detail"]


def _assert_names(detail: list[dict], field: str, *words: str):
    hits = [d for d in detail if field in map(str, d["loc"])]
    assert hits, detail
    assert any(all(w in d["msg"] for w in words) for d in hits), hits


@pytest.mark.parametrize("endpoint", ["mean-error", "monte-carlo"])
@pytest.mark.parametrize("raw", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_numbers_are_refused(client, endpoint, raw):
    r = client.post(
        f"{API}/{endpoint}",
        content='{"camera":"dji-fc220","beta_deg":%s}' % raw,
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 422
    _assert_names(r.json()["detail"], "beta_deg", "finite")


def test_nan_in_an_inline_camera_is_refused(client):
    r = client.post(
        f"{API}/resolution",
        content='{"camera":{"sensor_width_mm":NaN,"sensor_height_mm":4.62,"image_width_px":4000,'
        '"image_height_px":3000,"focal_length_mm":5}}',
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 422
    _assert_names(r.json()["detail"], "sensor_width_mm", "finite")


@pytest.mark.parametrize(
    ("endpoint", "body", "field", "words"),
    [
        ("sagitta", {"height_m": 20_000, "camera": "dji-fc220"}, "height_m", ("10000",)),
        ("sagitta", {"height_m": -5, "camera": "dji-fc220"}, "height_m", ("greater than",)),
        ("sagitta", {"height_m": 0, "camera": "dji-fc220"}, "height_m", ("greater than",)),
        ("analysis", {"height_max_m": 10_001}, "height_max_m", ("10000",)),
        ("analysis", {"reference_height_m": 1e6}, "reference_height_m", ("10000",)),
        ("mean-error", {"camera": "dji-fc220", "beta_deg": 45.5}, "beta_deg", ("45",)),
        ("mean-error", {"camera": "dji-fc220", "beta_deg": -46}, "beta_deg", ("-45",)),
        ("analysis", {"beta_deg": 90}, "beta_deg", ("45",)),
        ("threshold-height", {"camera": "dji-fc220", "wave_height_m": -1}, "wave_height_m", ("0",)),
        # the top of the Douglas scale, "over 14 m"
        ("threshold-height", {"camera": "dji-fc220", "wave_height_m": 15}, "wave_height_m", ("14",)),
        ("resolution", {"camera": "dji-fc220", "focal_length_mm": 0}, "focal_length_mm", ("greater than",)),
        ("resolution", {"camera": "dji-fc220", "focal_length_mm": -3}, "focal_length_mm", ("greater than",)),
        ("resolution", {"camera": "dji-fc220", "rotation_deg": 91}, "rotation_deg", ("90",)),
        ("mean-error", {"camera": "dji-fc220", "beta_deg": 5, "alpha_correlation": 1.5}, "alpha_correlation", ("1",)),
        ("mean-error", {"camera": "dji-fc220", "beta_deg": 5, "m_f_mm": -0.1}, "m_f_mm", ("0",)),
        (
            "mean-error",
            {"camera": "dji-fc220", "beta_deg": 5, "alpha_convention": "other"},
            "alpha_convention",
            ("geometric", "paper"),
        ),
        ("monte-carlo", {"camera": "dji-fc220", "beta_deg": 5, "samples": 1_000_001}, "samples", ("1000000",)),
        ("monte-carlo", {"camera": "dji-fc220", "beta_deg": 5, "samples": 10}, "samples", ("100",)),
        ("analysis", {"height_points": 5_001}, "height_points", ("5000",)),
        ("analysis", {"beta_points": 10**6}, "beta_points", ("2000",)),
        ("analysis", {"sea_state": 12}, "sea_state", ("9",)),
        ("analysis", {"refraction_k": 0.9}, "refraction_k", ("0.5",)),
        ("analysis", {"earth_radius_m": 1}, "earth_radius_m", ("6300000",)),
        ("sagitta", {"height_m": 10, "fov_h_deg": 200, "image_width_px": 4000}, "fov_h_deg", ("less than",)),
        ("sagitta", {"height_m": 10, "fov_h_deg": 60, "image_width_px": 2}, "image_width_px", ("16",)),
        ("resolution", {"camera": "dji-fc220", "foo": 1}, "foo", ("Extra",)),
        ("analysis", {"camera": "dji-fc220", "unknown_option": True}, "unknown_option", ("Extra",)),
        ("resolution", {"camera": "DJI FC220"}, "camera", ("pattern",)),
        ("resolution", {}, "camera", ("required",)),
    ],
)
def test_bad_input_is_a_422_naming_field_and_bound(client, endpoint, body, field, words):
    _assert_names(_error(client, endpoint, body), field, *words)


@pytest.mark.parametrize(
    ("field", "value", "words"),
    [
        ("sensor_width_mm", -1.0, ("greater than",)),
        ("sensor_width_mm", 0.0, ("greater than",)),
        ("sensor_height_mm", 500.0, ("100",)),
        ("image_width_px", 4, ("16",)),
        ("focal_length_mm", 0.0, ("greater than",)),
        ("aperture_mm", -2.0, ("greater than",)),
        ("colour", "red", ("Extra",)),
    ],
)
def test_bad_inline_camera_names_the_camera_field(client, field, value, words):
    detail = _error(client, "resolution", {"camera": {**FC220_INLINE, field: value}})
    _assert_names(detail, field, *words)
    assert all(d["loc"][:2] == ["body", "camera"] for d in detail)


def test_unknown_camera_is_a_422_on_camera(client):
    for endpoint, extra in ENDPOINT_BODIES.items():
        detail = _error(client, endpoint, {**extra, "camera": "no-such-camera"})
        assert detail[0]["loc"] == ["body", "camera"]
        assert "unknown camera" in detail[0]["msg"] and "no-such-camera" in detail[0]["msg"]


@pytest.mark.parametrize("focal", [20.0, 3.9, 14.01])
def test_zoom_out_of_range_names_the_range(client, focal):
    detail = _error(client, "resolution", {"camera": "dji-fc350", "focal_length_mm": focal})
    assert detail[0]["loc"] == ["body", "focal_length_mm"]
    assert "4-14 mm" in detail[0]["msg"]


def test_zoom_out_of_range_on_every_endpoint(client):
    for endpoint, extra in ENDPOINT_BODIES.items():
        detail = _error(client, endpoint, {**extra, "camera": "dji-fc350", "focal_length_mm": 20})
        assert detail[0]["loc"] == ["body", "focal_length_mm"], endpoint


def test_sagitta_needs_a_camera_or_a_fov(client):
    _assert_names(_error(client, "sagitta", {"height_m": 100}), "body", "camera", "fov_h_deg")
    _assert_names(_error(client, "sagitta", {"height_m": 100, "fov_h_deg": 60}), "body", "image_width_px")
    both = {"height_m": 100, "camera": "dji-fc220", "fov_h_deg": 60, "image_width_px": 4000}
    _assert_names(_error(client, "sagitta", both), "body", "not both")


def test_analysis_height_range_must_be_increasing(client):
    _assert_names(_error(client, "analysis", {"height_min_m": 50, "height_max_m": 20}), "body", "height_max_m")


def test_body_that_is_not_json_is_refused(client):
    r = client.post(f"{API}/resolution", content="camera=dji-fc220", headers={"content-type": "application/json"})
    assert r.status_code == 422


# --- JSON twin, page and fragment --------------------------------------------------------------

PLAN = {"camera": "dji-fc220", "beta_deg": 7.5, "sea_state": 3, "height_max_m": 150, "alpha_correlation": 0.5}


def test_json_twin_equals_post_analysis(client):
    twin = client.get("/horizon.json?" + urlencode({**PLAN, "include": "plots"}))
    assert twin.status_code == 200
    posted = _ok(client, "analysis", PLAN)
    assert twin.json()["summary"] == posted["summary"]
    assert twin.json()["mean_error"] == posted["mean_error"]
    assert twin.json() == posted
    assert posted["summary"]["fov_h_deg"] == pytest.approx(63.27, abs=0.005)
    link = twin.headers["link"]
    assert 'rel="alternate"' in link and link.startswith("</horizon?") and "beta_deg=7.5" in link


def test_json_twin_without_plots_equals_the_api_without_plots(client):
    plan = {**PLAN, "beta_deg": 6.35}  # a slope no other test asks for: computed here without its plots
    twin = client.get("/horizon.json?" + urlencode(plan))
    assert twin.status_code == 200
    posted = client.post(f"{API}/analysis", json=plan).json()
    assert twin.json() == posted
    assert posted["plots"] == [] and posted["mean_error"]["m_beta_deg"] > 0
    whole = _ok(client, "analysis", plan)
    assert whole["plots"]
    assert {**whole, "plots": []} == posted


def test_json_twin_with_a_bad_plan_is_a_422(client):
    r = client.get("/horizon.json?height_max_m=20000")
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"] == ["query", "height_max_m"]
    assert "10000" in r.json()["detail"][0]["msg"]


def test_page_links_to_its_json_twin(client):
    r = client.get("/horizon?" + urlencode(PLAN), headers={"accept": "text/html"})
    assert r.status_code == 200
    link = r.headers["link"]
    assert link.startswith("</horizon.json?") and 'rel="alternate"' in link and "application/json" in link
    assert "camera=dji-fc220" in link


def test_results_fragment_with_a_bad_height_keeps_the_old_results(client):
    r = client.get("/horizon/results?height_max_m=20000", headers={"hx-request": "true"})
    assert r.status_code == 200
    assert r.headers["hx-reswap"] == "none"
    assert "hx-replace-url" not in r.headers
    span = r.text.split('id="err-height_max_m"', 1)[1].split("</span>", 1)[0]
    assert "10000" in span


def test_results_fragment_with_a_good_plan_replaces_the_url(client):
    r = client.get("/horizon/results?" + urlencode(PLAN), headers={"hx-request": "true"})
    assert r.status_code == 200
    assert r.headers["hx-replace-url"].startswith("/horizon?")
    assert "hx-reswap" not in r.headers


# --- security headers --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("method", "url", "body"),
    [
        ("post", f"{API}/resolution", {"camera": "dji-fc220"}),
        ("post", f"{API}/resolution", {"camera": "nope"}),
        ("get", "/horizon", None),
        ("get", "/horizon.json", None),
        ("get", "/api/v1/cameras/nope", None),
    ],
)
def test_security_headers_on_every_response(client, method, url, body):
    r = client.post(url, json=body) if method == "post" else client.get(url)
    csp = r.headers["content-security-policy"]
    assert "script-src 'self'" in csp and "unsafe-eval" not in csp
    assert "'unsafe-inline'" not in csp.split("script-src", 1)[1].split(";", 1)[0]
    assert r.headers["x-content-type-options"] == "nosniff"


def test_rotated_camera_key_numbers_and_plots_agree(client):
    """With the matrix rotated the FOV, r_beta and sagitta are measured along the chord, once, in the
    service: the key numbers and the plotted 'this camera' curves end at the same values."""
    out = _ok(client, "analysis", {"camera": "dji-fc220", "rotation_deg": 30, "height_max_m": 200})
    sm = out["summary"]
    chord = min(6.16 / math.cos(math.radians(30)), 4.62 / math.sin(math.radians(30)))
    assert sm["fov_h_deg"] == pytest.approx(math.degrees(2 * math.atan(chord / (2 * 5.0))), rel=1e-12)
    plots = {p["id"]: p for p in out["plots"]}
    sagitta = plots["sagitta_px"]
    this_camera = next(s for s in sagitta["series"] if s["name"].startswith("this camera"))
    assert f"{sm['fov_h_deg']:.1f}°" in this_camera["name"]
    assert this_camera["values"][-1] == pytest.approx(sm["sagitta_px_at_max_height"], rel=1e-6)
    unrotated = _ok(client, "analysis", {"camera": "dji-fc220", "height_max_m": 200})["summary"]
    assert sm["fov_h_deg"] > unrotated["fov_h_deg"] and sm["sagitta_px_at_max_height"] != unrotated["sagitta_px_at_max_height"]


def test_the_focal_length_advice_says_so_when_the_lens_in_use_is_already_the_best(client):
    at_best = client.post("/api/v1/horizon/analysis", json={"camera": "dji-fc350"}).json()
    assert at_best["summary"]["focal_length_gain_pct"] < 0.05
    advice = next(r["text"] for r in at_best["recommendations"] if r["topic"] == "Focal length")
    assert "the 14 mm in use" in advice and "0.0%" not in advice
    page = client.get("/horizon?camera=dji-fc350").text
    assert "(the focal length in use)" in page and "(−0.0%)" not in page
