"""Roll and pitch sigma of the horizon method at one operating point: camera, height, sea state, rig.

One consistent model behind the planner's headline number. The horizon's two edge points are
located with an error that combines the pixel and the image of the waves on the horizon; roll is the
(rotated) eq. (3) of Naus et al. (2019) with that error; pitch comes either from the horizon's
vertical position and the dip (one forward camera) or from a side camera's slope (two cameras).

Sensor lengths in millimetres, distances in metres, angles in radians. Everything broadcasts over
height, focal length and rotation (and the other array arguments), so a whole requirement grid is
one call.
"""

import inspect
from dataclasses import dataclass

import numpy as np

from app.models import earth
from app.models import field_budget as fb
from app.models.horizon import horizon_chord, sagitta_px, threshold_height
from app.models.horizon_rotation import boundary_crossings, rotated_slope_mean_error
from app.models.uncertainty import Propagation, gauss_components, gauss_propagation, gauss_sigma

WAVE_COMBINATIONS = ("quadrature", "max")
"""How the pixel and the wave image combine into the edge-location error (:func:`edge_error_mm`)."""

RIGS = ("single", "dual")
""""single": one forward camera, roll from the horizon slope and pitch from its vertical position;
"dual": a forward and a side camera, roll and pitch both from slopes (Naus 2019, Figure 1)."""

PAPER_FACTORS = ("pixel", "waves", "focal_length", "refraction", "height")
"""Names of the components of the idealised roll and pitch sigma (eq. (3), the waves and the dip)."""

FACTORS = PAPER_FACTORS + fb.FIELD_FACTORS
"""Names of the components of the field roll and pitch sigma (:mod:`app.models.field_budget`)."""

VALID_HEIGHT_PER_WAVE = 2.0
"""A camera at or below this many wave heights sees crests, not the horizon, and f L_wave / d (which
holds for L_wave << h) no longer describes the edge: no plan or recommendation may sit there
(../shared/papers/NOTES.md section 4). [-]"""

REFRACTION_K_SIGMA = 0.08
"""Standard uncertainty of the refraction coefficient k over the sea, a planning default. [-]

What it rests on: over land at survey heights Gauss found k = 0.13 with an uncertainty of +-25 %
(+-0.03; Brunner, *Geodetic Refraction*, Springer 1984); close to a surface k swings far more:
Hirt, Guillaume, Wisbar, Buerki, Sternberg (2010), J. Geophys. Res. 115, D21102, measured k from -4
to +16 at 1.8 m above grass in summer, with 10-30 min fluctuations of amplitude 0.5-1.5. The horizon
ray grazes the sea at the tangent point, so it always crosses the marine surface layer, where
k = 503 p / T^2 (0.0343 + dT/dz) follows the air-sea temperature difference; the sea's small daily
temperature range keeps the swings smaller than over land, but observed dips of the sea horizon still
depart from the almanac's 1.76' sqrt(h) by up to a few arcminutes, more when the sea is warmer than
the air (Tschudin 2016, Applied Optics 55(12):3104, a reanalysis of over 1800 published dip
measurements over the sea). Half the Baltic mean, 0.08, moves the dip by +-4.8 %
(d ln(dip) / dk = -1 / (2 (1 - k))): +-0.27' at 10 m, +-0.9' at 120 m. It is a judgement between
Gauss's land figure and those extremes, not a measured statistic; use a site value where one exists.
"""

HEIGHT_SIGMA_M = 0.5
"""Standard uncertainty of the camera height above the mean sea surface, a planning default. [m]

The dip needs the height above the water, not above the take-off point: RTK GNSS with a geoid and a
tide model, or a measured mast height on a USV (changing with load and heave), gives 0.1-0.3 m; the
barometric height of a small UAV drifts by metres (raise it then). The dip's sensitivity is
dip / (2 h) per metre, so this matters only at low heights.
"""


def _combine(pixel, wave, combination):
    if combination == "quadrature":
        return np.hypot(pixel, wave)
    if combination == "max":
        return np.maximum(pixel, wave)
    raise ValueError(f"unknown wave combination {combination!r}; expected one of {WAVE_COMBINATIONS}")


