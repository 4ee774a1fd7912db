"""The horizontal-angle analysis (Naus & Wąż) and the three-point fix: one function per endpoint.

The same :func:`analysis` result feeds the JSON API and the page. Input errors default to one pixel:
m_x = w / n_p, the pitch along the row (locating the vertical axis of a mark's image, an extended
object, to one pixel; pure quantisation would be 1/sqrt(12) = 0.29 px), and m_f = l, the convention of
Naus 2019 eq. (13) for the same authors' horizon analysis. The paper states neither value.
"""

import math
from dataclasses import replace

import numpy as np
import orjson

from app.cache import LRUCache
from app.catalog import CameraCatalog
from app.errors import InputError
from app.models import bearing as b
from app.models import resection as r
from app.schemas import bearing as s
from app.services.bearing import advice as bearing_advice
from app.services.bearing import plots as bearing_plots
from app.services.bearing.setup import CUT_ANGLE_LIMIT_DEG, MIN_SEPARATION_M, MapGrid, Pair, Setup, setup
from app.services.cameras import camera_summary, focal_range_mm, resolve_camera


def _api_loc(i: int) -> tuple:
    return ("marks", i)


def _form_loc(i: int) -> tuple:
    return (f"z{i + 1}_x_m",)


def check_marks(marks: list[tuple[float, float]], observer: tuple[float, float], loc=_api_loc) -> None:
    """Refuse coincident marks and a mark at the camera, naming the field (``loc(i)`` of mark i)."""
    for i, (mx, my) in enumerate(marks):
        if np.hypot(mx - observer[0], my - observer[1]) < MIN_SEPARATION_M:
            raise InputError(
                loc(i), f"mark Z{i + 1} is at the camera position; an angle needs the marks away from it", "mark_at_camera"
            )
        for j in range(i):
            if np.hypot(mx - marks[j][0], my - marks[j][1]) < MIN_SEPARATION_M:
                raise InputError(
                    loc(i), f"marks Z{j + 1} and Z{i + 1} coincide; the angle between them is undefined", "marks_coincide"
                )


def _f(x) -> float | None:
    x = float(x)
    return x if np.isfinite(x) else None


def _deg(x) -> float | None:
    return _f(np.degrees(x))


def resolution(catalog: CameraCatalog, req: s.BearingResolutionRequest) -> s.BearingResolutionResult:
    camera = resolve_camera(catalog, req.camera, req.focal_length_mm)
    return s.BearingResolutionResult(
        resolution_m=float(b.resolution_m(camera.pixel_pitch_x_mm, req.distance_m, camera.focal_length_mm)),
        pixel_size_um=camera.pixel_pitch_x_mm * 1000.0,
        focal_length_mm=camera.focal_length_mm,
        distance_m=req.distance_m,
    )


def observe_pair(st: Setup, pair: Pair, x_m: float, y_m: float, heading_deg: float) -> s.BearingMeanErrorResult:
    """alpha, m_alpha, image coordinates and visibility of two marks from one camera pose."""
    o = b.observe(pair, x_m, y_m, np.radians(heading_deg), st.f, st.w, st.m_f_mm, st.m_x_mm)
    x1, x2 = float(o.x1_mm), float(o.x2_mm)
    in_front = np.isfinite(x1) and np.isfinite(x2)
    components = shares = None
    note = None
    if in_front:
        p = b.angle_error_budget(x1, x2, st.f, st.m_f_mm, st.m_x_mm, st.m_x_mm)
        components = s.BearingComponents(**{n: float(np.degrees(p.components[n])) for n in b.INPUTS})
        shares = s.BearingComponents(**{n: float(p.contribution_pct[n]) for n in b.INPUTS})
        if not bool(o.both_visible):
            note = "A mark lies off the matrix: alpha and m_alpha are those of the extended image plane, not a measurement."
    else:
        note = "A mark is behind the camera (or level with it): no image coordinate."
    return s.BearingMeanErrorResult(
        alpha_deg=_deg(o.alpha_rad) if in_front else None,
        m_alpha_deg=_deg(o.m_alpha_rad) if in_front else None,
        image_x_mm=[_f(x1), _f(x2)],
        visible=[bool(o.visible1), bool(o.visible2)],
        both_visible=bool(o.both_visible),
        components_deg=components,
        contribution_pct=shares,
        input_errors=s.BearingInputErrorsOut(m_f_mm=st.m_f_mm, m_x_mm=st.m_x_mm),
        fov_h_deg=float(np.degrees(st.camera.fov_h_rad)),
        focal_length_mm=st.f,
        note=note,
    )


