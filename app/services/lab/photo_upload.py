"""A photo's horizon measured for the lab's upload and ``POST /api/v1/horizon/measure``: the header
read first, the decoding and the detection in a process of their own, the answer with what the line
rests on."""

import math

from app.catalog import CameraCatalog
from app.errors import InputError
from app.schemas import lab as s
from app.services.admission import PHOTOS
from app.services.cameras import resolve_camera
from app.services.lab.core import PhotoRefused
from app.services.lab.image_header import ImageHeaderError, read_header
from app.services.lab.photo import MAX_PHOTO_MEGAPIXELS, video_crops
from app.services.lab.photo_process import PhotoTimeout, measure_in_process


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
        sigma_roll_glitter_deg=math.degrees(q.sigma_roll_glitter_rad),
        sigma_pitch_glitter_deg=math.degrees(q.sigma_pitch_glitter_rad),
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