def edge_error_mm(pixel_size_mm, focal_length_mm, wave_height_m, horizon_distance_m, combination="quadrature"):
    """Error of locating the horizon in the image: the pixel and the image of the waves on the horizon.

    Parameters
    ----------
    pixel_size_mm : array_like
        Pixel size l. [mm]
    focal_length_mm : array_like
        Focal length f. [mm]
    wave_height_m : array_like
        Wave height L_wave. [m]
    horizon_distance_m : array_like
        Distance d to the horizon (eq. (6)). [m]
    combination : {"quadrature", "max"}
        :data:`WAVE_COMBINATIONS`.

    Returns
    -------
    tuple of array_like
        (total, pixel part l, wave part f L_wave / d). [mm]

    Notes
    -----
    The waves raise and lower the sea's edge at the horizon by about their height; seen from the
    distance d it is imaged as f L_wave / d (eq. (4) turned round: one pixel covers l d / f). The
    two parts are equal at the threshold height h* (:func:`app.models.horizon.threshold_height`),
    where c_beta = r_beta, and the waves dominate below it.

    "quadrature" (default): sqrt(l^2 + (f L_wave / d)^2), the sum of independent standard
    uncertainties (JCGM 100:2008, the GUM, section 5.1.2): pixel quantisation and the wave profile on
    the horizon do not depend on each other. "max": max(l, f L_wave / d), the edge-error form of the
    paper's real resolution max(r_beta, c_beta) (Figure 15; c_beta / r_beta = f L_wave / (l d)), which
    ignores the smaller of the two.

    L_wave is the paper's wave height "L", the Douglas-scale height that c_beta uses (section 3.1.2;
    :mod:`app.models.sea_state`), i.e. the significant wave height by which the WMO sea-state code
    defines the states, not the spread of the highest crests (which would be larger). Like the paper,
    each of the two parts is taken as a one-sigma error of one edge point.
    """
    pixel = np.asarray(pixel_size_mm, dtype=float)
    wave = (
        np.asarray(focal_length_mm, dtype=float)
        * np.asarray(wave_height_m, dtype=float)
        / np.asarray(horizon_distance_m, dtype=float)
    )
    return _combine(pixel, wave, combination), pixel * np.ones_like(wave), wave * np.ones_like(pixel)


@dataclass(frozen=True)
class OperatingPoint:
    """Roll and pitch sigma at one operating point (arrays where the inputs are arrays)."""

    roll_sigma_rad: np.ndarray
    """1-sigma roll error. [rad]"""
    pitch_sigma_rad: np.ndarray
    """1-sigma pitch error. [rad]"""
    roll_components: dict[str, np.ndarray]
    """Roll sigma by factor (:data:`FACTORS`); they add in quadrature to the total. [rad]"""
    pitch_components: dict[str, np.ndarray]
    """Pitch sigma by factor (:data:`FACTORS`); they add in quadrature to the total. [rad]"""
    roll_contribution_pct: dict[str, np.ndarray]
    """Each roll component's share of the variance. [%]"""
    pitch_contribution_pct: dict[str, np.ndarray]
    """Each pitch component's share of the variance. [%]"""
    ideal_roll_sigma_rad: np.ndarray
    """The idealised roll sigma of the paper's model (two edge points, eq. (3), waves, no field terms). [rad]"""
    ideal_pitch_sigma_rad: np.ndarray
    """The idealised pitch sigma. [rad]"""
    roll_rate_rad_s: np.ndarray
    """RMS roll rate the time terms use (0 under the paper's budget). [rad/s]"""
    pitch_rate_rad_s: np.ndarray
    """RMS pitch rate the time terms use. [rad/s]"""
    roll_limited_by: str | np.ndarray
    """The largest roll component's name."""
    pitch_limited_by: str | np.ndarray
    """The largest pitch component's name."""
    horizon_distance_m: np.ndarray
    """Distance to the horizon, eq. (6). [m]"""
    dip_rad: np.ndarray
    """Dip of the horizon in the chosen dip model. [rad]"""
    edge_error_mm: np.ndarray
    """Edge-location error of a level horizon (:func:`edge_error_mm`). [mm]"""
    edge_pixel_mm: np.ndarray
    """Its pixel part l. [mm]"""
    edge_waves_mm: np.ndarray
    """Its wave part f L_wave / d. [mm]"""
    threshold_height_m: np.ndarray
    """h*, where the two parts are equal. [m]"""


