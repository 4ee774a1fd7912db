"""Contract of the camera import: files of other tools in, custom cameras out. Nothing is stored."""

import json
from typing import Annotated, Literal

from pydantic import ConfigDict, Field

from app.schemas.common import ApiModel, CustomCamera, EnumNames, ResultModel

MAX_IMPORT_BYTES = 1_000_000
"""Largest file accepted in any format (1 MB, a QGroundControl list of many cameras); see
:data:`MAX_BYTES_BY_SYNTAX` for each syntax. Bigger ones are refused before parsing. [bytes]"""

MAX_BYTES_BY_SYNTAX: dict[str, int] = {"json": MAX_IMPORT_BYTES, "xml": 256_000, "yaml": 256_000}
"""Largest file of each syntax. A camera file is a few kB; an OpenCV calibration that keeps the image
points of every view reaches ~100 kB; a QGroundControl plan or camera list may hold many cameras.
JSON is read by a C parser in linear time, XML and YAML cost more per byte. [bytes]"""

ImportFormat = Annotated[
    Literal["qgroundcontrol", "mission-planner", "opencv-yaml", "opencv-xml", "ros-camera-info", "kalibr-camchain"], EnumNames()
]

FORMAT_LABELS: dict[str, str] = {
    "qgroundcontrol": "QGroundControl camera definition (JSON: sensorWidth, sensorHeight, imageWidth, imageHeight, focalLength)",
    "mission-planner": "ArduPilot Mission Planner cameras.xml (<Camera>: name, flen, imgw, imgh, senw, senh)",
    "opencv-yaml": "OpenCV calibration, YAML (camera_matrix, distortion_coefficients, image_width/height)",
    "opencv-xml": "OpenCV calibration, XML (camera_matrix, distortion_coefficients, image_width/height)",
    "ros-camera-info": "ROS camera_info YAML (image_width/height, camera_matrix or K)",
    "kalibr-camchain": "Kalibr camchain.yaml (cam0, cam1, ...: camera_model, intrinsics, distortion_coeffs, resolution)",
}

PlausibilityCheck = Annotated[Literal["wide_fov", "non_square_pixels", "small_pixels", "focal_length_for_sensor"], EnumNames()]
"""The checks of an imported camera (thresholds and their basis in :mod:`app.services.cameras.plausibility`)."""


class ImportOptions(ApiModel):
    """What the file may lack. OpenCV and ROS files give the focal length in pixels only: the pixel
    size (or the sensor size) turns it into millimetres."""

    format: ImportFormat | None = Field(None, description="Format of the file; detected from its content when empty.")
    pixel_size_um: float | None = Field(
        None, gt=0.1, le=100, description="Pixel pitch, square pixels assumed; for OpenCV and ROS files. [µm]"
    )
    sensor_width_mm: float | None = Field(None, ge=0.5, le=100, description="Sensor width, instead of the pixel size. [mm]")
    sensor_height_mm: float | None = Field(None, ge=0.5, le=100, description="Sensor height, instead of the pixel size. [mm]")
    name: str | None = Field(None, max_length=80, description="Name for a camera the file does not name.")


class ImportTextRequest(ImportOptions):
    """The file's text, pasted, as JSON body (``POST /api/v1/cameras/import/text``); a file upload is
    ``POST /api/v1/cameras/import`` (:class:`ImportFileForm`)."""

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "text": json.dumps(
                        {
                            "canonicalName": "Sony ILCE-QX1",
                            "sensorWidth": 23.2,
                            "sensorHeight": 15.4,
                            "imageWidth": 5456,
                            "imageHeight": 3632,
                            "focalLength": 16,
                        }
                    )
                }
            ]
        }
    )

    text: str = Field(min_length=1, max_length=MAX_IMPORT_BYTES, description="Content of the camera file.")


class ImportFileForm(ImportOptions):
    """The multipart/form-data body of ``POST /api/v1/cameras/import``: the camera file in ``file`` (or its
    text in ``text``; one of the two is required) and the options as fields. The reader of the form is
    :mod:`app.uploads`; this model documents it."""

    file: bytes | None = Field(None, description="The camera file (at most 1 MB).")
    text: str | None = Field(None, max_length=MAX_IMPORT_BYTES, description="The file's text, instead of an upload.")


class CameraFlag(ResultModel):
    """An imported camera that the planner uses but that no real camera is likely to be: check the file."""

    check: PlausibilityCheck
    message: str


class SkippedCamera(ResultModel):
    """An entry of the file that was not imported; the other entries were."""

    index: int = Field(description="Position of the entry among the file's cameras, from 0.")
    name: str
    reason: str


class PlanSurvey(ResultModel):
    """A survey (or corridor or structure scan) of a QGroundControl ``.plan``: its camera and height."""

    camera_name: str = Field(description="CameraName of its CameraCalc; 'Manual (no camera specs)' for a manual camera.")
    manual_camera: bool = Field(description="QGroundControl keeps no sensor for a manual camera: only the height is known.")
    distance_to_surface_m: float = Field(description="DistanceToSurface of its CameraCalc. [m]")
    distance_reference: str = Field(
        description="What the height is measured from: the launch point, the terrain or mean sea level."
    )


class ImportedCamera(ResultModel):
    camera: CustomCamera | None = Field(
        description="The camera, usable as an inline camera in every analysis; null when the file gives "
        "pixels only and neither pixel_size_um nor the sensor size was sent."
    )
    name: str
    image_width_px: int
    image_height_px: int
    focal_length_px: float | None = Field(None, description="Mean of fx and fy of the camera matrix. [px]")
    principal_point_px: tuple[float, float] | None = Field(None, description="cx, cy of the camera matrix. [px]")
    distortion_coefficients: list[float] | None = Field(
        None, description="As the file gives them (OpenCV order; Kalibr's in the order of its distortion_model). [-]"
    )
    distortion_model: str | None = Field(
        None, description="The file's distortion model where it names one (plumb_bob, radtan, equidistant, fov)."
    )
    focal_length_std_px: float | None = Field(
        None, description="Standard deviation of f from the calibration, mean of fx and fy. [px]"
    )
    needs: list[str] = Field(
        default_factory=list, description="Options to send again to complete the camera, e.g. pixel_size_um."
    )
    notes: list[str] = Field(default_factory=list)
    flags: list[CameraFlag] = Field(
        default_factory=list, description="Plausibility checks the camera fails; it is imported all the same."
    )


class ImportResult(ResultModel):
    format: ImportFormat
    format_label: str
    cameras: list[ImportedCamera]
    skipped: list[SkippedCamera] = Field(
        default_factory=list, description="Entries of the file refused, each with its reason; the others are in cameras."
    )
    surveys: list[PlanSurvey] = Field(
        default_factory=list, description="The surveys of a QGroundControl .plan, with their heights."
    )
    notes: list[str] = Field(
        default_factory=list, description="About the file as a whole: a plan's manual camera, a list cut short."
    )