def _pair(marks) -> Pair:
    return tuple((m.x_m, m.y_m) for m in marks)  # type: ignore[return-value]


def mean_error(catalog: CameraCatalog, req: s.BearingMeanErrorRequest) -> s.BearingMeanErrorResult:
    st = setup(catalog, req)
    pair = _pair(req.marks)
    check_marks(list(pair), (req.observer.x_m, req.observer.y_m))
    return observe_pair(st, pair, req.observer.x_m, req.observer.y_m, req.observer.heading_deg)


def sweep(st: Setup, pair: Pair, x_m: float, y_m: float, points: int) -> s.HeadingSweepResult:
    """m_alpha over the heading (Naus & Wąż Figure 6): the marks' bisector ±90°, with the visible band."""
    b1 = b.compass_bearing(*pair[0], x_m, y_m)
    b2 = b.compass_bearing(*pair[1], x_m, y_m)
    bisector = float(b1 + 0.5 * b.wrap_angle(b2 - b1))
    theta = bisector + np.radians(np.linspace(-90.0, 90.0, points))
    o = b.observe(pair, x_m, y_m, theta, st.f, st.w, st.m_f_mm, st.m_x_mm)
    band = b.visible_heading_band(pair, x_m, y_m, st.camera.fov_h_rad)
    best_heading = best_m = None
    if band is not None:
        # the optimum sits on a band edge (one mark on the matrix edge), which a sampled sweep can miss
        cand = np.concatenate([np.linspace(band[0], band[1], 201), theta[o.both_visible]])
        m = b.observe(pair, x_m, y_m, cand, st.f, st.w, st.m_f_mm, st.m_x_mm).m_alpha_rad
        k = int(np.nanargmin(m))
        best_heading, best_m = float(np.degrees(b.wrap_angle(cand[k]))), float(np.degrees(m[k]))
    return s.HeadingSweepResult(
        heading_deg=np.round(np.degrees(theta), 6).tolist(),
        m_alpha_deg=[v if math.isfinite(v) else None for v in np.degrees(o.m_alpha_rad).tolist()],
        both_visible=o.both_visible.tolist(),
        band_deg=(float(np.degrees(band[0])), float(np.degrees(band[1]))) if band is not None else None,
        best_heading_deg=best_heading,
        best_m_alpha_deg=best_m,
    )


def heading_sweep(catalog: CameraCatalog, req: s.HeadingSweepRequest) -> s.HeadingSweepResult:
    st = setup(catalog, req)
    pair = _pair(req.marks)
    check_marks(list(pair), (req.observer.x_m, req.observer.y_m))
    return sweep(st, pair, req.observer.x_m, req.observer.y_m, req.points)


def compute_map(st: Setup, pair: Pair, heading_deg: float, x_m: np.ndarray, y_m: np.ndarray) -> MapGrid:
    m = b.accuracy_map(pair, x_m, y_m, np.radians(heading_deg), st.f, st.w, st.m_f_mm, st.m_x_mm)
    return MapGrid(x_m, y_m, np.degrees(m))


def _map_request_grid(req: s.AccuracyMapRequest) -> tuple[np.ndarray, np.ndarray]:
    return np.linspace(req.x_min_m, req.x_max_m, req.nx), np.linspace(req.y_min_m, req.y_max_m, req.ny)


def accuracy_map(catalog: CameraCatalog, req: s.AccuracyMapRequest) -> MapGrid:
    st = setup(catalog, req)
    pair = _pair(req.marks)
    check_marks(list(pair), (np.inf, np.inf))
    return compute_map(st, pair, req.heading_deg, *_map_request_grid(req))


def map_summary(grid: MapGrid) -> dict:
    finite = np.isfinite(grid.m_alpha_deg)
    if not finite.any():
        return {"visible_fraction": 0.0, "min_m_alpha_deg": None, "min_at_m": None}
    k = np.unravel_index(np.nanargmin(grid.m_alpha_deg), grid.m_alpha_deg.shape)
    return {
        "visible_fraction": float(finite.mean()),
        "min_m_alpha_deg": float(grid.m_alpha_deg[k]),
        "min_at_m": (float(grid.x_m[k[1]]), float(grid.y_m[k[0]])),
    }


