"""Contract of the horizon image lab: a plan to render, detect and measure; its result; its jobs; a photo.

The lab renders N seeded images of what the planned camera would see (:mod:`app.models.horizon_render`),
runs the horizon detectors on each (:mod:`app.models.horizon_detect`) and compares the empirical
spread of beta with eq. (3) of Naus et al. (2019) and the planner's operating-point sigma. With none
of the field errors switched on (the default) the images are synthetic and clean, and the planner's
sigma is the paper's idealised budget; with any of them on, it is the field budget with those terms
alone (:class:`FieldCheck`).
"""

from typing import Annotated, Literal

from pydantic import AfterValidator, BeforeValidator, Field

from app.models import field_budget as fb
from app.models import horizon_detect
from app.models.horizon_detect import DETECTORS, PHOTO_DETECTORS
from app.models.horizon_render import CLUTTER, DISTORTION_CORRELATION_WIDTHS
from app.schemas.camera import CameraSummary
from app.schemas.common import ApiModel, CameraRef, FocalLengthMm, ResultModel, example
from app.schemas.operating_point import Budget, OperatingHeightM, OperatingPointResult, SeaOptions
from app.schemas.plots import PlotData

MAX_IMAGES = 2000
"""Most images of one run (the lab core's own bound, :data:`app.services.lab.core.MAX_IMAGES`)."""
MAX_PHOTO_BYTES = 64 * 2**20
"""Largest photo file read (a 50-megapixel TIFF of 8-bit grey, or a JPEG of any quality at 50 MP). [bytes]"""
MAX_SCALE = 1.0
MIN_SCALE = 0.05

Method = Literal[DETECTORS]  # type: ignore[valid-type]
METHOD_LABELS = {
    "two_point": "Two edge points (the paper's, eq. 1)",
    "line_fit": "Line fit along every column",
    "robust": "RANSAC line and refit",
    "curve_fit": "Curved horizon of known dip",
}
PhotoMethod = Literal[PHOTO_DETECTORS]  # type: ignore[valid-type]
PHOTO_METHOD_LABELS = {"sea_sky": "Sky-sea boundary (region model, robust to clutter)", **METHOD_LABELS}
PHOTO_QUALITY_GATES = {
    "inlier_fraction": horizon_detect.MIN_INLIER_FRACTION,
    "span_fraction": horizon_detect.MIN_SPAN_FRACTION,
    "residual_rms_px": horizon_detect.MAX_RESIDUAL_RMS_PX,
    "separation": horizon_detect.MIN_SEPARATION,
}
"""The quality a photo's line must reach (:func:`app.models.horizon_detect.assess`), shown beside its figures."""
JobState = Literal["queued", "running", "done", "cancelled", "failed"]


def _flag_not_number(value):
    # JSON true/false and a form's text ("true", "False", "on") read as flags; a number does not
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        raise ValueError("true or false is required here, not a number")
    return value


FlagBool = Annotated[bool, BeforeValidator(_flag_not_number)]


class MethodList(list):
    """The detectors of a plan; as text (a query string, a report's inputs) the comma-separated names."""

    def __str__(self) -> str:
        return ",".join(self)


def _split_methods(value):
    # a form and a query string carry the list as one comma-separated value
    if isinstance(value, str):
        return [v.strip() for v in value.split(",") if v.strip()]
    return value


def _unique_methods(value: list[str]) -> MethodList:
    if len(set(value)) != len(value):
        raise ValueError("each detector once")
    return MethodList(value)


Methods = Annotated[
    list[Method],
    BeforeValidator(_split_methods),
    AfterValidator(_unique_methods),
    Field(
        min_length=1,
        max_length=len(DETECTORS),
        description=f"Detectors to run, from {', '.join(DETECTORS)}; a list, or one comma-separated text.",
    ),
]


