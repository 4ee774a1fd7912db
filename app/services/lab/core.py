"""The horizon image lab: render what a planned camera would see, detect it, measure m_beta empirically.

Pure functions (no web framework): :func:`render` one image, :func:`monte_carlo` over N seeded
images on a process pool (:func:`monte_carlo_runs`: several runs as one queue on the pool
:mod:`app.services.lab.pool` keeps warm), and :func:`measure_photo` for a user's own picture (from
:mod:`app.services.lab.photo`, with :class:`PhotoRefused`); what a run says is in
:mod:`app.services.lab.stats`. Angles here are in degrees where a person gives them (``_deg``
names); results carry radians (``_rad``) as the models do.
"""

import math
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, replace

import numpy as np

from app.models.camera import PinholeCamera
from app.models.earth import EARTH_RADIUS_M, REFRACTION_K, horizon_dip
from app.models.horizon_detect import DETECTORS, HorizonNotFound, detect
from app.models.horizon_edges import edge_points
from app.models.horizon_error import InputErrors, default_input_errors, matrix_chord, slope_mean_error
from app.models.horizon_image import DRAWN_DIP_MODEL, CameraGeometry
from app.models.horizon_render import CLUTTER, NO_FIELD_ERRORS, FieldErrors, Rendering, Scene, add_clutter, render_horizon
from app.services.lab.photo import PhotoMeasurement, PhotoRefused, measure_photo
from app.services.lab.pool import drop_pool, warm_pool
from app.services.lab.stats import MethodStats, MonteCarloResult, added_sigma, statistics, std_standard_error  # noqa: F401

__all__ = [
    "CLUTTER",
    "FieldErrors",
    "LabPlan",
    "MethodStats",
    "MonteCarloResult",
    "MonteCarloRun",
    "PhotoMeasurement",
    "PhotoRefused",
    "added_sigma",
    "analytic_m_beta_rad",
    "measure_photo",
    "monte_carlo",
    "monte_carlo_runs",
    "plan_dip_rad",
    "plan_geometry",
    "render",
    "std_standard_error",
    "MAX_IMAGES",
]

MAX_IMAGES = 2000
FIELD_STREAM = 0x6669656C
"""Last spawn key of the seed of an image's field errors: a stream apart from its jitter, waves and noise."""
CLUTTER_STREAM = 0x636C7574
"""Last spawn key of the seed of an image's clutter (where its glitter falls), a stream of its own."""


@dataclass(frozen=True)
class LabPlan:
    """A camera, where it flies and what it sees; one lab run renders many images of this plan.

    ``pitch_deg`` None points the optical axis at the horizon (pitch = -dip). Each Monte Carlo image
    draws its roll uniformly within +-``roll_jitter_deg`` and its pitch within +-``pitch_jitter_px``
    rows of the plan's: a fixed attitude would put the edge at the same sub-pixel phase in every
    image and hide the quantisation error. ``scale`` renders at that fraction of the pixel counts;
    ``distortion`` is (k1, k2, p1, p2). ``smooth_px`` and ``subpixel`` configure the edge search
    (:func:`app.models.horizon_edges.edge_points`). ``field``: the correlated errors of a real image
    (:class:`app.models.horizon_render.FieldErrors`, rendered pixels), none by default.
    ``clutter``: one of :data:`app.models.horizon_render.CLUTTER` drawn over every image
    (:func:`app.models.horizon_render.add_clutter`), so the run's sigma shows what it costs.
    """

    camera: PinholeCamera
    height_m: float
    roll_deg: float = 0.0
    pitch_deg: float | None = None
    rotation_deg: float = 0.0
    wave_height_m: float = 0.0
    wave_length_ratio: float = 20.0
    visibility_m: float = math.inf
    psf_sigma_px: float = 1.0
    roll_rate_deg_s: float = 0.0
    exposure_s: float = 0.0
    photon_noise: bool = True
    read_noise_e: float = 3.0
    sky_e: float = 7000.0
    sea_e: float = 3000.0
    sky_gradient: float = 0.2
    full_well_e: float = 10000.0
    output: str = "uint8"
    jpeg_quality: int | None = None
    scale: float = 1.0
    distortion: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    refraction_k: float = REFRACTION_K
    earth_radius_m: float = EARTH_RADIUS_M
    roll_jitter_deg: float = 0.5
    pitch_jitter_px: float = 2.0
    smooth_px: float = 1.0
    subpixel: str = "centroid"
    field: FieldErrors = NO_FIELD_ERRORS
    clutter: str = "none"

    def __post_init__(self):
        if self.clutter not in CLUTTER:
            raise ValueError(f"clutter must be one of {', '.join(CLUTTER)}")


