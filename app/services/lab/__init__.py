"""The horizon image lab as an analysis: a plan in, what real detectors deliver out.

:func:`analysis` is the registry's run (the page, its JSON twin, its PDF and ``POST
/api/v1/lab/analysis``): a plan already computed comes from the cache at once, a small one is run
there and then, a larger one is refused naming ``n`` (it is a job: :func:`start_job`, which the page
starts by itself). A run is the core's Monte Carlo (:func:`app.services.lab.core.monte_carlo_runs`)
at the plan and, in the same batch, a small sweep of sea states and heights at fewer images, beside eq. (3) and the
planner's operating-point sigma for the same camera, as rendered. With field errors switched on the
planner's sigma is the field budget with those terms alone, and each image is rendered a second time
without them, so that the run measures what they add (:func:`app.services.lab.field_check.checks`).

Beside it: :mod:`~app.services.lab.plan` (a plan, its cost and the planner's request for it),
:mod:`~app.services.lab.field_check`, :mod:`~app.services.lab.page` (what the page needs beyond the
analysis) and :mod:`~app.services.lab.photo_upload` (a photo's horizon measured); the core's Monte
Carlo, the jobs, the photo decoding and the pictures each have their own module as before.
"""

import math
import os
import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from app.catalog import CameraCatalog
from app.errors import InputError
from app.models.camera import PinholeCamera
from app.models.earth import horizon_distance
from app.schemas import lab as s
from app.schemas.horizon import OperatingPointRequest
from app.services.admission import CLIENT, LAB_RUNS
from app.services.cameras import camera_summary
from app.services.horizon import operating_point
from app.services.lab import advice as lab_advice
from app.services.lab import field_check
from app.services.lab import plots as lab_plots
from app.services.lab.cluster import client_for, monte_carlo_on_cluster
from app.services.lab.core import LabPlan, MonteCarloResult, MonteCarloRun, monte_carlo_runs, plan_dip_rad, plan_geometry
from app.services.lab.jobs import JOBS, Job, JobStore

# what the routers, the registry and the tests reach through the package
from app.services.lab.page import example_png, page_context, preview_request, sea_state_choices  # noqa: F401
from app.services.lab.photo_upload import measure  # noqa: F401
from app.services.lab.plan import (  # noqa: F401
    JOB_PIXEL_BUDGET,
    SWEEP_HEIGHTS_M,
    SWEEP_SEA_STATES,
    SYNC_MAX_IMAGES,
    SYNC_PIXEL_BUDGET,
    Workload,
    field_on,
    is_plan,
    is_sync,
    lab_plan,
    needs_job,
    operating_request,
    plan_key,
    plan_pitch_rad,
    plan_truth,
    prepare,
    rendered_camera,
)
from app.settings import get_settings

POOL_MIN_PIXELS = 8e6
"""Smaller Monte Carlo runs stay in the calling thread: starting and warming the process pool costs
about 1 s, the rendering and detection of 8 MP about as much. [px]"""
CLUSTER_CHUNK = 5
"""Images per task on a Dask cluster: a task of a quarter-scale 12 MP image set takes about a second."""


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
    sweep = [spec for spec in work.sweep if not is_plan(spec, plan)]
    runs = [MonteCarloRun(plan, req.n, paired=field_on(req))] + [
        MonteCarloRun(replace(plan, wave_height_m=spec.wave_height_m, height_m=spec.height_m), work.sweep_images)
        for spec in sweep
    ]
    results = _monte_carlo(runs, req, work.pixels_per_image, progress, cancelled)
    main, of_spec = results[0], dict(zip(sweep, results[1:]))
    rendered = rendered_camera(camera, plan)
    g = plan_geometry(plan)
    points: list[s.SweepPoint] = []
    for spec in work.sweep:
        mc = main if is_plan(spec, plan) else of_spec[spec]
        if mc.n_done < 2:
            continue
        # the sweep renders heights below the crests too; the planner's sigma there is drawn, not advised
        op_sigma = operating_point.sigmas(
            rendered, operating_request(req, spec.wave_height_m, spec.height_m), spec.wave_height_m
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


def _result(catalog, req, camera, plan, main: MonteCarloResult, points, stopped: bool, wall_s: float) -> s.LabResult:
    g = plan_geometry(plan)
    rendered = rendered_camera(camera, plan)
    op_req = operating_request(req, plan.wave_height_m, plan.height_m, pitch_deg=math.degrees(plan_pitch_rad(plan)))
    op = operating_point.evaluate(rendered, op_req)
    _, sea_description, _ = operating_point.sea(req)
    distance = float(horizon_distance(plan.height_m, plan.refraction_k, plan.earth_radius_m))
    truth = plan_truth(plan)
    # eq. (3) as the planner evaluates it (geometric alpha with the edge point's own distance, the
    # horizon page's m_beta), for the pixels rendered; the core's MonteCarloResult.analytic_m_beta_rad
    # takes the paper's edge distance instead and comes out 26 % lower on the FC220
    eq3_deg = op.pixel_limited_m_beta_deg
    methods = _methods(main, eq3_deg)
    finite = [m for m in methods if math.isfinite(m.std_deg)]
    best = min(finite, key=lambda m: m.std_deg) if finite else None
    wave_px = g.fy_px * plan.wave_height_m / distance
    checks = field_check.checks(rendered, req, plan, main)
    headline, findings = lab_advice.findings(
        methods, best, eq3_deg, op, wave_px, points, g.width_px, main.n_done, stopped, checks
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
        field_check=checks,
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