def _limited_by(components: dict[str, np.ndarray]):
    names = list(components)
    if all(getattr(v, "ndim", 0) == 0 for v in components.values()):  # one operating point: nothing to stack
        return names[int(np.argmax([float(v) for v in components.values()]))]
    stacked = np.stack(np.broadcast_arrays(*components.values()))
    choice = np.asarray(names)[np.argmax(stacked, axis=0)]
    return str(choice) if choice.ndim == 0 else choice


def _edge_terms(camera, rotation_rad, slope_rad, wave_image_mm, combination):
    """Per-point edge errors along the edge the horizon crosses, and the sine of its angle to that edge.

    The pixel error lies along the edge (one pixel pitch of it); the waves move the horizon
    perpendicular to itself, which along an edge crossed at angle a is wave / sin a.
    """
    w, h, n_p, n_rows = camera
    phi = np.asarray(rotation_rad, dtype=float) + np.asarray(slope_rad, dtype=float)
    side = boundary_crossings(w, h, phi).side_edges
    pixel = np.where(side, h / n_rows, w / n_p)
    crossing_sine = np.where(side, np.abs(np.cos(phi)), np.abs(np.sin(phi)))
    wave = wave_image_mm / crossing_sine
    return _combine(pixel, wave, combination), pixel, wave, crossing_sine


def _split(variance, pixel, wave, combination):
    """Share an edge-error variance between the pixel and the waves: by their squares, or all to the larger."""
    if combination == "max":
        to_pixel = (pixel >= wave).astype(float)
    else:
        with np.errstate(invalid="ignore", divide="ignore"):
            to_pixel = np.where(pixel**2 + wave**2 > 0, pixel**2 / (pixel**2 + wave**2), 1.0)
    return variance * to_pixel, variance * (1.0 - to_pixel)


def _slope_sigma(edges, camera, f, rotation_rad, slope_rad, convention, rho, m_f_mm, m_w_mm, combination):
    """Components of the sigma of a slope measured by one camera: eq. (3) rotated, edge error in m_alpha
    (``edges``: the slope's :func:`_edge_terms`)."""
    edge, pixel, wave, _ = edges
    p = rotated_slope_mean_error(
        slope_rad,
        *camera,
        f,
        rotation_rad,
        m_f_mm=m_f_mm,
        m_w_mm=m_w_mm,
        edge_error_mm=edge,
        convention=convention,
        alpha_correlation=rho,
    )
    c_f, c_w = p.components["focal_length"], p.components["matrix_width"]
    alpha_variance = np.maximum(p.total**2 - c_f**2 - c_w**2, 0.0)
    to_pixel, to_waves = _split(alpha_variance, pixel, wave, combination)
    zero = np.zeros_like(p.total)
    return {
        "pixel": np.sqrt(to_pixel + c_w**2),
        "waves": np.sqrt(to_waves),
        "focal_length": c_f,
        "refraction": zero,
        "height": zero,
    }


