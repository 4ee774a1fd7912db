"""The horizon image lab as an analysis: a plan in, what real detectors deliver out.

:func:`analysis` is the registry's run (the page, its JSON twin, its PDF and ``POST
/api/v1/lab/analysis``): a plan already computed comes from the cache at once, a small one is run
there and then, a larger one is refused naming ``n`` (it is a job: :func:`start_job`, which the page
starts by itself). A run is the core's Monte Carlo (:func:`app.services.lab.core.monte_carlo_runs`)
at the plan and, in the same batch, a small sweep of sea states and heights at fewer images, beside eq. (3) and the
planner's operating-point sigma for the same camera, as rendered. With field errors switched on the
planner's sigma is the field budget with those terms alone, and each image is rendered a second time
without them, so that the run measures what they add (:func:`_field_check`).
"""

import hashlib
import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace

import numpy as np

from app.cache import LRUCache
from app.catalog import CameraCatalog
from app.errors import InputError
from app.models.camera import PinholeCamera
from app.models.earth import horizon_distance
from app.models.horizon_detect import detect_all
from app.models.horizon_image import CameraGeometry, horizon_truth
from app.models.horizon_render import FieldErrors
from app.models.sea_state import DOUGLAS_SCALE, describe_sea_state, sea_state_wave_height_m
from app.schemas import lab as s
from app.schemas.horizon import OperatingPointRequest
from app.services.admission import CLIENT, LAB_RUNS, OVERLAYS, PHOTOS
from app.services.cameras import camera_choices, camera_summary, resolve_camera
from app.services.horizon import operating_point
from app.services.lab import advice as lab_advice
from app.services.lab import overlay as lab_overlay
from app.services.lab import plots as lab_plots
from app.services.lab.cluster import client_for, monte_carlo_on_cluster
from app.services.lab.core import (
    LabPlan,
    MonteCarloResult,
    MonteCarloRun,
    PhotoRefused,
    added_sigma,
    monte_carlo_runs,
    plan_dip_rad,
    plan_geometry,
    render,
    std_standard_error,
)
from app.services.lab.image_header import ImageHeaderError, read_header
from app.services.lab.jobs import JOBS, Job, JobStore
from app.services.lab.photo import MAX_PHOTO_MEGAPIXELS, video_crops
from app.services.lab.photo_process import PhotoTimeout, measure_in_process
from app.settings import get_settings

MAX_MEGAPIXELS_PER_IMAGE = 25.0
"""Largest image rendered (a 6000 x 4000 full-frame camera at scale 1). [MP]"""
JOB_PIXEL_BUDGET = 1.5e9
"""Pixels a run renders, sweep (and paired renders) included, at most: 1720 quarter-scale images of a
12 MP camera with their sweep (about 3 min on 2 cores). [px]"""
SYNC_MAX_IMAGES = 50
SYNC_PIXEL_BUDGET = 20e6
"""What a run computed at once (sweep included) may render, about 3 s; beyond it the run is a background job. [px]"""
POOL_MIN_PIXELS = 8e6
"""Smaller Monte Carlo runs stay in the calling thread: starting and warming the process pool costs
about 1 s, the rendering and detection of 8 MP about as much. [px]"""
SWEEP_SEA_STATES = (0, 2, 4, 6)
SWEEP_HEIGHTS_M = (0.5, 2.0, 10.0, 50.0, 250.0)
SWEEP_PIXEL_BUDGET = 12e6
SWEEP_SHARE = 0.5
"""The sweep renders max(SWEEP_PIXEL_BUDGET, SWEEP_SHARE x the plan's own pixels), which sets its
images per point between the two bounds below. [px], [-]"""
SWEEP_MIN_IMAGES = 5
CLUSTER_CHUNK = 5
"""Images per task on a Dask cluster: a task of a quarter-scale 12 MP image set takes about a second."""
OVERLAY_CACHE = 16
"""Example pictures kept, by the plan's hash (the page and its PDF ask for the same one)."""
SWEEP_MAX_IMAGES = 40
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


