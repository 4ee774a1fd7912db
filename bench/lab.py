"""The lab's background job against its bare loop: what the job costs beyond rendering and detecting.

The bare loop renders and detects every image the job renders (the plan's ``n`` and the sweep's, the
same seeds, so the same images: its standard deviations must equal the job's, and the row says when
they do not) with :func:`app.services.lab.core.render`, :func:`app.models.horizon_edges.edge_points`
and :func:`app.models.horizon_detect.detect` in a plain loop in this process, OpenCV on one thread as
in a pool worker: no job, no pool, no database, no result assembly. The job is what a user runs: POST
``/api/v1/lab/jobs``, then GET its ``Location`` until it is done (every :data:`POLL_S`), on the bench's
server, whose pool has as many processes as cores. Like is compared with like by dividing the bare loop
by the job's pool workers: the target (<= 1.2x) is read against that. Runs alternate (job, bare, job,
bare, ...) so that both see the same load; each job a new seed, past the result cache.

Beside the wall clock, the processor time: the bare loop's own, and the job's in every process under
this one (the server, its fork server and the pool workers it forks and reaps). On a machine whose
other work swings the load, the processor time says what the job costs beyond the images; the wall
clock what a user waits. The bare loop runs with glibc's malloc as it comes; the pool's processes keep
the heap an image frees for the next (:func:`app.services.lab.core._keep_heap`), which is why the job
can take less processor time than its bare loop.
"""

import math
import os
import secrets
import statistics
import time
from dataclasses import replace

import cv2
import httpx
import numpy as np

from app.deps import load_catalog
from app.models.horizon_detect import HorizonNotFound, detect
from app.models.horizon_edges import edge_points
from app.schemas.lab import LabRequest
from app.services import lab
from app.services.lab.core import plan_geometry, render
from app.settings import get_settings

Row = tuple[str, str, str, str]

JOB = {"camera": "dji-fc220", "n": 200, "scale": 0.25}
"""The lab page's default plan (200 images at quarter scale), the row of the performance targets."""
PAIRS = 3
"""Job and bare-loop runs, alternated (three: the median leaves out the first job of a fresh server, which
starts its pool); a pair takes 20 to 60 s on two cores, by their load."""
POLL_S = 0.25
"""How often the bench asks for the job's status (the lab page asks every 500 ms). [s]"""


def _ticks(pid: int) -> int:
    """Processor time of a process and of its reaped children. [clock ticks]"""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return 0
    return sum(int(x) for x in fields[11:15])  # utime, stime, cutime, cstime


def descendants_cpu_s() -> float:
    """Processor time of every living process under this one, each with its reaped children. [s]"""
    parents = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    parents[int(entry)] = int(f.read().rsplit(")", 1)[1].split()[1])
            except OSError:
                pass
    mine, grew = {os.getpid()}, True
    while grew:
        more = {pid for pid, ppid in parents.items() if ppid in mine} - mine
        mine |= more
        grew = bool(more)
    mine.discard(os.getpid())
    return sum(_ticks(pid) for pid in mine) / os.sysconf("SC_CLK_TCK")


def _plans(req: LabRequest):
    """(plan, images) of every Monte Carlo run the job makes: the plan's own, then each sweep point's."""
    camera, plan, work = lab.prepare(load_catalog(get_settings().cameras_dir), req)
    runs = [(plan, req.n)]
    for spec in work.sweep:
        if (spec.wave_height_m, spec.height_m) != (plan.wave_height_m, plan.height_m):
            runs.append((replace(plan, wave_height_m=spec.wave_height_m, height_m=spec.height_m), work.sweep_images))
    return runs