class LabRequest(SeaOptions):
    """A camera, where it flies and what it sees; the lab renders ``n`` images of it. POST /api/v1/lab/analysis
    answers a small run at once (at most 50 images and 20 megapixels, the sweep included) and refuses a larger
    one with a 422 that points to POST /api/v1/lab/jobs; the horizon must fall inside the frame (roll, pitch)."""

    model_config = example({"camera": "dji-fc220", "n": 10, "scale": 0.1, "methods": ["robust"]})

    camera: CameraRef = "dji-fc220"
    focal_length_mm: FocalLengthMm = None
    k1: float = Field(0.0, ge=-1.0, le=1.0, description="Brown-Conrady radial distortion k1 (normalised coordinates). [-]")
    k2: float = Field(0.0, ge=-1.0, le=1.0, description="Brown-Conrady radial distortion k2. [-]")
    p1: float = Field(0.0, ge=-0.05, le=0.05, description="Brown-Conrady tangential distortion p1. [-]")
    p2: float = Field(0.0, ge=-0.05, le=0.05, description="Brown-Conrady tangential distortion p2. [-]")
    height_m: OperatingHeightM = 50.0
    roll_deg: float = Field(
        2.0, ge=-30, le=30, description="Roll of the vehicle; each image draws it within +-0.5 deg of this. [deg]"
    )
    pitch_deg: float | None = Field(
        None, ge=-30, le=30, description="Pitch of the optical axis; empty: on the horizon (minus the dip). [deg]"
    )
    rotation_deg: float = Field(0.0, ge=-45, le=45, description="Rotation of the matrix about the optical axis. [deg]")
    visibility_m: float | None = Field(
        None, ge=500, le=1_000_000, description="Meteorological visibility (haze); empty: clear air. [m]"
    )
    psf_sigma_px: float = Field(1.0, ge=0, le=10, description="Lens blur: standard deviation of a Gaussian PSF. [px]")
    roll_rate_deg_s: float = Field(0.0, ge=0, le=200, description="Roll rate during the exposure (motion blur). [deg/s]")
    exposure_s: float = Field(0.002, ge=0, le=0.1, description="Exposure time. [s]")
    photon_noise: FlagBool = Field(True, description="Poisson photon noise on the sky and sea radiance.")
    read_noise_e: float = Field(3.0, ge=0, le=200, description="Read noise of the sensor. [e-]")
    jpeg_quality: int | None = Field(None, ge=10, le=100, description="JPEG compression of every image; empty: none. [-]")
    scale: float = Field(
        0.25, ge=MIN_SCALE, le=MAX_SCALE, description="Rendering scale: the fraction of the camera's pixel counts. [-]"
    )
    n: int = Field(200, ge=2, le=MAX_IMAGES, description="Images of the Monte Carlo run. [-]")
    seed: int = Field(0, ge=0, le=2**32 - 1, description="Seed of every random part (attitude jitter, waves, noise). [-]")
    methods: Methods = Field(default_factory=lambda: MethodList(DETECTORS))
    clutter: Literal[CLUTTER] = Field(
        "none",
        description="Clutter drawn over every image (a coast, a ship, a bow, glitter; app.models.horizon_render.add_clutter), "
        "so the run's sigma shows what it costs.",
    )
    # the field budget's detector terms, as the renderer draws them (app.models.horizon_render.FieldErrors); 0 switches one off
    wobble_arcmin: float = Field(
        0.0,
        ge=0,
        le=30,
        description="Refraction wobble: sigma of the horizon's apparent elevation, "
        "Gaussian-correlated over azimuth, drawn per image; 0: none. [arcmin]",
    )
    wobble_correlation_deg: float = Field(
        fb.WOBBLE_CORRELATION_DEG, ge=0.1, le=180, description="Correlation angle of the wobble, rho = exp(-(x / c)^2). [deg]"
    )
    distortion_residual_px: float = Field(
        0.0,
        ge=0,
        le=20,
        description="Residual lens distortion: sigma of a smooth field moving "
        "the image along the columns, drawn per image, in rendered pixels; 0: none. [px]",
    )
    distortion_correlation_pct: float = Field(
        100 * DISTORTION_CORRELATION_WIDTHS,
        ge=5,
        le=400,
        description="Correlation length of that field along the horizon, in % of the image width. [%]",
    )
    readout_ms: float = Field(
        0.0,
        ge=0,
        le=500,
        description="Rolling shutter: readout time of the frame, top row to bottom; "
        "each image's time stamp falls anywhere within it; 0: a global shutter. [ms]",
    )
    rms_roll_rate_deg_s: float = Field(
        fb.UAV_RATE_DEG_S,
        ge=0,
        le=200,
        description="RMS roll rate during the readout; each image draws its rate from a normal law. [deg/s]",
    )
    rms_pitch_rate_deg_s: float = Field(
        fb.UAV_RATE_DEG_S, ge=0, le=200, description="RMS pitch rate during the readout, drawn likewise. [deg/s]"
    )
    principal_point_sigma_px: float = Field(
        0.0,
        ge=0,
        le=100,
        description="Principal point the detector is not told: sigma of "
        "each coordinate's offset from the image centre, drawn per image, in rendered pixels; 0: none. [px]",
    )


