"""The data of every horizontal-angle plot (Naus & Wąż, Figures 2-3 and 5-7, and the fix), as PlotData."""

from dataclasses import dataclass

import numpy as np

from app.models import bearing as b
from app.models.camera import field_of_view
from app.schemas import bearing as s
from app.schemas.plots import HeatmapData, PlotData, Series, plot_values
from app.services.bearing.setup import MapGrid, Pair, Setup

_v = plot_values
IHO_ANGLE_DEG = 0.5
"""Angular measurement accuracy the planner compares with: IHO S-44 Ed. 6, Table 2. [deg]"""
PLAN_ELLIPSE_SHARE = 0.08
"""The fix's ellipse is drawn on the plan view magnified to this share of the plan's extent."""
TWO_LENS_ENTRIES = frozenset({"rolleiflex-6008", "sony-a900"})
"""Catalog cameras whose focal range stands for the paper's two fixed lenses, not a zoom (their notes)."""
BEACON_SIZE_M = 1.0
"""Size of a beacon's structure the paper uses to judge R (section 'Analiza rozdzielczości'). [m]"""


@dataclass(frozen=True)
class PlotInputs:
    st: Setup
    req: s.BearingAnalysisRequest
    pair: Pair
    marks: list[tuple[float, float]]
    sweep: s.HeadingSweepResult
    fix: s.PositionFixResult | None
    grid: MapGrid | None
    """m_alpha over the plan view at the plan's heading, which only the accuracy map draws: None for the words alone."""
    focal_sweep_mm: np.ndarray
    focal_best_m_alpha_deg: np.ndarray
    zoom: tuple[float, float] | None

    @property
    def two_lenses(self) -> bool:
        return isinstance(self.req.camera, str) and self.req.camera in TWO_LENS_ENTRIES


def _grid(z) -> list[list[float | None]]:
    """A heatmap's values: 7 significant digits of its largest value, non-finite cells as None."""
    arr = np.asarray(z, dtype=float)
    finite = np.isfinite(arr)
    peak = float(np.max(np.abs(arr[finite]), initial=0.0))
    arr = np.round(arr, max(6 - int(np.floor(np.log10(peak))), 0) if peak > 0 else 6)
    if finite.all():
        return arr.tolist()
    return np.where(finite, arr, None).tolist()


def _iho(n: int) -> Series:
    return Series(name=f"IHO S-44 angle {IHO_ANGLE_DEG:g}°", values=[IHO_ANGLE_DEG] * n, kind="hline", dash="dot")


def _ellipse_xy(cx: float, cy: float, a: float, bb: float, orientation_deg: float, scale: float = 1.0, n: int = 73):
    t = np.linspace(0.0, 2.0 * np.pi, n)
    th = np.radians(orientation_deg)
    major = np.array([np.sin(th), np.cos(th)])
    minor = np.array([np.cos(th), -np.sin(th)])
    pts = scale * (np.outer(np.cos(t) * a, major) + np.outer(np.sin(t) * bb, minor))
    return cx + pts[:, 0], cy + pts[:, 1]


def plan_view(c: PlotInputs) -> PlotData:
    req, st = c.req, c.st
    ox, oy = req.observer_x_m, req.observer_y_m
    xs = [ox] + [m[0] for m in c.marks]
    ys = [oy] + [m[1] for m in c.marks]
    extent = max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
    reach = 1.15 * max(np.hypot(mx - ox, my - oy) for mx, my in c.marks)
    th = np.radians(req.heading_deg)
    half = 0.5 * st.camera.fov_h_rad
    edge = [(ox + reach * np.sin(th + d), oy + reach * np.cos(th + d)) for d in (-half, half)]
    series = [
        Series(name="FOV wedge", values=_v([edge[0][1], oy, edge[1][1]]), x=_v([edge[0][0], ox, edge[1][0]])),
        Series(name="optical axis", values=_v([oy, oy + reach * np.cos(th)]), x=_v([ox, ox + reach * np.sin(th)]), dash="dash"),
        Series(name="camera", kind="markers", values=[oy], x=[ox]),
    ]
    for i, (mx, my) in enumerate(c.marks):
        role = "" if i < 2 else " (fix only)"
        series.append(Series(name=f"Z{i + 1}{role}", kind="markers", values=[my], x=[mx]))
    if c.fix is not None and c.fix.danger_circle is not None:
        dc = c.fix.danger_circle
        t = np.linspace(0.0, 2.0 * np.pi, 145)
        series.append(
            Series(
                name="danger circle",
                values=_v(dc.y_m + dc.radius_m * np.cos(t)),
                x=_v(dc.x_m + dc.radius_m * np.sin(t)),
                dash="dot",
            )
        )
    if c.fix is not None and c.fix.ellipse_semi_axes_m is not None:
        a, bb = c.fix.ellipse_semi_axes_m
        scale = PLAN_ELLIPSE_SHARE * extent / a if a > 0 else 1.0
        ex, ey = _ellipse_xy(ox, oy, a, bb, c.fix.ellipse_orientation_deg, scale)
        series.append(Series(name=f"error ellipse ×{scale:.3g}", values=_v(ey), x=_v(ex)))
    return PlotData(
        id="plan_view",
        title="Plan view (click to move the camera)",
        x_title="X (east) [m]",
        y_title="Y (north) [m]",
        x=[],
        series=series,
        equal_axes=True,
        note="The fix's 1σ ellipse is drawn magnified on the plan; the next plot shows it at true scale.",
    )