def map_json(grid: MapGrid) -> bytes:
    """The :class:`AccuracyMapResult` JSON of a grid, serialised straight from the arrays.

    A 1000 x 1000 map is a million numbers: a pydantic model of nested lists (or even ``tolist``)
    would cost more than the computation, so orjson writes the numpy arrays directly, NaN as null,
    rounded to 7 significant digits of the grid's largest value.
    """
    z = grid.m_alpha_deg
    peak = float(np.nanmax(z)) if np.isfinite(z).any() else 0.0
    decimals = 6 - int(np.floor(np.log10(peak))) if peak > 0 else 6
    body = {"x_m": grid.x_m, "y_m": grid.y_m, "m_alpha_deg": np.round(z, max(decimals, 0)), **map_summary(grid)}
    return orjson.dumps(body, option=orjson.OPT_SERIALIZE_NUMPY)


def position_fix_of(
    st: Setup, marks: list[tuple[float, float]], x_m: float, y_m: float, heading_deg: float, correlation: float
) -> s.PositionFixResult:
    """Two angles Z1-Z2, Z2-Z3 from one position, their m_alpha, and the fix's error ellipse.

    Each angle is measured on its own image: at the observer's heading if both of its marks are on
    the matrix there, otherwise with the optical axis on the pair's bisector.
    """
    alphas = r.horizontal_angles(marks, x_m, y_m)
    m_alpha, headings = [], []
    for k, pair in enumerate((marks[0:2], marks[1:3])):
        heading = heading_deg
        o = observe_pair(st, tuple(pair), x_m, y_m, heading)
        if not o.both_visible:
            b1 = b.compass_bearing(*pair[0], x_m, y_m)
            heading = float(np.degrees(b1 + 0.5 * b.wrap_angle(alphas[k])))
            o = observe_pair(st, tuple(pair), x_m, y_m, heading)
        if not o.both_visible or o.m_alpha_deg is None:
            raise InputError(
                ("marks",),
                f"marks Z{k + 1} and Z{k + 2} are {abs(np.degrees(alphas[k])):.1f}° apart from the observer, wider than the "
                f"{np.degrees(st.camera.fov_h_rad):.1f}° field of view: no single image holds both",
                "angle_wider_than_fov",
            )
        m_alpha.append(np.radians(o.m_alpha_deg))
        headings.append(float(np.degrees(b.wrap_angle(np.radians(heading)))))
    fix = r.resect(marks, *alphas)
    ellipse = r.error_ellipse(r.design_matrix(marks, x_m, y_m), m_alpha, correlation)
    cut = r.cut_angle(marks, x_m, y_m)
    circle = r.danger_circle(marks)
    dist = abs(float(np.hypot(x_m - circle[0], y_m - circle[1])) - circle[2]) if circle else None
    near = ellipse is None or cut < np.radians(CUT_ANGLE_LIMIT_DEG)
    if ellipse is None:
        message = "The observer is on the danger circle through the three marks: the two angles do not fix a position."
    elif near:
        message = (
            f"Weak fix: the position circles cross at {np.degrees(cut):.1f}° (below {CUT_ANGLE_LIMIT_DEG:g}°), "
            "close to the danger circle through the three marks."
        )
    else:
        message = f"Position circles cross at {np.degrees(cut):.1f}°; DRMS {ellipse.drms_m:.3g} m."
    fx, fy = float(fix[0]), float(fix[1])
    return s.PositionFixResult(
        angles_deg=[float(np.degrees(a)) for a in alphas],
        m_alpha_deg=[float(np.degrees(m)) for m in m_alpha],
        headings_used_deg=headings,
        resected_m=(fx, fy) if np.isfinite(fx) and np.isfinite(fy) else None,
        ellipse_semi_axes_m=(ellipse.semi_major_m, ellipse.semi_minor_m) if ellipse else None,
        ellipse_orientation_deg=ellipse.orientation_deg if ellipse else None,
        drms_m=ellipse.drms_m if ellipse else None,
        cut_angle_deg=float(np.degrees(cut)),
        danger_circle=s.Circle(x_m=circle[0], y_m=circle[1], radius_m=circle[2]) if circle else None,
        distance_to_danger_circle_m=dist,
        near_danger_circle=bool(near),
        message=message,
    )


def position_fix(catalog: CameraCatalog, req: s.PositionFixRequest) -> s.PositionFixResult:
    st = setup(catalog, req)
    marks = [(m.x_m, m.y_m) for m in req.marks]
    check_marks(marks, (req.observer.x_m, req.observer.y_m))
    return position_fix_of(st, marks, req.observer.x_m, req.observer.y_m, req.observer.heading_deg, req.angle_correlation)