class MethodResult(ResultModel):
    """One detector over the run; errors are detected minus true beta."""

    method: Method
    label: str
    n_ok: int = Field(description="Images where it found the horizon.")
    n_failed: int = Field(description="Images where it did not.")
    bias_deg: float | None = Field(description="Null when no image gave a detection. Mean error of beta. [deg]")
    std_deg: float | None = Field(
        description="Null when no image gave a detection. Standard deviation of the error of beta: the empirical m_beta. [deg]"
    )
    rms_deg: float | None = Field(description="Null when no image gave a detection. Root mean square error of beta. [deg]")
    mean_sigma_deg: float | None = Field(
        description="Null when no image gave a detection. Mean of the detector's own residual-based sigma of beta. [deg]"
    )
    pitch_bias_deg: float | None = Field(
        description="Null when no image gave a detection. Mean error of the pitch read from the horizon's position. [deg]"
    )
    pitch_std_deg: float | None = Field(
        description="Null when no image gave a detection. Standard deviation of that pitch error. [deg]"
    )
    ratio_to_eq3: float | None = Field(
        description="Null when no image gave a detection. std_deg / eq. (3)'s m_beta for the rendered pixels. [-]"
    )
    detect_ms: float | None = Field(
        description="Null when no image gave a detection. Mean time of the detector per image, edge search apart. [ms]"
    )


class FieldCheck(ResultModel):
    """One detector and one angle with the field errors switched on, beside the planner's field budget for the same plan
    (the rendered terms on, the others zero). Uncertainties are the Monte Carlo's own standard errors."""

    method: Method
    label: str
    axis: Literal["roll", "pitch"]
    detector: str = Field(description="The field budget's detector it is compared with: two_point, or line_fit for every fit.")
    measured_deg: float | None = Field(description="sigma over the run, the field errors on. [deg]")
    measured_se_deg: float | None = Field(description="Its standard error. [deg]")
    planner_deg: float = Field(description="The planner's field sigma of the same plan. [deg]")
    ratio: float | None = Field(description="measured / planner. [-]")
    agrees: bool = Field(description="Within two standard errors of the planner.")
    added_deg: float | None = Field(
        description="What the field errors alone add: sqrt(var with - var without) over the same images "
        "rendered without them. [deg]"
    )
    added_se_deg: float | None = Field(description="Its standard error. [deg]")
    planner_terms_deg: float = Field(description="The planner's rendered terms alone, combined. [deg]")
    terms_deg: dict[str, float] = Field(
        description="Each rendered term of the planner (principal_point, distortion, rolling_shutter, wobble). [deg]"
    )
    terms_agree: bool = Field(description="added_deg within two standard errors of planner_terms_deg.")
    baseline_deg: float | None = Field(description="sigma of the same images without the field errors. [deg]")
    planner_rest_deg: float = Field(description="The rest of the planner's sigma (pixel, waves, focal length), combined. [deg]")
    verdict: str = Field(description="Agreement, or by how much and why not, in one sentence.")


