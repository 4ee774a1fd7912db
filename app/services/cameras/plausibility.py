"""Whether an imported camera is like a real one: refused where no real camera is (:func:`refusal`),
flagged where few are (:func:`flags_of`); each threshold is a constant here with its basis."""

from dataclasses import dataclass

import numpy as np

from app.models.camera import field_of_view
from app.schemas.camera_import import (
    CameraFlag,
    ImportedCamera,
)
from app.schemas.common import CustomCamera
from app.services.cameras.import_safety import (
    CameraImportError,
)

# --- plausibility: refused where no real camera is, flagged where few are ------------------------

FOV_FLAG_DEG = 120.0
"""Widest angle of view across the longer side of the image imported without a flag. Few rectilinear
lenses pass it (the widest, a 9 mm on full frame, gives 2 atan(36 / 18) = 127 deg); a wider entry is
mostly a fisheye, whose edge the pinhole model misplaces, or a focal length in the wrong unit. [deg]"""
FOV_REFUSE_DEG = 160.0
"""Angle of view refused: no rectilinear lens reaches it, and at 80 deg off axis a pinhole image
stretches a pixel's footprint 1 / cos^2(80 deg) = 33 times the centre's. [deg]"""
PIXEL_ASPECT_FLAG = 0.02
"""Pixel pitches along a row and a column (or fx and fy) that differ by more than this are flagged.
Sensors have square pixels; sizes published to three figures differ by up to 1.7 % from rounding
alone (6.17 x 4.55 mm on 4000 x 3000 px, in QGroundControl's own list), so 2 % is past rounding. [-]"""
PIXEL_ASPECT_REFUSE = 2.0
"""Ratio of the larger pixel pitch to the smaller refused: no sensor has pixels twice as tall as wide,
so one of the four sizes is wrong, and the planner's pixel size l (the height over the rows, Naus
2019 eq. 4) would be off by a factor of two or more. [-]"""
PIXEL_FLAG_UM = 1.0
"""Pixel pitch flagged below: only phone sensors have such pixels, smaller than any lens' diffraction
spot (2.44 lambda N = 2.4 µm at 550 nm and f/1.8), so a one-pixel error overstates the accuracy; on a
survey camera it is more often a sensor size in the wrong unit. [µm]"""
PIXEL_REFUSE_UM = 0.5
"""Pixel pitch refused below: smaller than the smallest pixel made (0.56 µm, 2022 phone sensors) and
than a wavelength of visible light. [µm]"""
FOCAL_PER_DIAGONAL_FLAG = 25.0
"""Focal length over the sensor diagonal flagged above: the longest drone zoom cameras reach 13 (the
DJI Zenmuse H20's 119.94 mm on a 9.3 mm diagonal, in the catalog) to 20 (30x zooms on 1/2.8-inch
sensors). A short focal length for the sensor is the angle-of-view check's. [-]"""


@dataclass(frozen=True)
class Geometry:
    """What the plausibility checks look at, from millimetres (a camera) or pixels (a calibration)."""

    fov_deg: float
    """Angle of view across the longer side of the image. [deg]"""
    aspect: float
    """Larger pixel pitch over the smaller, or max(fx, fy) / min(fx, fy). [-]"""
    aspect_what: str
    pitch_um: float | None = None
    """The smaller pixel pitch; None when the file gives pixels only. [µm]"""
    focal_per_diagonal: float | None = None
    swapped_is_square: bool = False
    aspect_hint: str = (
        " The sensor size may be for another aspect ratio than the image (a 4:3 sensor with a 16:9 image), or a size is wrong."
    )


def geometry_of_camera(cam: CustomCamera) -> Geometry:
    w, h, f = cam.sensor_width_mm, cam.sensor_height_mm, cam.focal_length_mm
    px, py = w / cam.image_width_px, h / cam.image_height_px
    sx, sy = w / cam.image_height_px, h / cam.image_width_px
    return Geometry(
        fov_deg=float(np.degrees(field_of_view(max(w, h), f))),
        aspect=max(px, py) / min(px, py),
        aspect_what=f"the pixel pitch along a row ({px * 1000:.3g} µm) and a column ({py * 1000:.3g} µm)",
        pitch_um=min(px, py) * 1000.0,
        focal_per_diagonal=f / float(np.hypot(w, h)),
        swapped_is_square=max(sx, sy) / min(sx, sy) - 1.0 <= PIXEL_ASPECT_FLAG,
    )