def plan_geometry(plan: LabPlan) -> CameraGeometry:
    """The camera at the plan's rendering scale."""
    return CameraGeometry.from_camera(plan.camera, plan.scale, plan.distortion)


def plan_dip_rad(plan: LabPlan) -> float:
    return float(horizon_dip(plan.height_m, plan.refraction_k, plan.earth_radius_m, model=DRAWN_DIP_MODEL))


def _scene(plan: LabPlan, roll_rad: float, pitch_rad: float) -> Scene:
    return Scene(
        height_m=plan.height_m,
        roll_rad=roll_rad,
        pitch_rad=pitch_rad,
        rotation_rad=math.radians(plan.rotation_deg),
        refraction_k=plan.refraction_k,
        earth_radius_m=plan.earth_radius_m,
        wave_height_m=plan.wave_height_m,
        wave_length_ratio=plan.wave_length_ratio,
        visibility_m=plan.visibility_m,
        sky_e=plan.sky_e,
        sea_e=plan.sea_e,
        sky_gradient=plan.sky_gradient,
        psf_sigma_px=plan.psf_sigma_px,
        roll_rate_rad_s=math.radians(plan.roll_rate_deg_s),
        exposure_s=plan.exposure_s,
        photon_noise=plan.photon_noise,
        read_noise_e=plan.read_noise_e,
        full_well_e=plan.full_well_e,
        output=plan.output,
        jpeg_quality=plan.jpeg_quality,
        field=plan.field,
    )


def _attitude(plan: LabPlan, geometry: CameraGeometry, rng: np.random.Generator | None) -> tuple[float, float]:
    roll = math.radians(plan.roll_deg)
    pitch = -plan_dip_rad(plan) if plan.pitch_deg is None else math.radians(plan.pitch_deg)
    if rng is not None:
        roll += math.radians(plan.roll_jitter_deg) * rng.uniform(-1.0, 1.0)
        pitch += plan.pitch_jitter_px / geometry.fy_px * rng.uniform(-1.0, 1.0)
    return roll, pitch


def _field_seed(seed: int | np.random.SeedSequence, stream: int = FIELD_STREAM) -> np.random.SeedSequence:
    # built, not spawned: spawning would change the seed's state and a second render of it
    if isinstance(seed, np.random.SeedSequence):
        return np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, stream), pool_size=seed.pool_size)
    return np.random.SeedSequence(seed, spawn_key=(stream,))


def render(plan: LabPlan, seed: int | np.random.SeedSequence = 0, jitter: bool = False, field_errors: bool = True) -> Rendering:
    """One image of the plan.

    Parameters
    ----------
    seed : int or SeedSequence
        Seeds every random part (the jitter, the waves, the noise; the field errors from a stream of
        their own, :data:`FIELD_STREAM`).
    jitter : bool
        Draw the attitude within the plan's jitter, as a Monte Carlo image does.
    field_errors : bool
        Draw the plan's field errors; False renders the same image (attitude, waves, noise) without them.

    Returns
    -------
    Rendering
        ``image`` (H, W) at the plan's scale, the plan's clutter drawn over it (no ``jpeg`` then),
        and ``truth`` (beta = roll + rotation [rad], pitch, dip [rad], the true row in each column
        [px]), see :mod:`app.models.horizon_render`.
    """
    geometry = plan_geometry(plan)
    rng = np.random.default_rng(seed)
    roll, pitch = _attitude(plan, geometry, rng if jitter else None)
    scene = _scene(plan, roll, pitch)
    if not field_errors:
        scene = replace(scene, field=NO_FIELD_ERRORS)
    shot = render_horizon(geometry, scene, rng, np.random.default_rng(_field_seed(seed)))
    if plan.clutter == "none":
        return shot
    clutter_rng = np.random.default_rng(_field_seed(seed, CLUTTER_STREAM))
    return replace(shot, image=add_clutter(shot.image, shot.truth.rows_px, plan.clutter, clutter_rng), jpeg=None)


def analytic_m_beta_rad(plan: LabPlan, errors: InputErrors | None = None) -> float:
    """eq. (3) for the camera as rendered (its scale), the geometric alpha convention.

    ``errors`` None: the paper's default one-pixel errors, eqs. (13)-(14).
    """
    geometry = plan_geometry(plan)
    cam = plan.camera
    chord = float(matrix_chord(cam.sensor_width_mm, cam.sensor_height_mm, math.radians(plan.rotation_deg)))
    pixel = cam.sensor_height_mm / geometry.height_px
    if errors is None:
        # one pixel at the edge point's own distance, as the planner's geometric convention takes it
        errors = default_input_errors(cam.sensor_width_mm, geometry.width_px, pixel, chord, cam.focal_length_mm, "geometric")
    return float(slope_mean_error(math.radians(plan.roll_deg), chord, cam.focal_length_mm, errors).total)


