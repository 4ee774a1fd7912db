"""The lab's API routes beside the registry's ``POST /api/v1/lab/analysis`` (a small run at once):

- ``POST /lab/jobs`` starts a background run (202, or 200 with the result of a plan already run),
  ``GET /lab/jobs/{id}`` tells its progress and, once done, its result, ``DELETE`` cancels it;
- ``POST /horizon/measure``: a photo (multipart) in, roll and pitch from its horizon out. A registry
  part takes a JSON body, so this one is a plain route.
"""

import json

from fastapi import APIRouter, File, Form, Header, HTTPException, UploadFile
from fastapi.concurrency import run_in_threadpool
from fastapi.exceptions import RequestValidationError
from pydantic import ValidationError

from app.api import ResultResponse
from app.api.analyses import IncludeQuery
from app.deps import Catalog
from app.errors import InputError
from app.schemas.common import FROM_TEXT, ErrorResponse
from app.schemas.lab import MAX_PHOTO_BYTES, JobStatus, LabRequest, PhotoRequest, PhotoResult
from app.schemas.plots import without_plots
from app.services import lab
from app.services.lab.jobs import JOBS, Job, JobsBusy, NotOwner

router = APIRouter()

JOB_RESPONSES = {404: {"model": ErrorResponse, "description": "No such job (jobs are forgotten a while after they end)."}}


def _status(job: Job, include: str | None) -> JobStatus:
    status = lab.job_status(job)
    if status.result is not None and include != "plots":
        status = status.model_copy(update={"result": without_plots(status.result)})
    return status


def _job(job_id: str) -> Job:
    job = JOBS.get(job_id)
    if job is None:
        raise HTTPException(404, "no such lab job (jobs are forgotten a while after they end): start the plan again")
    return job


@router.post(
    "/lab/jobs",
    tags=["lab"],
    status_code=202,
    response_model=JobStatus,
    operation_id="lab_jobs_start",
    summary="Start a background lab run of the plan (the result at once for a plan already run)",
    responses={
        200: {"model": JobStatus, "description": "The plan was run before: the job is done, with its result."},
        429: {
            "model": ErrorResponse,
            "description": "This client address already has its job queued or running: try again after Retry-After.",
        },
        503: {"model": ErrorResponse, "description": "Every slot runs and the queue is full: try again after Retry-After."},
    },
)
def start_job(req: LabRequest, catalog: Catalog, include: IncludeQuery = None) -> ResultResponse:
    try:
        job = lab.start_job(catalog, req)
    except JobsBusy as exc:
        raise HTTPException(exc.status, str(exc), headers={"Retry-After": str(exc.retry_after_s)}) from None
    return ResultResponse(
        _status(job, include),
        status_code=200 if job.status == "done" else 202,
        headers={"Location": f"/api/v1/lab/jobs/{job.id}"},
    )


@router.get(
    "/lab/jobs/{job_id}",
    tags=["lab"],
    response_model=JobStatus,
    responses=JOB_RESPONSES,
    operation_id="lab_jobs_get",
    summary="A lab job's status and progress; its result once done (or cancelled: what was done by then)",
)
def get_job(job_id: str, include: IncludeQuery = None) -> ResultResponse:
    return ResultResponse(_status(_job(job_id), include))


@router.delete(
    "/lab/jobs/{job_id}",
    tags=["lab"],
    response_model=JobStatus,
    responses={
        **JOB_RESPONSES,
        403: {
            "model": ErrorResponse,
            "description": "Without the creator's X-Job-Token: a job is cancelled by the client that started it.",
        },
    },
    operation_id="lab_jobs_cancel",
    summary="Cancel a lab job: a queued one at once, a running one after the images in progress",
)
def cancel_job(
    job_id: str,
    include: IncludeQuery = None,
    token: str | None = Header(None, alias="X-Job-Token", description="The cancel_token the job's creator was given."),
) -> ResultResponse:
    _job(job_id)
    try:
        job = JOBS.cancel(job_id, token)
    except NotOwner as exc:
        raise HTTPException(403, str(exc)) from None
    return ResultResponse(_status(job, include))


def _photo_request(camera: str, **fields: str | None) -> PhotoRequest:
    data: dict = {k: v for k, v in fields.items() if v not in (None, "")}
    text = camera.strip()
    try:
        # a custom camera travels as JSON text in its form field
        data["camera"] = json.loads(text) if text.startswith("{") else text
        return PhotoRequest.model_validate(data, context=FROM_TEXT)
    except json.JSONDecodeError as exc:
        raise RequestValidationError(
            [{"loc": ("body", "camera"), "msg": f"a camera id or a JSON object: {exc}", "type": "json_invalid"}]
        ) from None
    except ValidationError as exc:
        raise RequestValidationError(
            [{"loc": ("body", *e["loc"]), "msg": e["msg"], "type": e["type"]} for e in exc.errors()]
        ) from None


@router.post(
    "/horizon/measure",
    tags=["horizon"],
    response_model=PhotoResult,
    operation_id="horizon_measure",
    summary="Roll and pitch from the horizon of a photo (JPEG, PNG or TIFF, at most 50 MP); nothing is stored",
    responses={
        422: {
            "model": ErrorResponse,
            "description": "Not an image, truncated, over 50 MP, not the camera's aspect, no horizon or one "
            "below the documented quality (the message says why: land or ships over the horizon, glitter, haze), or a bad field.",
        }
    },
)
async def measure_photo(
    catalog: Catalog,
    file: UploadFile = File(description="The photo: JPEG, PNG or TIFF."),
    camera: str = Form(description="A catalog id (GET /api/v1/cameras), or a custom camera as a JSON object."),
    focal_length_mm: str | None = Form(None, description="Focal length of a zoom setting. [mm]"),
    height_m: str | None = Form(None, description="Camera height above the sea, for the dip in the pitch; default 0. [m]"),
    rotation_deg: str | None = Form(None, description="Rotation of the matrix about the optical axis. [deg]"),
    method: str | None = Form(None, description="Detector: sea_sky (default), two_point, line_fit, robust or curve_fit."),
    k1: str | None = Form(
        None, description="Brown-Conrady k1 of the lens at the photo's scale; the edge points are undistorted before the fit. [-]"
    ),
    k2: str | None = Form(None, description="Brown-Conrady k2. [-]"),
    p1: str | None = Form(None, description="Brown-Conrady p1. [-]"),
    p2: str | None = Form(None, description="Brown-Conrady p2. [-]"),
) -> ResultResponse:
    req = _photo_request(
        camera,
        focal_length_mm=focal_length_mm,
        height_m=height_m,
        rotation_deg=rotation_deg,
        method=method,
        k1=k1,
        k2=k2,
        p1=p1,
        p2=p2,
    )
    data = await file.read(MAX_PHOTO_BYTES + 1)
    if len(data) > MAX_PHOTO_BYTES:
        raise InputError(("file",), f"the file is over the {MAX_PHOTO_BYTES // 2**20} MB a photo may have", "photo_too_large")
    # decoding and detection run on the lab's own threads, with a time limit; this thread only waits
    result, _ = await run_in_threadpool(lab.measure, catalog, req, data)
    return ResultResponse(result)