@dataclass(frozen=True)
class SweepSpec:
    sweep: str
    sea_state: int | None
    wave_height_m: float
    height_m: float


@dataclass(frozen=True)
class Workload:
    """What a plan costs: the sweep's points and images per point, the images and pixels in all."""

    pixels_per_image: int
    sweep: tuple[SweepSpec, ...]
    sweep_images: int
    total_images: int
    paired_images: int = 0
    """Images rendered a second time without the field errors (the plan's own run when they are on)."""

    @property
    def total_pixels(self) -> float:
        return float(self.total_images + self.paired_images) * self.pixels_per_image


def field_on(req: s.LabRequest) -> bool:
    """Whether the plan renders any of the field budget's errors."""
    rolling = req.readout_ms > 0 and (req.rms_roll_rate_deg_s > 0 or req.rms_pitch_rate_deg_s > 0)
    return req.wobble_arcmin > 0 or req.distortion_residual_px > 0 or rolling or req.principal_point_sigma_px > 0


def field_errors(camera: PinholeCamera, req: s.LabRequest) -> FieldErrors:
    """The request's field errors in the renderer's units (radians, seconds, rendered pixels)."""
    width = CameraGeometry.from_camera(camera, req.scale).width_px
    return FieldErrors(
        wobble_rad=math.radians(req.wobble_arcmin / 60.0),
        wobble_correlation_rad=math.radians(req.wobble_correlation_deg),
        distortion_px=req.distortion_residual_px,
        distortion_correlation_px=req.distortion_correlation_pct / 100.0 * width,
        readout_s=req.readout_ms / 1000.0,
        roll_rate_rad_s=math.radians(req.rms_roll_rate_deg_s),
        pitch_rate_rad_s=math.radians(req.rms_pitch_rate_deg_s),
        principal_point_px=req.principal_point_sigma_px,
    )


def lab_plan(camera: PinholeCamera, req: s.LabRequest) -> LabPlan:
    """The core's plan for a validated request."""
    wave, _, _ = operating_point.sea(req)
    return LabPlan(
        camera=camera,
        height_m=req.height_m,
        roll_deg=req.roll_deg,
        pitch_deg=req.pitch_deg,
        rotation_deg=req.rotation_deg,
        wave_height_m=wave,
        visibility_m=math.inf if req.visibility_m is None else req.visibility_m,
        psf_sigma_px=req.psf_sigma_px,
        roll_rate_deg_s=req.roll_rate_deg_s,
        exposure_s=req.exposure_s,
        photon_noise=req.photon_noise,
        read_noise_e=req.read_noise_e,
        jpeg_quality=req.jpeg_quality,
        scale=req.scale,
        distortion=(req.k1, req.k2, req.p1, req.p2),
        field=field_errors(camera, req),
        clutter=req.clutter,
    )