def bare_loop(req: LabRequest) -> tuple[float, float, int, dict[str, float]]:
    """Seconds and processor seconds to render and detect every image of the job in one process; the
    images; the plan's sigma per detector. [s], [s], [-], [deg]"""
    runs = _plans(req)
    threads = cv2.getNumThreads()
    cv2.setNumThreads(1)
    try:
        t0, c0 = time.perf_counter(), time.process_time()
        errors = {m: [] for m in req.methods}
        for index, (plan, n) in enumerate(runs):
            geometry = plan_geometry(plan)
            for seed in np.random.SeedSequence(req.seed).spawn(n):
                shot = render(plan, seed, jitter=True)
                edges = edge_points(shot.image, smooth_px=plan.smooth_px, subpixel=plan.subpixel)
                for method in req.methods:
                    try:
                        beta = detect(shot.image, geometry, method, shot.truth.dip_rad, edges=edges).beta_rad
                    except HorizonNotFound:
                        beta = math.nan
                    if index == 0:
                        errors[method].append(beta - shot.truth.beta_rad)
        seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    finally:
        cv2.setNumThreads(threads)
    sigma = {m: math.degrees(float(np.nanstd(e, ddof=1))) for m, e in errors.items()}
    return seconds, cpu, sum(n for _, n in runs), sigma


def run_job(client: httpx.Client, body: dict) -> tuple[float, float, dict]:
    """Seconds from the POST to the GET that says done, the processor seconds of the processes under
    this one meanwhile, and the job's status with its result."""
    t0, c0 = time.perf_counter(), descendants_cpu_s()
    response = client.post("/api/v1/lab/jobs", json=body)
    response.raise_for_status()
    status = response.json()
    while status["status"] not in ("done", "cancelled", "failed"):
        time.sleep(POLL_S)
        status = client.get(f"/api/v1/lab/jobs/{status['id']}").json()
    return time.perf_counter() - t0, descendants_cpu_s() - c0, status


def _same(job: dict, sigma: dict[str, float]) -> bool:
    return all(math.isclose(m["std_deg"], sigma[m["method"]], rel_tol=1e-9, abs_tol=1e-12) for m in job["result"]["methods"])


def lab_rows(client: httpx.Client, pairs: int = PAIRS) -> list[Row]:
    jobs, job_cpus, inside, bares, bare_cpus = [], [], [], [], []
    workers, images, same = 0, 0, True
    for _ in range(pairs):
        body = {**JOB, "seed": secrets.randbelow(2**32)}
        seconds, cpu, job = run_job(client, body)
        if job["status"] != "done":
            return [("lab job of 200 images at 0.25 scale", f"job {job['status']}: {job.get('error')}", "-", "≤ 1.2x")]
        jobs.append(seconds)
        job_cpus.append(cpu)
        inside.append(job["result"]["wall_s"])
        workers = job["result"]["workers"]
        bare, bare_cpu, images, sigma = bare_loop(LabRequest(**body))
        bares.append(bare)
        bare_cpus.append(bare_cpu)
        same = same and _same(job, sigma)
    med = statistics.median
    job_s, bare_s, per_worker, run_s = med(jobs), med(bares), med(bares) / workers, med(inside)
    job_cpu, bare_cpu = med(job_cpus), med(bare_cpus)
    label = f"lab: {images} images at 0.25 scale (200 + the sweep's)"
    return [
        (f"{label}, bare render + detect loop, one process", f"{bare_s:8.2f} s", "-", "-"),
        (f"{label}, bare loop / {workers} pool workers", f"{per_worker:8.2f} s", "1.00x", "baseline"),
        (
            f"{label}, the job: POST, poll until done ({workers} workers)" + ("" if same else " NOT THE SAME NUMBERS"),
            f"{job_s:8.2f} s",
            f"{job_s / per_worker:5.2f}x",
            "≤ 1.2x",
        ),
        (f"{label}, the job's run inside the server (its wall_s)", f"{run_s:8.2f} s", f"{run_s / per_worker:5.2f}x", "-"),
        (f"{label}, the job against the one-process bare loop", f"{job_s:8.2f} s", f"{job_s / bare_s:5.2f}x", "-"),
        (f"{label}, processor time: bare loop", f"{bare_cpu:8.2f} s", "1.00x", "baseline"),
        (f"{label}, processor time: the job, every process", f"{job_cpu:8.2f} s", f"{job_cpu / bare_cpu:5.2f}x", "-"),
    ]