def roll_pitch_sigma(
    sensor_width_mm,
    sensor_height_mm,
    image_width_px,
    image_height_px,
    focal_length_mm,
    rotation_rad,
    height_m,
    wave_height_m,
    roll_rad=0.0,
    pitch_slope_rad=0.0,
    rig="single",
    refraction_k=earth.REFRACTION_K,
    refraction_k_sigma=REFRACTION_K_SIGMA,
    height_sigma_m=HEIGHT_SIGMA_M,
    earth_radius_m=earth.EARTH_RADIUS_M,
    convention="geometric",
    alpha_correlation=0.0,
    m_f_mm=None,
    m_w_mm=None,
    combination="quadrature",
    dip_model="effective_radius",
    field: fb.FieldTerms | None = None,
) -> OperatingPoint:
    """Roll and pitch sigma of the horizon method at a height and sea state.

    Parameters
    ----------
    sensor_width_mm, sensor_height_mm : array_like
        Matrix width W and height H. [mm]
    image_width_px, image_height_px : array_like
        Pixels in a row and a column. [px]
    focal_length_mm : array_like
        Focal length f. [mm]
    rotation_rad : array_like
        Rotation psi of the matrix about the optical axis (both cameras). [rad]
    height_m : array_like
        Camera height above the sea. [m]
    wave_height_m : array_like
        Wave height L_wave (:func:`edge_error_mm`). [m]
    roll_rad : array_like
        Expected roll: the forward camera's horizon slope. [rad]
    pitch_slope_rad : array_like
        Expected pitch P: the side camera's horizon slope ("dual"); for "single", the forward camera
        (its axis level at zero pitch) sees the horizon P + dip below its centre. [rad]
    rig : {"single", "dual"}
        :data:`RIGS`.
    refraction_k, refraction_k_sigma : array_like
        Refraction coefficient and its standard uncertainty (:data:`REFRACTION_K_SIGMA`). [-]
    height_sigma_m : array_like
        Standard uncertainty of the height (:data:`HEIGHT_SIGMA_M`). [m]
    earth_radius_m : float
        Earth radius R. [m]
    convention : {"geometric", "paper"}
        Where eq. (3) is evaluated; m_alpha = atan(edge error / edge distance) with the distance
        that belongs to it (:data:`app.models.horizon_error.EDGE_DISTANCES`).
    alpha_correlation : float
        Correlation of the two edge-angle errors (as in eq. (3)); the two edge points' position
        errors then have correlation -alpha_correlation (a1 counts down the left edge, a2 up the right).
    m_f_mm, m_w_mm : array_like, optional
        Focal-length and side errors; None for one pixel each. [mm]
    combination : {"quadrature", "max"}
        :data:`WAVE_COMBINATIONS`.
    dip_model : {"effective_radius", "paper"}
        :data:`app.models.earth.DIP_MODELS`, for the dip shown; its derivatives (the refraction and
        height terms of pitch) always come from the physical, effective-radius model.
    field : FieldTerms, optional
        The field budget's terms (:mod:`app.models.field_budget`); None gives the paper's idealised
        budget (two edge points, no field terms), which is also returned as ``ideal_*`` either way.

    Returns
    -------
    OperatingPoint

    Notes
    -----
    Edge error per point, along the edge crossed: sigma_e = combine(pixel pitch of that edge,
    (f L_wave / d) / sin a), a the angle between horizon and edge (the waves move the horizon
    perpendicular to itself), d from eq. (6).

    Roll (both rigs): :func:`app.models.horizon_rotation.rotated_slope_mean_error` at phi = psi + roll
    with m_alpha = sigma_e cos^2(alpha) / e (geometric convention). Its alpha variance goes to "pixel" and "waves" in proportion
    to the squares of the two parts (all to the larger under "max"); m_w counts as "pixel", m_f as
    "focal_length".

    Pitch, "single": pitch = atan(y / f) - dip, y the horizon's distance below the image centre
    (nominally f tan(P + dip)). Terms, in quadrature: the centre of the line through the two edge
    points, sigma_e sqrt((1 - alpha_correlation) / 2) along the edge, sin a of it across the line,
    times cos^2(P + dip) / f; m_f times |d/df atan(y / f)| = |sin(2 (P + dip))| / (2 f); and the dip's
    uncertainty from sigma_k and sigma_h through :func:`app.models.earth.horizon_dip_partials`.
    The horizon is taken through the image centre for the edge geometry, and the sagitta (a known,
    computable offset) is left out. "dual": the side camera's slope, as roll at P.
    """
    return _roll_pitch(
        True,
        sensor_width_mm,
        sensor_height_mm,
        image_width_px,
        image_height_px,
        focal_length_mm,
        rotation_rad,
        height_m,
        wave_height_m,
        roll_rad,
        pitch_slope_rad,
        rig,
        refraction_k,
        refraction_k_sigma,
        height_sigma_m,
        earth_radius_m,
        convention,
        alpha_correlation,
        m_f_mm,
        m_w_mm,
        combination,
        dip_model,
        field,
    )


_SIGNATURE = inspect.signature(roll_pitch_sigma)


def roll_pitch_sigma_totals(*args, **kwargs) -> tuple[np.ndarray, np.ndarray]:
    """Roll and pitch sigma of :func:`roll_pitch_sigma` (the same arguments) and nothing else. [rad]

    The same two numbers, bit for bit, without the components, shares, limiting terms and geometry
    that a grid over heights, focal lengths and rotations does not use (about half the work there).
    """
    bound = _SIGNATURE.bind(*args, **kwargs)
    bound.apply_defaults()
    return _roll_pitch(False, *bound.args)