def resolution_plot(c: PlotInputs) -> PlotData:
    st, req = c.st, c.req
    z = np.linspace(0.0, req.distance_max_m, 200)
    focal = sorted({*([c.zoom[0], c.zoom[1]] if c.zoom else []), st.f})
    pitch = st.camera.pixel_pitch_x_mm
    return PlotData(
        id="resolution",
        title="Resolution R(Z) = r Z / f — eq. (1), Figs. 2-3",
        x_title="Distance Z [m]",
        y_title="R [m]",
        x=_v(z),
        log_y=True,
        series=[
            Series(name=f"f = {fi:g} mm", values=_v(b.resolution_m(pitch, z, fi)), dash="solid" if fi == st.f else "dash")
            for fi in focal
        ]
        + [Series(name=f"{BEACON_SIZE_M:g} m beacon structure", values=[BEACON_SIZE_M] * len(z), kind="hline", dash="dot")],
        note=f"Pixel r = {pitch * 1000:.2f} µm along the row."
        + (" The catalog's focal range stands for the paper's two lenses." if c.two_lenses else ""),
    )


def x1x2_map(c: PlotInputs, n: int = 81) -> HeatmapData:
    st = c.st
    x = np.linspace(-0.5 * st.w, 0.5 * st.w, n)
    m = np.degrees(b.angle_mean_error_rad(x[np.newaxis, :], x[:, np.newaxis], st.f, st.m_f_mm, st.m_x_mm, st.m_x_mm))
    return HeatmapData(
        id="mean_error_x1x2",
        title="m_α over x1, x2 — eq. (4), Fig. 5",
        x_title="x1 [mm]",
        y_title="x2 [mm]",
        z_title="m_α [deg]",
        x=_v(x),
        y=_v(x),
        z=_grid(m),
        note=f"Every pair of image positions across the {st.w:g} mm matrix at f = {st.f:g} mm; α = atan(x2/f) − atan(x1/f).",
    )


def track_plot(c: PlotInputs) -> PlotData | None:
    """m_alpha as the camera moves along its optical axis (the paper's camera moved along OY)."""
    req, st = c.req, c.st
    th = np.radians(req.heading_deg)
    ahead = [b.camera_frame(mx, my, req.observer_x_m, req.observer_y_m, th)[1] for mx, my in c.pair]
    near = float(min(ahead))
    if near <= 0:
        return None
    step = np.linspace(-3.0 * near, 0.95 * near, 240)
    o = b.observe(
        c.pair, req.observer_x_m + step * np.sin(th), req.observer_y_m + step * np.cos(th), th, st.f, st.w, st.m_f_mm, st.m_x_mm
    )
    alpha = np.abs(np.degrees(o.alpha_rad))
    m = np.degrees(o.m_alpha_rad)
    return PlotData(
        id="track",
        title="m_α along the optical axis — eq. (6), Fig. 5",
        x_title="Horizontal angle |α| [deg]",
        y_title="m_α [deg]",
        x=_v(alpha),
        series=[
            Series(name="both marks on the matrix", values=_v(np.where(o.both_visible, m, np.nan))),
            Series(name="extended image plane", values=_v(np.where(o.both_visible, np.nan, m)), dash="dash"),
        ],
        note=f"Camera from {3 * near:.0f} m behind its position to {0.95 * near:.0f} m ahead, heading {req.heading_deg:g}°.",
    )