def _map_bounds(points: list[tuple[float, float]]) -> tuple[float, float, float, float]:
    """A square-ish box around the marks and the camera, padded by half their extent. [m]"""
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    span = max(max(xs) - min(xs), max(ys) - min(ys), 500.0)
    cx, cy = 0.5 * (max(xs) + min(xs)), 0.5 * (max(ys) + min(ys))
    return cx - span, cx + span, cy - span, cy + span


SWEEPS = 32
_SWEEPS: LRUCache[s.HeadingSweepResult] = LRUCache(SWEEPS)
_FOCAL_SWEEPS: LRUCache[tuple[np.ndarray, np.ndarray]] = LRUCache(SWEEPS)
"""The heading sweep and the focal-length sweep by camera, errors, marks and observer: neither depends on the
heading of the plan, so a new heading (or map size, or third mark) takes them from here. Read only."""


def _read_only(*arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    for a in arrays:
        a.flags.writeable = False
    return arrays


def analysis(catalog: CameraCatalog, req: s.BearingAnalysisRequest, plots: bool = True) -> s.BearingAnalysisResult:
    """The whole horizontal-angle plan. ``plots=False`` leaves the plot and map lists empty and skips the accuracy map's
    grid, which only they draw: the JSON API without ``include=plots``."""
    st = setup(catalog, req)
    ox, oy = req.observer_x_m, req.observer_y_m
    pair: Pair = ((req.z1_x_m, req.z1_y_m), (req.z2_x_m, req.z2_y_m))
    marks = [*pair, (req.z3_x_m, req.z3_y_m)]
    check_marks(list(pair), (ox, oy), _form_loc)
    key = observe_pair(st, pair, ox, oy, req.heading_deg)
    heading = _SWEEPS.get_or_compute((st, pair, ox, oy), lambda: sweep(st, pair, ox, oy, 361))
    fix, fix_problem = None, None
    try:
        check_marks(marks, (ox, oy), _form_loc)
        fix = position_fix_of(st, marks, ox, oy, req.heading_deg, req.angle_correlation)
    except InputError as exc:
        fix_problem = exc.msg
    zoom = focal_range_mm(catalog, req.camera)
    fs, best_f = _FOCAL_SWEEPS.get_or_compute(
        (st, pair, ox, oy, zoom), lambda: _read_only(*bearing_plots.focal_sweep(st, pair, ox, oy, zoom))
    )
    dist = float(np.mean([np.hypot(mx - ox, my - oy) for mx, my in pair]))
    summary = s.KeyNumbers(
        alpha_deg=key.alpha_deg,
        m_alpha_deg=key.m_alpha_deg if key.both_visible else None,
        both_visible=key.both_visible,
        fov_h_deg=key.fov_h_deg,
        resolution_at_marks_m=float(b.resolution_m(st.camera.pixel_pitch_x_mm, dist, st.f)),
        band_deg=heading.band_deg,
        best_heading_deg=heading.best_heading_deg,
        best_m_alpha_deg=heading.best_m_alpha_deg,
        drms_m=fix.drms_m if fix else None,
        iho_angle_deg=bearing_plots.IHO_ANGLE_DEG,
    )
    ctx = bearing_plots.PlotInputs(
        st=st,
        req=req,
        pair=pair,
        marks=marks,
        sweep=heading,
        fix=fix,
        grid=None,
        focal_sweep_mm=fs,
        focal_best_m_alpha_deg=best_f,
        zoom=zoom,
    )
    line_plots, maps = [], []
    if plots:
        x0, x1, y0, y1 = _map_bounds([*pair, (ox, oy)])
        xs, ys = np.linspace(x0, x1, req.map_points), np.linspace(y0, y1, req.map_points)
        drawn = replace(ctx, grid=compute_map(st, pair, req.heading_deg, xs, ys))
        line_plots, maps = bearing_plots.plots(drawn), bearing_plots.maps(drawn)
    return s.BearingAnalysisResult(
        camera=camera_summary(catalog, req.camera, st.camera),
        summary=summary,
        mean_error=key,
        heading_sweep=heading,
        position_fix=fix,
        position_fix_problem=fix_problem,
        plots=line_plots,
        maps=maps,
        recommendations=bearing_advice.recommendations(ctx, key, summary),
        discrepancies=bearing_advice.discrepancies(ctx),
    )