def _roll_pitch(
    full: bool,
    sensor_width_mm,
    sensor_height_mm,
    image_width_px,
    image_height_px,
    focal_length_mm,
    rotation_rad,
    height_m,
    wave_height_m,
    roll_rad,
    pitch_slope_rad,
    rig,
    refraction_k,
    refraction_k_sigma,
    height_sigma_m,
    earth_radius_m,
    convention,
    alpha_correlation,
    m_f_mm,
    m_w_mm,
    combination,
    dip_model,
    field,
):
    """:func:`roll_pitch_sigma` (``full``) or :func:`roll_pitch_sigma_totals`."""
    if rig not in RIGS:
        raise ValueError(f"unknown rig {rig!r}; expected one of {RIGS}")
    camera = (sensor_width_mm, sensor_height_mm, image_width_px, image_height_px)
    f = np.asarray(focal_length_mm, dtype=float)
    h = np.asarray(height_m, dtype=float)
    k = np.asarray(refraction_k, dtype=float)
    rho = alpha_correlation
    l = np.asarray(sensor_height_mm, dtype=float) / np.asarray(image_height_px, dtype=float)
    distance = earth.horizon_distance(h, k, earth_radius_m)
    dip = earth.horizon_dip(h, k, earth_radius_m, dip_model)
    total, pixel_part, wave_part = edge_error_mm(l, f, wave_height_m, distance, combination)

    slope_args = (convention, rho, m_f_mm, m_w_mm, combination)
    roll_edges = _edge_terms(camera, rotation_rad, roll_rad, wave_part, combination)
    roll = _slope_sigma(roll_edges, camera, f, rotation_rad, roll_rad, *slope_args)
    angle = np.asarray(pitch_slope_rad, dtype=float) + dip

    if rig == "dual":
        pitch_edges = _edge_terms(camera, rotation_rad, pitch_slope_rad, wave_part, combination)
        pitch = _slope_sigma(pitch_edges, camera, f, rotation_rad, pitch_slope_rad, *slope_args)
    else:
        pitch_edges = None
        _, pixel, wave, crossing_sine = roll_edges
        to_angle = np.sqrt((1.0 - rho) / 2.0) * crossing_sine * np.cos(angle) ** 2 / f
        edge_variance = (_combine(pixel, wave, combination) * to_angle) ** 2
        to_pixel, to_waves = _split(edge_variance, pixel, wave, combination)
        m_f = l if m_f_mm is None else np.asarray(m_f_mm, dtype=float)
        # The dip's sensitivity to h and k is physics, whichever model draws the dip and the sagitta:
        # the paper's eqs. (11)-(14) make the dip grow with k, which would all but remove the k term.
        d_dh, d_dk = earth.horizon_dip_partials(h, k, earth_radius_m, "effective_radius")
        # the edge parts are already angles (their partials 1); f, k and h enter with their partials
        pitch = gauss_components(
            {"pixel": 1.0, "waves": 1.0, "focal_length": np.sin(2.0 * angle) / (2.0 * f), "refraction": d_dk, "height": d_dh},
            {
                "pixel": np.sqrt(to_pixel),
                "waves": np.sqrt(to_waves),
                "focal_length": m_f,
                "refraction": refraction_k_sigma,
                "height": height_sigma_m,
            },
        )
    sight = (
        None
        if field is None
        else _Sight(
            camera,
            f,
            l,
            h,
            k,
            earth_radius_m,
            rotation_rad,
            roll_rad,
            pitch_slope_rad,
            angle,
            wave_height_m,
            rig,
            roll_edges,
            pitch_edges,
        )
    )
    if not full:
        if field is None:
            return _total(roll), _total(pitch)
        roll_p, pitch_p, _ = _field(sight, roll, pitch, field, _total)
        return roll_p, pitch_p
    ideal_roll, ideal_pitch = _propagate(roll), _propagate(pitch)
    zero_rate = np.zeros_like(h)
    if field is None:
        roll_p, pitch_p, rates = ideal_roll, ideal_pitch, (zero_rate, zero_rate)
    else:
        roll_p, pitch_p, rates = _field(sight, roll, pitch, field, _propagate)
    return OperatingPoint(
        roll_sigma_rad=roll_p.total,
        pitch_sigma_rad=pitch_p.total,
        roll_components=roll_p.components,
        pitch_components=pitch_p.components,
        roll_contribution_pct=roll_p.contribution_pct,
        pitch_contribution_pct=pitch_p.contribution_pct,
        ideal_roll_sigma_rad=ideal_roll.total,
        ideal_pitch_sigma_rad=ideal_pitch.total,
        roll_rate_rad_s=rates[0] * np.ones_like(h),
        pitch_rate_rad_s=rates[1] * np.ones_like(h),
        roll_limited_by=_limited_by(roll_p.components),
        pitch_limited_by=_limited_by(pitch_p.components),
        horizon_distance_m=distance,
        dip_rad=dip,
        edge_error_mm=total,
        edge_pixel_mm=pixel_part,
        edge_waves_mm=wave_part,
        threshold_height_m=threshold_height(wave_height_m, l, f, k, earth_radius_m),
    )