def heading_plot(c: PlotInputs) -> PlotData:
    sw = c.sweep
    m = np.array([np.nan if v is None else v for v in sw.m_alpha_deg])
    seen = np.array(sw.both_visible)
    series = [
        Series(name="both marks on the matrix", values=_v(np.where(seen, m, np.nan))),
        Series(name="one mark off the matrix (image plane extended)", values=_v(np.where(seen, np.nan, m)), dash="dash"),
        _iho(len(m)),
    ]
    if sw.best_heading_deg is not None:
        series.append(
            Series(
                name=f"best heading {sw.best_heading_deg:.1f}°",
                kind="markers",
                values=[sw.best_m_alpha_deg],
                x=[sw.best_heading_deg],
            )
        )
    band = (
        "no heading shows both marks"
        if sw.band_deg is None
        else f"both marks seen for θ in [{sw.band_deg[0]:.1f}°, {sw.band_deg[1]:.1f}°]"
    )
    return PlotData(
        id="heading_sweep",
        title="m_α over the heading θ — Fig. 6",
        x_title="Heading θ [deg]",
        y_title="m_α [deg]",
        x=_v(sw.heading_deg),
        series=series,
        log_y=True,
        note=f"{band[0].upper()}{band[1:]}; dashed: the image plane extended past the matrix edge.",
    )


def accuracy_heatmap(c: PlotInputs) -> HeatmapData:
    g = c.grid
    return HeatmapData(
        id="accuracy_map",
        title=f"Accuracy map of m_α, axis at {c.req.heading_deg:g}° — Fig. 7",
        x_title="Camera X (east) [m]",
        y_title="Camera Y (north) [m]",
        z_title="m_α [deg]",
        x=_v(g.x_m),
        y=_v(g.y_m),
        z=_grid(g.m_alpha_deg),
        note="Blank where the two marks are not both on the matrix.",
    )


def focal_plot(c: PlotInputs) -> PlotData:
    fs = c.focal_sweep_mm
    return PlotData(
        id="focal_length",
        title="Best m_α by focal length",
        x_title="Focal length f [mm]",
        y_title="m_α [deg]",
        x=_v(fs),
        log_y=True,
        log_x=True,
        series=[Series(name="m_α at the best heading", values=_v(c.focal_best_m_alpha_deg)), _iho(len(fs))],
        note="Gaps: the marks are wider apart than the field of view at that focal length."
        + ("" if c.zoom else " Fixed lens: other focal lengths are other lenses on the same body."),
    )


def ellipse_plot(c: PlotInputs) -> PlotData | None:
    if c.fix is None or c.fix.ellipse_semi_axes_m is None:
        return None
    a, bb = c.fix.ellipse_semi_axes_m
    ex, ey = _ellipse_xy(0.0, 0.0, a, bb, c.fix.ellipse_orientation_deg)
    t = np.linspace(0.0, 2.0 * np.pi, 73)
    drms = c.fix.drms_m
    return PlotData(
        id="fix_ellipse",
        title=f"Three-point fix: 1σ ellipse, DRMS {drms:.3g} m",
        x_title="East offset [m]",
        y_title="North offset [m]",
        x=[],
        equal_axes=True,
        series=[
            Series(
                name=f"1σ ellipse ({a:.3g} × {bb:.3g} m, major axis {c.fix.ellipse_orientation_deg:.0f}°)",
                values=_v(ey),
                x=_v(ex),
            ),
            Series(name="DRMS circle", values=_v(drms * np.cos(t)), x=_v(drms * np.sin(t)), dash="dash"),
        ],
        note=c.fix.message,
    )


def plots(c: PlotInputs) -> list[PlotData]:
    out = [plan_view(c), ellipse_plot(c), heading_plot(c), track_plot(c), focal_plot(c), resolution_plot(c)]
    return [p for p in out if p is not None]


def maps(c: PlotInputs) -> list[HeatmapData]:
    return [accuracy_heatmap(c), x1x2_map(c)]


def focal_sweep(st: Setup, pair: Pair, x_m: float, y_m: float, zoom: tuple[float, float] | None, count: int = 60):
    """Focal lengths of the zoom range (or 0.5-2 f) and the best m_alpha over the visible band for each. [mm], [deg]"""
    lo, hi = zoom if zoom else (0.5 * st.f, 2.0 * st.f)
    fs = np.geomspace(lo, hi, count)
    theta = np.full((count, 121), np.nan)
    for i, f in enumerate(fs):
        band = b.visible_heading_band(pair, x_m, y_m, float(field_of_view(st.w, f)))
        if band is not None:
            theta[i] = np.linspace(band[0], band[1], 121)
    m = b.observe(pair, x_m, y_m, theta, fs[:, np.newaxis], st.w, st.m_f_mm, st.m_x_mm).m_alpha_rad
    with np.errstate(invalid="ignore"):
        best = np.where(np.isfinite(theta[:, 0]), np.nanmin(np.where(np.isfinite(theta), m, np.inf), axis=1), np.nan)
    return fs, np.degrees(best)