def _errors(shot: Rendering, geometry: CameraGeometry, method: str, edges) -> tuple[float, float, float]:
    try:
        fit = detect(shot.image, geometry, method, shot.truth.dip_rad, edges=edges)
    except HorizonNotFound:
        return math.nan, math.nan, math.nan
    return fit.beta_rad - shot.truth.beta_rad, fit.sigma_beta_rad, fit.pitch_rad - shot.truth.pitch_rad


def _one_image(plan: LabPlan, geometry: CameraGeometry, methods, seed: np.random.SeedSequence, paired: bool = False) -> dict:
    t0 = time.perf_counter()
    shot = render(plan, seed, jitter=True)
    t1 = time.perf_counter()
    edges = edge_points(shot.image, smooth_px=plan.smooth_px, subpixel=plan.subpixel)
    t2 = time.perf_counter()
    row = {"render": t1 - t0, "edges": t2 - t1, "wave": shot.wave_amplitude_px}
    for method in methods:
        t = time.perf_counter()
        row[method] = _errors(shot, geometry, method, edges) + (math.nan, math.nan)
        row[method + "_time"] = time.perf_counter() - t
    if paired:
        # the same attitude, waves and noise without the field errors: the difference is theirs alone
        base = render(plan, seed, jitter=True, field_errors=False)
        base_edges = edge_points(base.image, smooth_px=plan.smooth_px, subpixel=plan.subpixel)
        for method in methods:
            beta, _, pitch = _errors(base, geometry, method, base_edges)
            row[method] = row[method][:3] + (beta, pitch)
    return row


def _run_chunk(plan: LabPlan, methods: tuple[str, ...], seeds: list[np.random.SeedSequence], paired: bool = False) -> list[dict]:
    geometry = plan_geometry(plan)
    return [_one_image(plan, geometry, methods, s, paired) for s in seeds]


@dataclass(frozen=True)
class MonteCarloRun:
    """One run of a batch (:func:`monte_carlo_runs`): ``n`` images of ``plan``, image i seeded by
    ``SeedSequence(seed).spawn(n)[i]`` with the batch's seed; ``paired`` and ``chunk_size`` as in
    :func:`monte_carlo` (``chunk_size`` None: n / (4 workers), at most 25)."""

    plan: LabPlan
    n: int
    paired: bool = False
    chunk_size: int | None = None


def run_chunks(runs: Sequence[MonteCarloRun], seed: int, workers: int) -> list[tuple[int, int, list[np.random.SeedSequence]]]:
    """The batch's tasks, (run, first image, seeds), every run's in order and run after run: the same
    for the local pool and a cluster. ValueError for a run of more than :data:`MAX_IMAGES`."""
    chunks = []
    for index, run in enumerate(runs):
        if not 1 <= run.n <= MAX_IMAGES:
            raise ValueError(f"n must be between 1 and {MAX_IMAGES}")
        size = run.chunk_size or max(1, min(25, math.ceil(run.n / (4 * workers))))
        seeds = np.random.SeedSequence(seed).spawn(run.n)
        chunks += [(index, i, seeds[i : i + size]) for i in range(0, run.n, size)]
    return chunks


def checked_methods(methods: Sequence[str]) -> tuple[str, ...]:
    unknown = set(methods) - set(DETECTORS)
    if unknown:
        raise ValueError(f"unknown detectors {sorted(unknown)}; choose from {DETECTORS}")
    return tuple(methods)


def run_result(
    plan: LabPlan,
    methods: tuple[str, ...],
    results: dict[int, list[dict]],
    n: int,
    seed: int,
    workers: int,
    cancelled: bool,
    start: float,
) -> MonteCarloResult:
    """A run's result from its chunks' rows (by chunk index), on the local pool or a cluster alike."""
    rows = [row for index in sorted(results) for row in results[index]]
    geometry = plan_geometry(plan)
    mean_ms = lambda key: 1e3 * float(np.mean([r[key] for r in rows])) if rows else math.nan  # noqa: E731
    return MonteCarloResult(
        n_requested=n,
        n_done=len(rows),
        seed=seed,
        workers=workers,
        cancelled=cancelled,
        methods={m: statistics(m, rows) for m in methods},
        analytic_m_beta_rad=analytic_m_beta_rad(plan),
        width_px=geometry.width_px,
        height_px=geometry.height_px,
        wave_amplitude_px=float(rows[0]["wave"]) if rows else math.nan,
        render_ms=mean_ms("render"),
        edges_ms=mean_ms("edges"),
        wall_s=time.perf_counter() - start,
    )