def plan_key(req: s.LabRequest, camera: PinholeCamera) -> str:
    """Hash of the canonical JSON of the validated plan and the camera it resolved to."""
    text = json.dumps({"plan": req.model_dump(mode="json"), "camera": asdict(camera)}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _check_size(plan: LabPlan, req: s.LabRequest) -> int:
    g = plan_geometry(plan)
    pixels = g.width_px * g.height_px
    if pixels > MAX_MEGAPIXELS_PER_IMAGE * 1e6:
        largest = req.scale * math.sqrt(MAX_MEGAPIXELS_PER_IMAGE * 1e6 / pixels)
        raise InputError(
            ("scale",),
            f"{g.width_px} x {g.height_px} px is {pixels / 1e6:.1f} megapixels an image, above the "
            f"{MAX_MEGAPIXELS_PER_IMAGE:g} the lab renders: use a scale of at most {math.floor(largest * 100) / 100:g}",
            "lab_too_large",
        )
    return pixels


def _check_frame(plan: LabPlan) -> None:
    """The horizon must cross the first and last columns inside the frame, whatever the jitter draws."""
    g = plan_geometry(plan)
    pitch = -plan_dip_rad(plan) if plan.pitch_deg is None else math.radians(plan.pitch_deg)
    truth = horizon_truth(
        g,
        plan.height_m,
        math.radians(plan.roll_deg),
        pitch,
        math.radians(plan.rotation_deg),
        plan.refraction_k,
        plan.earth_radius_m,
    )
    margin = plan.pitch_jitter_px + 0.5 * g.width_px * math.tan(math.radians(plan.roll_jitter_deg)) + 2.0
    inside = lambda row: math.isfinite(row) and margin <= row <= g.height_px - 1 - margin  # noqa: E731
    if not inside(truth.centre_row_px):
        raise InputError(
            ("pitch_deg",),
            f"the horizon would be at row {truth.centre_row_px:.0f} of the {g.height_px} rendered: "
            "it must lie inside the frame (leave pitch empty to aim at the horizon)",
            "lab_horizon_outside",
        )
    if not (inside(float(truth.rows_px[0])) and inside(float(truth.rows_px[-1]))):
        raise InputError(
            ("roll_deg",),
            "the horizon must cross the left and right edges inside the frame: lower the roll or "
            "the rotation (roll + rotation), or aim at the horizon",
            "lab_horizon_outside",
        )


def _sweep_specs(req: s.LabRequest, plan: LabPlan) -> tuple[SweepSpec, ...]:
    _, _, state = operating_point.sea(req)
    states = sorted(set(SWEEP_SEA_STATES) | ({state} if state is not None else set()))
    seas = [SweepSpec("sea_state", k, sea_state_wave_height_m(k), plan.height_m) for k in states]
    if state is None:
        seas.append(SweepSpec("sea_state", None, plan.wave_height_m, plan.height_m))
    heights = sorted(set(SWEEP_HEIGHTS_M) | {plan.height_m})
    specs = sorted(seas, key=lambda p: p.wave_height_m) + [SweepSpec("height", state, plan.wave_height_m, h) for h in heights]
    return tuple(specs)


def _is_plan(spec: SweepSpec, plan: LabPlan) -> bool:
    return spec.wave_height_m == plan.wave_height_m and spec.height_m == plan.height_m


def workload(req: s.LabRequest, plan: LabPlan, pixels: int) -> Workload:
    specs = _sweep_specs(req, plan)
    runs = sum(1 for p in specs if not _is_plan(p, plan))
    budget = max(SWEEP_PIXEL_BUDGET, SWEEP_SHARE * req.n * pixels)
    per_point = int(budget // (max(runs, 1) * pixels))
    sweep_n = min(req.n, max(SWEEP_MIN_IMAGES, min(SWEEP_MAX_IMAGES, per_point)))
    return Workload(pixels, specs, sweep_n, req.n + runs * sweep_n, req.n if field_on(req) else 0)


def prepare(catalog: CameraCatalog, req: s.LabRequest) -> tuple[PinholeCamera, LabPlan, Workload]:
    """The camera (zoom range checked), the core's plan and its cost; InputError naming the field at fault."""
    camera = resolve_camera(catalog, req.camera, req.focal_length_mm)
    plan = lab_plan(camera, req)
    pixels = _check_size(plan, req)
    _check_frame(plan)
    work = workload(req, plan, pixels)
    if work.total_pixels > JOB_PIXEL_BUDGET:
        g = plan_geometry(plan)
        fits = [
            n for n in range(1, req.n) if workload(req.model_copy(update={"n": n}), plan, pixels).total_pixels <= JOB_PIXEL_BUDGET
        ]
        raise InputError(
            ("n",),
            f"{req.n} images of {g.width_px} x {g.height_px} px are {work.total_pixels / 1e9:.2f} gigapixels with "
            f"the sweep, above the lab's {JOB_PIXEL_BUDGET / 1e9:g}: at most {max(fits, default=0)} images at this scale, "
            "or a lower scale",
            "lab_too_large",
        )
    return camera, plan, work


def is_sync(req: s.LabRequest, work: Workload) -> bool:
    return req.n <= SYNC_MAX_IMAGES and work.total_pixels <= SYNC_PIXEL_BUDGET


def _rendered_camera(camera: PinholeCamera, plan: LabPlan) -> PinholeCamera:
    g = plan_geometry(plan)
    return replace(camera, image_width_px=g.width_px, image_height_px=g.height_px)


def _operating_request(
    req: s.LabRequest, wave_height_m: float, height_m: float, detector: str = "line_fit", pitch_deg: float = 0.0
) -> OperatingPointRequest:
    """The planner's plan for the rendered scene.

    No field error rendered: the paper's budget, since the renderer draws none of the field terms.
    Any rendered: the field budget with the rendered terms as drawn and every other field term zero
    (boresight, sync, exposure, dip anomaly, the detector's correlated error), and no k or height
    error (the detectors are given the true dip), for ``detector`` and the optical axis at ``pitch_deg``.
    """
    common = dict(
        camera=req.camera,
        focal_length_mm=req.focal_length_mm,
        height_m=height_m,
        wave_height_m=wave_height_m,
        beta_deg=req.roll_deg,
        rotation_deg=req.rotation_deg,
    )
    if not field_on(req):
        return OperatingPointRequest(**common, budget="paper")
    return OperatingPointRequest(
        **common,
        pitch_deg=pitch_deg,
        budget="field",
        detector=detector,
        refraction_k_sigma=0.0,
        height_sigma_m=0.0,
        # the lab's field moves the rows by its sigma; the budget reads a calibration's 2-D RMS,
        # whose vertical part is RMS / sqrt(2)
        principal_point_sigma_px=req.principal_point_sigma_px,
        distortion_residual_px=math.sqrt(2.0) * req.distortion_residual_px,
        boresight_roll_sigma_deg=0.0,
        boresight_pitch_sigma_deg=0.0,
        sync_sigma_ms=0.0,
        readout_ms=req.readout_ms,
        exposure_ms=0.0,
        roll_rate_deg_s=req.rms_roll_rate_deg_s,
        pitch_rate_deg_s=req.rms_pitch_rate_deg_s,
        dip_anomaly_arcmin=0.0,
        wobble_arcmin=req.wobble_arcmin,
        wobble_correlation_deg=req.wobble_correlation_deg,
        detection_correlated_px=0.0,
        open_horizon_pct=100.0,
    )


def _deg(value: float) -> float:
    return math.degrees(value) if math.isfinite(value) else math.nan


def _methods(mc: MonteCarloResult, eq3_deg: float) -> list[s.MethodResult]:
    eq3 = math.radians(eq3_deg)
    return [
        s.MethodResult(
            method=name,
            label=s.METHOD_LABELS[name],
            n_ok=st.n_ok,
            n_failed=st.n_failed,
            bias_deg=_deg(st.bias_rad),
            std_deg=_deg(st.std_rad),
            rms_deg=_deg(st.rms_rad),
            mean_sigma_deg=_deg(st.mean_sigma_rad),
            pitch_bias_deg=_deg(st.pitch_bias_rad),
            pitch_std_deg=_deg(st.pitch_std_rad),
            ratio_to_eq3=st.std_rad / eq3,
            detect_ms=st.detect_ms,
        )
        for name, st in mc.methods.items()
    ]


def _monte_carlo(runs: list[MonteCarloRun], req: s.LabRequest, pixels: int, progress, cancelled) -> list[MonteCarloResult]:
    """The plan's run and its sweep points as one batch, on the cluster or the local pool."""
    scheduler = get_settings().dask_scheduler
    if scheduler:
        runs = [replace(run, chunk_size=CLUSTER_CHUNK) for run in runs]
        return monte_carlo_on_cluster(client_for(scheduler), runs, req.seed, req.methods, progress, cancelled)
    images = sum(run.n * (2 if run.paired else 1) for run in runs)
    workers = 1 if images * pixels < POOL_MIN_PIXELS else os.cpu_count() or 1
    # small chunks: progress moves often and a cancel waits for little work in flight
    runs = [replace(run, chunk_size=max(2, min(10, math.ceil(run.n / (6 * workers))))) for run in runs]
    return monte_carlo_runs(runs, req.seed, req.methods, workers=workers, progress=progress, cancelled=cancelled)


def run_plan(
    catalog: CameraCatalog,
    req: s.LabRequest,
    progress: Callable[[int, int], None] | None = None,
    cancelled: Callable[[], bool] | None = None,
) -> s.LabResult:
    """The whole lab run of a plan: the Monte Carlo at the plan and the sweep's (one batch of runs, the
    plan's first), then what they say."""
    camera, plan, work = prepare(catalog, req)
    start = time.perf_counter()
    sweep = [spec for spec in work.sweep if not _is_plan(spec, plan)]
    runs = [MonteCarloRun(plan, req.n, paired=field_on(req))] + [
        MonteCarloRun(replace(plan, wave_height_m=spec.wave_height_m, height_m=spec.height_m), work.sweep_images)
        for spec in sweep
    ]
    results = _monte_carlo(runs, req, work.pixels_per_image, progress, cancelled)
    main, of_spec = results[0], dict(zip(sweep, results[1:]))
    rendered = _rendered_camera(camera, plan)
    g = plan_geometry(plan)
    points: list[s.SweepPoint] = []
    for spec in work.sweep:
        mc = main if _is_plan(spec, plan) else of_spec[spec]
        if mc.n_done < 2:
            continue
        # the sweep renders heights below the crests too; the planner's sigma there is drawn, not advised
        op_sigma = operating_point.sigmas(
            rendered, _operating_request(req, spec.wave_height_m, spec.height_m), spec.wave_height_m
        ).roll_sigma_rad
        points.append(
            s.SweepPoint(
                sweep=spec.sweep,
                sea_state=spec.sea_state,
                wave_height_m=spec.wave_height_m,
                height_m=spec.height_m,
                n=mc.n_done,
                std_deg={m: _deg(st.std_rad) for m, st in mc.methods.items()},
                operating_point_sigma_deg=_deg(float(op_sigma)),
                wave_amplitude_px=g.fy_px
                * spec.wave_height_m
                / float(horizon_distance(spec.height_m, plan.refraction_k, plan.earth_radius_m)),
            )
        )
    stopped = any(r.cancelled for r in results)
    return _result(catalog, req, camera, plan, main, points, stopped, time.perf_counter() - start)


def _operating_curves(rendered: PinholeCamera, op_req: OperatingPointRequest, plan: LabPlan, points: list[s.SweepPoint]):
    """The planner's roll sigma over the wave heights and the heights the sweep spans, as (x, y) in degrees."""
    top = max([p.wave_height_m for p in points if p.sweep == "sea_state"] + [plan.wave_height_m, 0.5])
    waves = np.linspace(0.0, top, 41)
    heights_swept = [p.height_m for p in points if p.sweep == "height"] + [plan.height_m]
    heights = np.geomspace(min(heights_swept), max(heights_swept) * 1.0001, 41)
    by_wave = operating_point.sigmas(rendered, op_req, waves).roll_sigma_rad
    by_height = operating_point.sigmas(rendered, op_req, plan.wave_height_m, height_m=heights).roll_sigma_rad
    return (waves, np.degrees(np.broadcast_to(by_wave, waves.shape))), (
        heights,
        np.degrees(np.broadcast_to(by_height, heights.shape)),
    )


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


def _field_check(rendered: PinholeCamera, req: s.LabRequest, plan: LabPlan, main: MonteCarloResult) -> list[s.FieldCheck]:
    """With field errors on: each detector's roll and pitch beside the field budget of the same plan, its rendered terms alone."""
    if not field_on(req):
        return []
    pitch_deg = math.degrees(_plan_pitch_rad(plan))
    planner = {
        d: operating_point.sigmas(
            rendered, _operating_request(req, plan.wave_height_m, plan.height_m, d, pitch_deg), plan.wave_height_m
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


def _plan_pitch_rad(plan: LabPlan) -> float:
    return -plan_dip_rad(plan) if plan.pitch_deg is None else math.radians(plan.pitch_deg)


def _result(catalog, req, camera, plan, main: MonteCarloResult, points, stopped: bool, wall_s: float) -> s.LabResult:
    g = plan_geometry(plan)
    rendered = _rendered_camera(camera, plan)
    op_req = _operating_request(req, plan.wave_height_m, plan.height_m, pitch_deg=math.degrees(_plan_pitch_rad(plan)))
    op = operating_point.evaluate(rendered, op_req)
    _, sea_description, _ = operating_point.sea(req)
    distance = float(horizon_distance(plan.height_m, plan.refraction_k, plan.earth_radius_m))
    pitch = _plan_pitch_rad(plan)
    truth = horizon_truth(
        g,
        plan.height_m,
        math.radians(plan.roll_deg),
        pitch,
        math.radians(plan.rotation_deg),
        plan.refraction_k,
        plan.earth_radius_m,
    )
    # eq. (3) as the planner evaluates it (geometric alpha with the edge point's own distance, the
    # horizon page's m_beta), for the pixels rendered; the core's MonteCarloResult.analytic_m_beta_rad
    # takes the paper's edge distance instead and comes out 26 % lower on the FC220
    eq3_deg = op.pixel_limited_m_beta_deg
    methods = _methods(main, eq3_deg)
    finite = [m for m in methods if math.isfinite(m.std_deg)]
    best = min(finite, key=lambda m: m.std_deg) if finite else None
    wave_px = g.fy_px * plan.wave_height_m / distance
    field_check = _field_check(rendered, req, plan, main)
    headline, findings = lab_advice.findings(
        methods, best, eq3_deg, op, wave_px, points, g.width_px, main.n_done, stopped, field_check
    )
    plots = lab_plots.histograms(main, methods) + lab_plots.sweep_plots(
        points, methods, eq3_deg, *_operating_curves(rendered, op_req, plan, points), plan.height_m, plan.wave_height_m
    )
    return s.LabResult(
        camera=camera_summary(catalog, req.camera, camera),
        width_px=g.width_px,
        height_px=g.height_px,
        scale=req.scale,
        n_requested=main.n_requested,
        n_done=main.n_done,
        cancelled=stopped,
        seed=req.seed,
        workers=main.workers,
        sea_description=sea_description,
        wave_height_m=plan.wave_height_m,
        height_m=plan.height_m,
        dip_deg=math.degrees(plan_dip_rad(plan)),
        horizon_distance_m=distance,
        wave_amplitude_px=wave_px,
        sagitta_px=float(truth.sagitta_px),
        analytic_m_beta_deg=eq3_deg,
        operating_point_sigma_deg=op.roll_sigma_deg,
        budget=op.budget,
        operating_point=op,
        field_check=field_check,
        methods=methods,
        best_method=best.method if best else None,
        headline=headline,
        findings=findings,
        sweep=points,
        plots=plots,
        render_ms=main.render_ms,
        edges_ms=main.edges_ms,
        wall_s=wall_s,
    )


def analysis(catalog: CameraCatalog, req: s.LabRequest, store: JobStore = JOBS) -> s.LabResult:
    """The registry's run: the cached result, or a small run at once; a larger plan is a job (422 naming n)."""
    camera, plan, work = prepare(catalog, req)
    key = plan_key(req, camera)
    hit = store.cached(key)
    if hit is not None:
        return hit
    if not is_sync(req, work):
        raise InputError(
            ("n",),
            f"{req.n} images ({work.total_images} with the sweep) of {plan_geometry(plan).width_px} px "
            f"are more than a run answered at once takes (at most {SYNC_MAX_IMAGES} images and "
            f"{SYNC_PIXEL_BUDGET / 1e6:g} megapixels): run it as a background job (POST /api/v1/lab/jobs), "
            "or lower n or the scale",
            "lab_needs_job",
        )
    with LAB_RUNS.admit(work.total_pixels / 1e6):
        result = run_plan(catalog, req)
    if not result.cancelled:
        store.remember(key, result)
    return result


def cached(catalog: CameraCatalog, req: s.LabRequest, store: JobStore = JOBS) -> s.LabResult | None:
    """The plan's result if it was run before (by any worker), else None: nothing is run. InputError
    for a plan that cannot be run."""
    camera, _, _ = prepare(catalog, req)
    return store.cached(plan_key(req, camera))


PREVIEW_WIDTH_PX = 960
"""Width of the page's preview: the example picture's display width, so a smaller render looks the same. [px]"""


def preview_request(catalog: CameraCatalog, req: s.LabRequest) -> s.LabRequest:
    """The plan with its scale lowered so its first image is at most :data:`PREVIEW_WIDTH_PX` wide: the
    picture the lab page shows before a run (:func:`example_png` of it costs a fraction of a second)."""
    camera, _, _ = prepare(catalog, req)
    scale = min(req.scale, PREVIEW_WIDTH_PX / camera.image_width_px)
    return req if scale == req.scale else req.model_copy(update={"scale": max(s.MIN_SCALE, scale)})


def start_job(catalog: CameraCatalog, req: s.LabRequest, store: JobStore = JOBS) -> Job:
    """A background job for the plan (the cached result at once, or the job already on it). Raises
    InputError for a bad plan before any job exists, :class:`app.services.lab.jobs.JobsBusy` when full
    or when the client's address already has its job."""
    camera, _, work = prepare(catalog, req)
    return store.submit(
        plan_key(req, camera),
        req,
        work.total_images,
        lambda progress, cancelled: run_plan(catalog, req, progress, cancelled),
        client=CLIENT.get(),
    )


def needs_job(catalog: CameraCatalog, req: s.LabRequest, store: JobStore = JOBS) -> bool:
    """A valid plan that is neither cached nor small enough to answer at once."""
    try:
        camera, _, work = prepare(catalog, req)
    except InputError:
        return False
    return store.cached(plan_key(req, camera)) is None and not is_sync(req, work)


def job_status(job: Job) -> s.JobStatus:
    return s.JobStatus(
        id=job.id,
        status=job.status,
        done=job.done,
        total=job.total,
        progress=job.progress,
        cancel_requested=job.cancel_requested,
        error=job.error,
        result=job.result,
        cancel_token=job.token,
    )


def sea_state_choices() -> list[tuple[int, str]]:
    return [(k, f"{describe_sea_state(k)} (lab uses {sea_state_wave_height_m(k):g} m)") for k in DOUGLAS_SCALE]


def page_context(catalog: CameraCatalog, form, result) -> dict:
    """What the lab's templates need beyond the form and the result (the registry's ``context``).

    A valid plan that must run as a job has its "n" message dropped: the page starts the job instead.
    """
    # the photo form offers every photo detector, its schema's default selected
    ctx = {
        "cameras": camera_choices(catalog),
        "sea_states": sea_state_choices(),
        "photo_methods": s.PHOTO_METHOD_LABELS,
        "photo_method": s.PhotoRequest.model_fields["method"].default,
        "photo_distortion": {name: s.PhotoRequest.model_fields[name] for name in ("k1", "k2", "p1", "p2")},
    }
    if result is None and form.plan is not None and needs_job(catalog, form.plan):
        ctx.update(job_needed=True, errors={k: v for k, v in form.errors.items() if k != "n"})
    if result is not None and form.plan is not None:
        # only the PDF embeds the picture (the page loads it from /lab/overlay.png): drawn when asked for
        ctx["overlay_data_uri"] = lambda: lab_overlay.data_uri(example_png(catalog, form.plan))
    return ctx


_OVERLAYS: LRUCache[bytes] = LRUCache(OVERLAY_CACHE)


def example_png(catalog: CameraCatalog, req: s.LabRequest) -> bytes:
    """The first image of the plan's Monte Carlo with the truth and each detector's horizon drawn over it.

    Drawn once per plan (kept by its hash, :data:`OVERLAY_CACHE` of them), and admitted by the
    megapixels it renders (:data:`app.services.admission.OVERLAYS`).
    """
    camera, plan, work = prepare(catalog, req)
    key = plan_key(req, camera)
    png = _OVERLAYS.get(key)
    if png is not None:
        return png
    with OVERLAYS.admit(work.pixels_per_image / 1e6):
        shot = render(plan, np.random.SeedSequence(req.seed).spawn(1)[0], jitter=True)
        geometry = plan_geometry(plan)
        fits = detect_all(shot.image, geometry, req.methods, shot.truth.dip_rad, smooth_px=plan.smooth_px, subpixel=plan.subpixel)
        png = lab_overlay.example_png(shot, fits, geometry)
    return _OVERLAYS.put(key, png)


def measure(
    catalog: CameraCatalog, req: s.PhotoRequest, data: bytes, picture: bool = False
) -> tuple[s.PhotoResult, bytes | None]:
    """Roll and pitch from a photo's horizon, and with ``picture`` the photo with it drawn (PNG); InputError
    naming the field at fault.

    The header is read here (a file that is not a complete image of at most 50 MP, or whose
    decoding would cost too much, is refused before any pixel is decoded); the decoding, the
    detection and the picture run in a process killed past its processor time
    (:mod:`app.services.lab.photo_process`), admitted by the photo's megapixels
    (:data:`app.services.admission.PHOTOS`). Blocks: call it off the event loop.
    """
    camera = resolve_camera(catalog, req.camera, req.focal_length_mm)
    try:
        header = read_header(data)
    except ImageHeaderError as exc:
        raise InputError(("file",), str(exc), "photo_refused") from None
    options = dict(
        height_m=req.height_m,
        rotation_deg=req.rotation_deg,
        method=req.method,
        distortion=(req.k1, req.k2, req.p1, req.p2),
        video_modes=video_crops(catalog, req.camera),
    )
    try:
        with PHOTOS.admit(min(header.megapixels, MAX_PHOTO_MEGAPIXELS)):
            m, png = measure_in_process(data, camera, options, picture)
    except PhotoRefused as exc:
        raise InputError((exc.field,), exc.message, "photo_refused") from None
    except PhotoTimeout as exc:
        raise InputError(("file",), f"{exc}: the file costs too much to decode", "photo_refused") from None
    q = m.quality
    result = s.PhotoResult(
        camera_name=camera.name,
        method=m.method,
        roll_deg=m.roll_deg,
        pitch_deg=m.pitch_deg,
        sigma_roll_deg=m.sigma_roll_deg,
        sigma_pitch_deg=m.sigma_pitch_deg,
        sigma_roll_correlated_deg=math.degrees(q.sigma_roll_correlated_rad),
        sigma_pitch_correlated_deg=math.degrees(q.sigma_pitch_correlated_rad),
        line_px=m.line_px,
        n_points=len(m.points_px),
        n_inliers=q.n_inliers,
        inlier_fraction=q.inlier_fraction,
        open_sea_px=q.open_sea_px,
        open_fraction=q.open_fraction,
        residual_rms_px=q.residual_rms_px,
        sigma_white_px=q.sigma_white_px,
        sigma_correlated_px=q.sigma_correlated_px,
        correlation_length_px=q.correlation_length_px,
        separation=q.separation,
        residuals_px=[round(float(r), 4) for r in m.residuals_px],
        width_px=m.width_px,
        height_px=m.height_px,
        format=m.format,
    )
    return result, png