class SweepPoint(ResultModel):
    """One plan of the sweep: the plan's camera at another sea state or height, fewer images."""

    sweep: Literal["sea_state", "height"]
    sea_state: int | None = Field(description="Douglas sea state; None for a typed wave height.")
    wave_height_m: float
    height_m: float
    n: int
    std_deg: dict[str, float | None] = Field(description="Empirical m_beta per detector; null where it found no horizon. [deg]")
    operating_point_sigma_deg: float = Field(description="The planner's roll sigma here, for the rendered pixels. [deg]")
    wave_amplitude_px: float = Field(description="Image of the wave height at the horizon distance, f L / d. [px]")


class LabResult(ResultModel):
    camera: CameraSummary
    width_px: int = Field(description="Width of the rendered images. [px]")
    height_px: int = Field(description="Height of the rendered images. [px]")
    scale: float
    n_requested: int
    n_done: int
    cancelled: bool = Field(description="Stopped early: the statistics cover n_done images, the sweep what was done by then.")
    seed: int
    workers: int
    sea_description: str
    wave_height_m: float
    height_m: float
    dip_deg: float
    horizon_distance_m: float
    wave_amplitude_px: float = Field(description="f L_wave / d at the rendered scale. [px]")
    sagitta_px: float = Field(description="Bow of the rendered horizon across the frame. [px]")
    analytic_m_beta_deg: float = Field(description="eq. (3) with one-pixel errors for the pixels rendered. [deg]")
    operating_point_sigma_deg: float = Field(
        description="The planner's roll sigma of the same plan, for the pixels rendered. [deg]"
    )
    budget: Budget = Field(
        description="The planner's budget compared with: 'paper' (no field error rendered) or 'field' "
        "(the rendered terms on, boresight, sync, exposure, dip anomaly and the detector's correlated error zero)."
    )
    operating_point: OperatingPointResult
    field_check: list[FieldCheck] = Field(
        description="With field errors on: each detector's roll and pitch sigma beside the field budget."
    )
    methods: list[MethodResult]
    best_method: Method | None
    headline: str = Field(description="What a real detector delivers here, in one sentence.")
    findings: list[str] = Field(description="What the run confirms or contradicts in the paper's model.")
    sweep: list[SweepPoint]
    plots: list[PlotData]
    render_ms: float = Field(description="Mean time to render one image. [ms]")
    edges_ms: float = Field(description="Mean time of the edge search all detectors share, per image. [ms]")
    wall_s: float = Field(description="Wall time of the run, sweep included. [s]")


class JobStatus(ResultModel):
    """A background run of the lab; ``result`` once it is done (or cancelled: what was done by then)."""

    id: str = Field(description="Random token naming the job.")
    status: JobState
    done: int = Field(description="Images rendered and measured so far, sweep included.")
    total: int
    progress: float = Field(description="done / total. [-]")
    cancel_requested: bool
    error: str | None = None
    result: LabResult | None = None
    cancel_token: str | None = Field(
        None,
        description="Only in the answer to the client that created the job: send it as "
        "X-Job-Token to cancel the job. A client that joined the job by posting the same plan "
        "can read it, not cancel it.",
    )