def _engine_inputs(components: dict, field_terms: dict | None):
    partials = {name: 1.0 for name in components}
    sigmas = dict(components)
    for name, (partial, sigma) in (field_terms or {}).items():
        partials[name], sigmas[name] = partial, sigma
    return partials, sigmas


def _propagate(components: dict, field_terms: dict | None = None) -> Propagation:
    """Combine named components (each already |partial| x sigma) and field (partial, sigma) pairs with the
    uncertainty engine (the components keep their own shapes; they broadcast with the total)."""
    return gauss_propagation(*_engine_inputs(components, field_terms))


def _total(components: dict, field_terms: dict | None = None) -> np.ndarray:
    """The total of :func:`_propagate` alone."""
    return gauss_sigma(*_engine_inputs(components, field_terms))


@dataclass(frozen=True)
class _Sight:
    """What one operating point's field budget needs of the idealised computation (the camera as
    (W, H, n_p, n_rows), f and l [mm], h [m], k, R [m], psi, roll, pitch slope and pitch + dip [rad], the
    wave height [m], the rig, and the :func:`_edge_terms` of the roll slope and of the pitch slope, None
    under "single")."""

    camera: tuple
    f: np.ndarray
    l: np.ndarray
    h: np.ndarray
    k: np.ndarray
    earth_radius_m: float
    rotation_rad: np.ndarray
    roll_rad: np.ndarray
    pitch_slope_rad: np.ndarray
    angle: np.ndarray
    wave_height_m: np.ndarray
    rig: str
    roll_edges: tuple
    pitch_edges: tuple | None


def _field(sight: _Sight, roll: dict, pitch: dict, t: fb.FieldTerms, propagate):
    """The field budget (:mod:`app.models.field_budget`) of roll and pitch: the detector's share of the
    edge errors, then every field term, combined by ``propagate`` (:func:`_propagate` or :func:`_total`)."""
    camera, f, l, h, k = sight.camera, sight.f, sight.l, sight.h, sight.k
    earth_radius_m, rotation_rad, roll_rad, pitch_slope_rad = (
        sight.earth_radius_m,
        sight.rotation_rad,
        sight.roll_rad,
        sight.pitch_slope_rad,
    )
    angle, wave_height_m, rig = sight.angle, sight.wave_height_m, sight.rig
    w, sensor_h = np.asarray(camera[0], dtype=float), np.asarray(camera[1], dtype=float)
    roll_rate, pitch_rate = fb.rates_rad_s(t, wave_height_m)
    q = t.open_horizon_fraction

    def geometry(slope_rad):
        phi = np.asarray(rotation_rad, dtype=float) + np.asarray(slope_rad, dtype=float)
        cross = boundary_crossings(w, sensor_h, phi)
        chord_mm = cross.chord_mm
        fov = 2.0 * np.arctan(chord_mm / (2.0 * f))
        g = fb.SlopeGeometry(
            chord_px=chord_mm / l,
            focal_px=f / l,
            row_span=np.abs(cross.y2_mm - cross.y1_mm) / sensor_h,
            sagitta_px=sagitta_px(h, fov, chord_mm / l, k, earth_radius_m),
        )
        z = horizon_chord(h, fov, k, earth_radius_m)
        return g, fb.wave_points(chord_mm / l, z, wave_height_m, q)

    def detector_slope(ideal, slope_rad, g, n_waves, edges):
        """Pixel and waves of a slope: eq. (3) for two points; for a line fit the slope of the line in pixel
        coordinates (no f or w term), each part scaled by the fit's gain over its independent samples."""
        if t.detector == "two_point":
            return dict(ideal)
        _, pixel, wave, crossing_sine = edges
        two = np.sqrt(2.0) * crossing_sine / (g.chord_px * l * q)
        zero = np.zeros_like(two)
        return {
            "pixel": pixel * two * fb.fit_slope_gain(g.chord_px * q),
            "waves": wave * two * fb.fit_slope_gain(n_waves),
            "focal_length": zero,
            "refraction": zero,
            "height": zero,
        }

    roll_geometry, roll_waves = geometry(roll_rad)
    roll_edges = sight.roll_edges
    roll_terms = fb.slope_terms(roll_geometry, t, roll_rate, pitch_rate, t.boresight_roll_rad)
    roll_p = propagate(detector_slope(roll, roll_rad, roll_geometry, roll_waves, roll_edges), roll_terms)
    if rig == "dual":
        pitch_geometry, pitch_waves = geometry(pitch_slope_rad)
        pitch_edges = sight.pitch_edges
        side = fb.FieldTerms(**{**vars(t), "boresight_roll_rad": t.boresight_pitch_rad})
        pitch_p = propagate(
            detector_slope(pitch, pitch_slope_rad, pitch_geometry, pitch_waves, pitch_edges),
            fb.slope_terms(pitch_geometry, side, pitch_rate, roll_rate, t.boresight_pitch_rad),
        )
    else:
        level = dict(pitch)
        if t.detector == "line_fit":
            # the fitted line's centre: each independent part averaged over its samples, sigma / sqrt(N)
            _, pixel, wave, crossing_sine = roll_edges
            to_angle = crossing_sine * np.cos(angle) ** 2 / f / np.sqrt(2.0)
            level["pixel"] = pixel * to_angle * fb.fit_centre_gain(roll_geometry.chord_px * q)
            level["waves"] = wave * to_angle * fb.fit_centre_gain(roll_waves)
        pitch_p = propagate(level, fb.level_terms(roll_geometry, t, angle, pitch_rate))
    return roll_p, pitch_p, (roll_rate, pitch_rate)


