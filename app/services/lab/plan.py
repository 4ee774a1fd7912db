"""A lab plan: what it renders, what it costs, and the planner's plan for the same scene.

:func:`prepare` turns a validated request into the camera (its zoom range checked), the core's
:class:`app.services.lab.core.LabPlan` and its :class:`Workload` (the sweep of sea states and heights
run beside it, the images and pixels in all), refusing a plan whose images would not fit the frame or
the lab's budgets with an InputError naming the field; :func:`operating_request` is the planner's
request for the scene as rendered.
"""

import hashlib
import json
import math
from dataclasses import asdict, dataclass, replace

from app.catalog import CameraCatalog
from app.errors import InputError
from app.models.camera import PinholeCamera
from app.models.horizon_image import CameraGeometry, horizon_truth
from app.models.horizon_render import FieldErrors
from app.models.sea_state import sea_state_wave_height_m
from app.schemas import lab as s
from app.schemas.horizon import OperatingPointRequest
from app.services.cameras import resolve_camera
from app.services.horizon import operating_point
from app.services.lab.core import LabPlan, plan_dip_rad, plan_geometry
from app.services.lab.jobs import JOBS, JobStore

MAX_MEGAPIXELS_PER_IMAGE = 25.0
"""Largest image rendered (a 6000 x 4000 full-frame camera at scale 1). [MP]"""
JOB_PIXEL_BUDGET = 1.5e9
"""Pixels a run renders, sweep (and paired renders) included, at most: 1720 quarter-scale images of a
12 MP camera with their sweep (about 3 min on 2 cores). [px]"""
SYNC_MAX_IMAGES = 50
SYNC_PIXEL_BUDGET = 20e6
"""What a run computed at once (sweep included) may render, about 3 s; beyond it the run is a background job. [px]"""
SWEEP_SEA_STATES = (0, 2, 4, 6)
SWEEP_HEIGHTS_M = (0.5, 2.0, 10.0, 50.0, 250.0)
SWEEP_PIXEL_BUDGET = 12e6
SWEEP_SHARE = 0.5
"""The sweep renders max(SWEEP_PIXEL_BUDGET, SWEEP_SHARE x the plan's own pixels), which sets its
images per point between the two bounds below. [px], [-]"""
SWEEP_MIN_IMAGES = 5
SWEEP_MAX_IMAGES = 40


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
    truth = plan_truth(plan)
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


def is_plan(spec: SweepSpec, plan: LabPlan) -> bool:
    return spec.wave_height_m == plan.wave_height_m and spec.height_m == plan.height_m


def workload(req: s.LabRequest, plan: LabPlan, pixels: int) -> Workload:
    specs = _sweep_specs(req, plan)
    runs = sum(1 for p in specs if not is_plan(p, plan))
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


def rendered_camera(camera: PinholeCamera, plan: LabPlan) -> PinholeCamera:
    g = plan_geometry(plan)
    return replace(camera, image_width_px=g.width_px, image_height_px=g.height_px)


def operating_request(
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


def plan_pitch_rad(plan: LabPlan) -> float:
    return -plan_dip_rad(plan) if plan.pitch_deg is None else math.radians(plan.pitch_deg)


def needs_job(catalog: CameraCatalog, req: s.LabRequest, store: JobStore = JOBS) -> bool:
    """A valid plan that is neither cached nor small enough to answer at once."""
    try:
        camera, _, work = prepare(catalog, req)
    except InputError:
        return False
    return store.cached(plan_key(req, camera)) is None and not is_sync(req, work)


def plan_truth(plan: LabPlan):
    """The true horizon of the plan's scene in its rendered frame, at the plan's pitch
    (:func:`plan_pitch_rad`): an :class:`app.models.horizon_image.HorizonTruth`."""
    return horizon_truth(
        plan_geometry(plan),
        plan.height_m,
        math.radians(plan.roll_deg),
        plan_pitch_rad(plan),
        math.radians(plan.rotation_deg),
        plan.refraction_k,
        plan.earth_radius_m,
    )