class PhotoRequest(ApiModel):
    """How to read a photo's horizon (the file travels beside these fields)."""

    camera: CameraRef = Field(description="A catalog id, or a custom camera (as JSON text in a multipart form).")
    focal_length_mm: FocalLengthMm = None
    height_m: float = Field(0.0, ge=0, le=10_000, description="Camera height, for the dip in the pitch; 0: the horizontal. [m]")
    rotation_deg: float = Field(
        0.0, ge=-45, le=45, description="Rotation of the matrix about the optical axis, taken off beta. [deg]"
    )
    method: PhotoMethod = Field(
        "sea_sky",
        description="Detector; by default the sky-sea boundary, made for real photos with land, ships, a bow, glitter or haze.",
    )
    k1: float = Field(
        0.0,
        ge=-1.0,
        le=1.0,
        description=(
            "Brown-Conrady radial distortion k1 at the photo's scale (normalised coordinates); "
            "the edge points are undistorted before the fit. [-]"
        ),
    )
    k2: float = Field(0.0, ge=-1.0, le=1.0, description="Brown-Conrady radial distortion k2. [-]")
    p1: float = Field(0.0, ge=-0.05, le=0.05, description="Brown-Conrady tangential distortion p1. [-]")
    p2: float = Field(0.0, ge=-0.05, le=0.05, description="Brown-Conrady tangential distortion p2. [-]")


class PhotoResult(ResultModel):
    """A photo's horizon and what it rests on. A photo below the quality gates of
    :func:`app.models.horizon_detect.assess` is a 422 saying why, for every method: too few columns
    on the line (MIN_INLIER_FRACTION), open sea over too short a stretch (MIN_SPAN_FRACTION),
    residuals too large (MAX_RESIDUAL_RMS_PX), sky and sea too alike (MIN_SEPARATION, sea_sky)."""

    camera_name: str
    method: PhotoMethod
    roll_deg: float = Field(description="Roll: the horizon slope minus the rotation. [deg]")
    pitch_deg: float = Field(description="Pitch from the horizon's vertical position and the dip. [deg]")
    sigma_roll_deg: float = Field(
        description="Standard error of the roll from the residuals, their part correlated along the horizon included. [deg]"
    )
    sigma_pitch_deg: float = Field(
        description="Standard error of the pitch from the residuals, their correlated part included. [deg]"
    )
    sigma_roll_correlated_deg: float = Field(
        description="The part of sigma_roll_deg the residuals correlated along the horizon give "
        "(it adds in quadrature to the white part's). [deg]"
    )
    sigma_pitch_correlated_deg: float = Field(description="The part of sigma_pitch_deg the correlated residuals give. [deg]")
    sigma_roll_glitter_deg: float = Field(
        0.0,
        description="The part of sigma_roll_deg that glitter up to the horizon adds: zero unless the line is the sky's "
        "lower edge over glitter, whose roll read on the shared shore photos departs from the same view's clean frames "
        "by this much (app.models.horizon_quality.GLITTER_ROLL_DEG). [deg]",
    )
    sigma_pitch_glitter_deg: float = Field(
        0.0,
        description="The part of sigma_pitch_deg that glitter up to the horizon adds: the row by which such a line lay "
        "over the same view's clean horizon on the shared photos (app.models.horizon_quality.GLITTER_ROW_SHARE). [deg]",
    )
    line_px: tuple[tuple[float, float], tuple[float, float]] = Field(
        description="The detected line on the first and last columns, ((0, row), (W-1, row)). [px]"
    )
    n_points: int = Field(description="Edge points the fit used.")
    n_inliers: int = Field(description="Columns whose edge point lies within 2 px of the line.")
    inlier_fraction: float = Field(description="n_inliers over the image width. [-]")
    open_sea_px: tuple[float, float] = Field(description="First and last column where the line has open sea below the sky. [px]")
    open_fraction: float = Field(description="Share of the columns where it does. [-]")
    residual_rms_px: float = Field(description="Root mean square of the inliers' residuals. [px]")
    sigma_white_px: float = Field(description="Part of the residuals independent from column to column. [px]")
    sigma_correlated_px: float = Field(description="Low-frequency part of the residuals, correlated along the horizon. [px]")
    correlation_length_px: float = Field(description="1/e length of that correlation along the horizon. [px]")
    separation: float | None = Field(
        description="Null except for sea_sky. Sky and sea beside the line, in pooled standard deviations (Fisher's distance). [-]"
    )
    residuals_px: list[float] = Field(description="Residual of each point used, along the column. [px]")
    width_px: int
    height_px: int
    format: str