@dataclass(frozen=True)
class RequirementGrid:
    """Roll and pitch sigma over heights x focal lengths x rotations, for the inverse question."""

    height_m: np.ndarray
    """Heights, axis 0. [m]"""
    focal_length_mm: np.ndarray
    """Focal lengths, axis 1. [mm]"""
    rotation_rad: np.ndarray
    """Rotations, axis 2. [rad]"""
    point: OperatingPoint
    """The operating point on the grid; its arrays have shape (heights, focal lengths, rotations)."""


def requirement_grid(
    sensor_width_mm,
    sensor_height_mm,
    image_width_px,
    image_height_px,
    heights_m,
    focal_lengths_mm,
    rotations_rad,
    wave_height_m,
    **options,
) -> RequirementGrid:
    """Roll and pitch sigma over every combination of height, focal length and rotation.

    Parameters
    ----------
    heights_m, focal_lengths_mm, rotations_rad : array_like
        The three axes (1-D). [m], [mm], [rad]
    wave_height_m : array_like
        Wave height. [m]
    **options
        The keyword arguments of :func:`roll_pitch_sigma` (roll_rad, rig, refraction_k, ...).

    Returns
    -------
    RequirementGrid
        Sigmas of shape (len(heights), len(focal lengths), len(rotations)). Whether they pass a
        survey order is for :mod:`app.models.survey` to say.

    Notes
    -----
    Pure broadcasting: the axes enter :func:`roll_pitch_sigma` as (n, 1, 1), (1, m, 1) and (1, 1, r).
    """
    heights = np.atleast_1d(np.asarray(heights_m, dtype=float))
    focals = np.atleast_1d(np.asarray(focal_lengths_mm, dtype=float))
    rotations = np.atleast_1d(np.asarray(rotations_rad, dtype=float))
    point = roll_pitch_sigma(
        sensor_width_mm,
        sensor_height_mm,
        image_width_px,
        image_height_px,
        focals[None, :, None],
        rotations[None, None, :],
        heights[:, None, None],
        wave_height_m,
        **options,
    )
    shape = (heights.size, focals.size, rotations.size)

    def full(x):
        return np.broadcast_to(x, shape) if isinstance(x, np.ndarray) and x.dtype.kind != "U" else x

    point = OperatingPoint(
        **{
            name: ({n: full(v) for n, v in value.items()} if isinstance(value, dict) else full(value))
            for name, value in vars(point).items()
        }
    )
    return RequirementGrid(height_m=heights, focal_length_mm=focals, rotation_rad=rotations, point=point)