def batch_results(
    runs: Sequence[MonteCarloRun],
    methods: tuple[str, ...],
    rows: dict[tuple[int, int], list[dict]],
    seed: int,
    workers: int,
    stopped: bool,
    start: float,
) -> list[MonteCarloResult]:
    """Each run's result from the batch's rows by (run, first image); a run is cancelled when the batch
    stopped before all its images were done."""
    results = []
    for index, run in enumerate(runs):
        mine = {i: r for (k, i), r in rows.items() if k == index}
        short = sum(len(r) for r in mine.values()) < run.n
        results.append(run_result(run.plan, methods, mine, run.n, seed, workers, stopped and short, start))
    return results


def monte_carlo_runs(
    runs: Sequence[MonteCarloRun],
    seed: int = 0,
    methods: Sequence[str] = DETECTORS,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    cancelled: Callable[[], bool] | None = None,
) -> list[MonteCarloResult]:
    """Several Monte Carlo runs as one queue of chunks on one warm pool (:func:`warm_pool`).

    The workers go from one run's chunks to the next's without waiting for a run's last chunk, so a
    lab job's plan and its sweep points cost the images alone. Each run's numbers are those of
    :func:`monte_carlo` on it. ``progress(done, total)`` counts the images of all runs; after a cancel
    no further chunk starts, and each run's result covers its images done (``cancelled`` on the runs
    left short). ``wall_s`` of every result: the batch until its results are assembled.
    """
    methods = checked_methods(methods)
    workers = max(1, os.cpu_count() or 1) if workers is None else max(1, int(workers))
    chunks = run_chunks(runs, seed, workers)
    total = sum(run.n for run in runs)
    rows: dict[tuple[int, int], list[dict]] = {}
    stop = False
    start = time.perf_counter()

    def finished(key: tuple[int, int], chunk_rows: list[dict]):
        rows[key] = chunk_rows
        if progress is not None:
            progress(sum(len(r) for r in rows.values()), total)

    if workers == 1:
        for index, first, chunk in chunks:
            if cancelled is not None and cancelled():
                stop = True
                break
            run = runs[index]
            finished((index, first), _run_chunk(run.plan, methods, chunk, run.paired))
    else:
        pool, fresh = warm_pool(workers), False
        queue, running = list(chunks), {}
        while queue or running:
            if cancelled is not None and cancelled():
                stop = True
            while queue and not stop and len(running) < 2 * workers:
                index, first, chunk = queue[0]
                run = runs[index]
                try:
                    future = pool.submit(_run_chunk, run.plan, methods, chunk, run.paired)
                except BrokenProcessPool:
                    # a process of the kept pool died while it waited (killed, out of memory): one new pool
                    drop_pool(workers, pool)
                    if fresh or running or rows:
                        raise
                    pool, fresh = warm_pool(workers), True
                    continue
                running[future] = queue.pop(0)[:2]
            if not running:
                break
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in done:
                try:
                    chunk_rows = future.result()
                except BrokenProcessPool:
                    drop_pool(workers, pool)  # a process died in this run: the next run starts a new pool
                    raise
                finished(running.pop(future), chunk_rows)
    return batch_results(runs, methods, rows, seed, workers, stop, start)


def monte_carlo(
    plan: LabPlan,
    n: int,
    seed: int = 0,
    methods: Sequence[str] = DETECTORS,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    cancelled: Callable[[], bool] | None = None,
    chunk_size: int | None = None,
    paired: bool = False,
) -> MonteCarloResult:
    """Render n images of the plan, run each detector on every one, and compare with the truth.

    Parameters
    ----------
    n : int
        Number of images, 1 to :data:`MAX_IMAGES`.
    seed : int
        Image i is seeded by ``SeedSequence(seed).spawn(n)[i]``, so the numbers do not depend on
        the number of workers or on the chunking.
    methods : sequence of str
        Detectors from :data:`app.models.horizon_detect.DETECTORS`.
    workers : int, optional
        Processes; default ``os.cpu_count()``. 1 runs in the calling process.
    progress : callable(done, total), optional
        Called after every finished chunk.
    cancelled : callable() -> bool, optional
        Polled between chunks; when it returns True no further chunk starts and the result covers
        the images done so far (``cancelled`` set when that is fewer than n).
    chunk_size : int, optional
        Images per task; default n / (4 workers), at most 25.
    paired : bool
        Also render every image without the plan's field errors (the same attitude, waves and
        noise) and measure what they alone add (:class:`MethodStats`); twice the work.

    Returns
    -------
    MonteCarloResult
    """
    run = MonteCarloRun(plan, n, paired, chunk_size)
    return monte_carlo_runs([run], seed, methods, workers, progress, cancelled)[0]