def geometry_of_intrinsics(width_px: int, height_px: int, fx: float, fy: float) -> Geometry:
    fov = max(field_of_view(width_px, fx), field_of_view(height_px, fy))  # px over px: the ratio is what counts
    return Geometry(
        fov_deg=float(np.degrees(fov)),
        aspect=max(fx, fy) / min(fx, fy),
        aspect_what=f"fx = {fx:g} px and fy = {fy:g} px",
        aspect_hint=" The calibration's pixels are not square, or the calibration is poor.",
    )


def refusal(g: Geometry) -> str | None:
    """Why no real camera is like this one, or None."""
    if g.fov_deg >= FOV_REFUSE_DEG:
        return (
            f"an angle of view of {g.fov_deg:.0f}° across the image is not a pinhole camera's (refused from "
            f"{FOV_REFUSE_DEG:g}°): a fisheye needs another camera model, else the focal length or a sensor size is wrong"
        )
    if g.aspect >= PIXEL_ASPECT_REFUSE:
        return f"{g.aspect_what} differ by a factor of {g.aspect:.2f} (refused from {PIXEL_ASPECT_REFUSE:g}): a size is wrong"
    if g.pitch_um is not None and g.pitch_um < PIXEL_REFUSE_UM:
        return (
            f"a pixel pitch of {g.pitch_um:.4g} µm is below the smallest pixel made (0.56 µm; refused under "
            f"{PIXEL_REFUSE_UM:g} µm): check the sensor size and its unit"
        )
    return None


def flags_of(g: Geometry) -> list[CameraFlag]:
    """The plausibility checks the camera fails (each threshold's basis at its constant)."""
    flags = []
    if g.fov_deg > FOV_FLAG_DEG:
        flags.append(
            CameraFlag(
                check="wide_fov",
                message=(
                    f"An angle of view of {g.fov_deg:.0f}° across the image (over {FOV_FLAG_DEG:g}°): wider than almost any "
                    "rectilinear lens. If the lens is a fisheye, the planner's pinhole model misplaces the image edge; "
                    "if not, check the focal length."
                ),
            )
        )
    if g.aspect - 1.0 > PIXEL_ASPECT_FLAG:
        hint = (
            " The image width and height look swapped against the sensor's: swapped, the pixels are square."
            if g.swapped_is_square
            else g.aspect_hint
        )
        flags.append(
            CameraFlag(
                check="non_square_pixels",
                message=(
                    f"Pixels not square: {g.aspect_what} differ by {100 * (g.aspect - 1):.1f} % "
                    f"(over {100 * PIXEL_ASPECT_FLAG:g} %)."
                    + hint
                    + " The planner's pixel size is the sensor height over the rows."
                ),
            )
        )
    if g.pitch_um is not None and g.pitch_um < PIXEL_FLAG_UM:
        flags.append(
            CameraFlag(
                check="small_pixels",
                message=(
                    f"A pixel pitch of {g.pitch_um:.3g} µm (under {PIXEL_FLAG_UM:g} µm): only phone sensors have such pixels, "
                    "smaller than the lens' diffraction spot, so one-pixel errors overstate the accuracy. Check the sensor size."
                ),
            )
        )
    if g.focal_per_diagonal is not None and g.focal_per_diagonal > FOCAL_PER_DIAGONAL_FLAG:
        flags.append(
            CameraFlag(
                check="focal_length_for_sensor",
                message=(
                    f"A focal length {g.focal_per_diagonal:.0f} times the sensor diagonal (over {FOCAL_PER_DIAGONAL_FLAG:g}): "
                    "longer than the longest drone zoom's (13 times). Check the focal length and its unit."
                ),
            )
        )
    return flags


def checked(cam: CustomCamera, source: str, **fields) -> ImportedCamera:
    """An imported camera with its flags, refused (:class:`CameraImportError`) where no camera is like it."""
    g = geometry_of_camera(cam)
    reason = refusal(g)
    if reason is not None:
        raise CameraImportError(f"{source}: {reason}")
    fields.setdefault("name", cam.name)
    return ImportedCamera(
        camera=cam, image_width_px=cam.image_width_px, image_height_px=cam.image_height_px, flags=flags_of(g), **fields
    )
