"""Calibration files, the camera given in pixels: OpenCV (YAML or XML), ROS ``camera_info`` and Kalibr
``camchain.yaml``. The focal length in millimetres needs the pixel pitch (``pixel_size_um`` or the sensor
size); m_f comes from the standard deviations of the intrinsics where the file has them."""

import re
from dataclasses import dataclass, replace

import numpy as np

from app.models.camera import field_of_view
from app.schemas.camera_import import (
    ImportedCamera,
    ImportOptions,
)
from app.services.cameras.entries import (
    MAX_FOCAL_PX,
    Found,
    count,
    custom_camera,
    lower_keys,
    number,
    numbers,
    plain_key,
    plain_keys,
)
from app.services.cameras.import_safety import (
    CameraImportError,
    opencv_directive,
)
from app.services.cameras.plausibility import flags_of, geometry_of_camera, geometry_of_intrinsics, refusal

STD_KEYS = (
    "std_deviations_intrinsics",  # cv::calibrateCameraExtended's output, as most scripts name it
    "stdDeviationsIntrinsics",  # the same, in OpenCV's own camelCase
    "cameraMatrix_std_dev",  # opencv_interactive-calibration: sigma of fx, fy, cx, cy
    "camera_matrix_std_dev",
    "std_devs_intrinsics",
    "std_dev_intrinsics",
    "intrinsics_std",
    "intrinsics_std_dev",
    "standard_deviations_intrinsics",
    "stdDeviations",
)
"""Spellings of the standard deviations of the intrinsics, compared without case, ``_`` or ``-``."""


# --- OpenCV, ROS and Kalibr: pixels given ---------------------------------------------------------


def _pixel_pitch_mm(options: ImportOptions, width_px: int, height_px: int) -> tuple[float, float] | None:
    """Pixel pitch along a row and a column, from the pixel size or the sensor size sent with the file. [mm]"""
    if options.sensor_width_mm is not None and options.sensor_height_mm is not None:
        return options.sensor_width_mm / width_px, options.sensor_height_mm / height_px
    if options.pixel_size_um is not None:
        return options.pixel_size_um / 1000.0, options.pixel_size_um / 1000.0
    return None


def _sigma_f(std: list[float] | None, source: str, notes: list[str]) -> tuple[float, float] | None:
    """sigma of fx and fy, or None with a note saying why m_f is left unset. [px]"""
    if std is None:
        notes.append(
            f"No standard deviation of the focal length in the file (looked for {', '.join(STD_KEYS[:3])} and similar): "
            "m_f is not set; type it in if the calibration reported it."
        )
        return None
    if len(std) < 2 or std[0] < 0 or std[1] < 0:
        raise CameraImportError(f"{source}: the standard deviations of the intrinsics must start with sigma_fx, sigma_fy >= 0")
    sx, sy = std[0], std[1]
    if sx == 0 and sy == 0:
        notes.append("The file's standard deviations of fx and fy are 0 (not estimated): m_f is not set.")
        return None
    # With a fixed aspect ratio OpenCV estimates one focal length and reports 0 for the other.
    return (sx or sy), (sy or sx)


@dataclass(frozen=True)
class _Intrinsics:
    """A calibration's camera: the 3x3 camera matrix [fx 0 cx; 0 fy cy; 0 0 1] and what goes with it."""

    name: str
    width_px: int
    height_px: int
    matrix: list[float]
    matrix_key: str
    distortion: list[float] | None = None
    distortion_model: str | None = None
    std: list[float] | None = None
    carries_std: bool = False
    notes: tuple[str, ...] = ()
    sensor_mm: tuple[float, float] | None = None
    """The sensor size the file itself gives (the planner's own OpenCV export writes it). [mm]"""


def _from_intrinsics(k: _Intrinsics, options: ImportOptions, source: str) -> ImportedCamera:
    """A camera from a calibration's intrinsics, in millimetres when the pixel (or sensor) size is sent."""
    if len(k.matrix) != 9:
        raise CameraImportError(f"{source}: the camera matrix has {len(k.matrix)} numbers, not 9 (3x3)")
    fx, fy, cx, cy = k.matrix[0], k.matrix[4], k.matrix[2], k.matrix[5]
    if fx <= 0 or fy <= 0:
        raise CameraImportError(f"{source}: fx and fy of the camera matrix must be positive")
    for label, value in (("fx", fx), ("fy", fy)):
        if value > MAX_FOCAL_PX:
            raise CameraImportError(
                f"{source}: {k.matrix_key} {label} = {value:g} px is over {MAX_FOCAL_PX:g} px "
                "(5000 mm on 0.1 µm pixels), not a camera the planner accepts"
            )
    notes: list[str] = list(k.notes)
    sigma = _sigma_f(k.std, source, notes) if k.carries_std else None
    if sigma is not None and max(sigma) > max(fx, fy):
        raise CameraImportError(
            f"{source}: a standard deviation of the focal length larger than the focal length is not a calibration"
        )
    geometry = geometry_of_intrinsics(k.width_px, k.height_px, fx, fy)
    reason = refusal(geometry)
    if reason is not None:
        raise CameraImportError(f"{source}: {reason}")
    common = dict(
        name=k.name,
        image_width_px=k.width_px,
        image_height_px=k.height_px,
        focal_length_px=(fx + fy) / 2.0,
        principal_point_px=(cx, cy),
        distortion_coefficients=k.distortion,
        distortion_model=k.distortion_model,
        focal_length_std_px=None if sigma is None else (sigma[0] + sigma[1]) / 2.0,
    )
    pitch = _pixel_pitch_mm(options, k.width_px, k.height_px)
    if pitch is None and k.sensor_mm is not None:
        pitch = k.sensor_mm[0] / k.width_px, k.sensor_mm[1] / k.height_px
    if pitch is None:
        notes.append(
            "The file gives the focal length in pixels only: "
            "send pixel_size_um (or sensor_width_mm and sensor_height_mm) to get millimetres."
        )
        return ImportedCamera(camera=None, needs=["pixel_size_um"], notes=notes, flags=flags_of(geometry), **common)
    px, py = pitch
    data = {
        "name": k.name,
        "sensor_width_mm": k.width_px * px,
        "sensor_height_mm": k.height_px * py,
        "image_width_px": k.width_px,
        "image_height_px": k.height_px,
        "focal_length_mm": (fx * px + fy * py) / 2.0,
    }
    if sigma is not None:
        data["m_f_mm"] = (sigma[0] * px + sigma[1] * py) / 2.0
        notes.append("m_f from the calibration's standard deviations of fx and fy.")
    camera = custom_camera(data, source)
    g = geometry_of_camera(camera)
    # the calibration measured the pixels' aspect (fx / fy); the sensor's sizes only restate what was sent
    g = replace(
        g, aspect=geometry.aspect, aspect_what=geometry.aspect_what, aspect_hint=geometry.aspect_hint, swapped_is_square=False
    )
    reason = refusal(g)
    if reason is not None:
        raise CameraImportError(f"{source}: {reason}")
    return ImportedCamera(camera=camera, notes=notes, flags=flags_of(g), **common)


def _matrix(value, what: str) -> list[float]:
    """The numbers of an OpenCV matrix (mapping with data), a ROS matrix (mapping with data) or a list."""
    if isinstance(value, dict):
        low = lower_keys(value)
        if "data" not in low:
            raise CameraImportError(f"{what} has no data")
        return numbers(low["data"], what)
    return numbers(value, what)


def _image_size(d: dict, names: dict[str, str], source: str) -> tuple[int, int]:
    for w, h in (("imagewidth", "imageheight"), ("width", "height")):
        if w in d and h in d:
            return count(d[w], names[w]), count(d[h], names[h])
    for key in ("imagesize", "cameraresolution"):
        if key in d:
            size = _matrix(d[key], names[key])
            if len(size) != 2:
                raise CameraImportError(f"{names[key]} must be [width, height]")
            return count(size[0], names[key]), count(size[1], names[key])
    raise CameraImportError(f"{source}: no image size (image_width and image_height)")


def _first(d: dict, keys) -> str | None:
    return next((k for k in keys if k in d), None)


def _opencv(d: dict, options: ImportOptions, source: str, default_name: str, carries_std: bool) -> ImportedCamera:
    names = {plain_key(k): str(k) for k in d}
    d = plain_keys(d)
    key = _first(d, ("cameramatrix", "cammat", "k", "intrinsic", "intrinsics"))
    if key is None:
        raise CameraImportError(f"{source}: no camera_matrix")
    matrix = _matrix(d[key], names[key])
    dist_key = _first(d, ("distortioncoefficients", "distcoeffs", "d"))
    distortion = _matrix(d[dist_key], names[dist_key]) if dist_key and d[dist_key] is not None else None
    std_key = _first(d, dict.fromkeys(plain_key(k) for k in STD_KEYS))
    std = _matrix(d[std_key], names[std_key]) if std_key and d[std_key] is not None else None
    width, height = _image_size(d, names, source)
    name = d.get("cameraname") if isinstance(d.get("cameraname"), str) and d.get("cameraname").strip() else None
    name = (name or options.name or default_name)[:80]
    model = d.get("distortionmodel") if isinstance(d.get("distortionmodel"), str) else None
    sensor = None
    if "sensorwidthmm" in d and "sensorheightmm" in d:
        sensor = number(d["sensorwidthmm"], "sensor_width_mm"), number(d["sensorheightmm"], "sensor_height_mm")
    k = _Intrinsics(name, width, height, matrix, names[key], distortion, model, std, carries_std, sensor_mm=sensor)
    return _from_intrinsics(k, options, source)


def _xml_value(element):
    """An OpenCV XML node as Python: an opencv-matrix as a mapping, a leaf as its text, else children."""
    children = list(element)
    if not children:
        return (element.text or "").strip()
    return {str(c.tag): _xml_value(c) for c in children}


def parse_opencv_xml(root, options: ImportOptions) -> Found:
    doc = {str(c.tag): _xml_value(c) for c in list(root)[:1000]}
    return Found([_opencv(doc, options, "OpenCV XML", "OpenCV calibration", carries_std=True)])


def parse_opencv_yaml(doc: dict, options: ImportOptions) -> Found:
    return Found([_opencv(doc, options, "OpenCV YAML", "OpenCV calibration", carries_std=True)])


def parse_ros(doc: dict, options: ImportOptions) -> Found:
    # camera_info has no field for the uncertainty of K: no note about a missing one
    return Found([_opencv(doc, options, "ROS camera_info", "ROS camera", carries_std=False)])


_KALIBR_CAMERA = re.compile(r"cam\d+")
KALIBR_DISTORTION_COEFFICIENTS = {"radtan": 4, "equidistant": 4, "fov": 1, "none": 0}
"""Kalibr's distortion models and their number of coefficients (kalibr_common/ConfigReader.py)."""


def _kalibr_cameras(doc: dict) -> list[tuple[str, object]]:
    return [(str(k), v) for k, v in doc.items() if _KALIBR_CAMERA.fullmatch(str(k))]


def _kalibr_camera(key: str, cam: object, name: str, options: ImportOptions) -> ImportedCamera:
    """One camera of a camchain: pinhole intrinsics [fu, fv, pu, pv], resolution [w, h], distortion."""
    if not isinstance(cam, dict):
        raise CameraImportError(f"{key} is not a mapping of camera_model, intrinsics, resolution")
    d = lower_keys(cam)
    model = str(d.get("camera_model", "pinhole"))
    if model != "pinhole":
        raise CameraImportError(
            f"{key}: camera_model {model[:20]} is not a pinhole camera (Kalibr's omni, eucm and ds models project "
            "through a sphere, with no focal length a pinhole shares): calibrate it as pinhole to use it here"
        )
    for needed in ("intrinsics", "resolution"):
        if needed not in d:
            raise CameraImportError(f"{key} lacks {needed}")
    intrinsics = numbers(d["intrinsics"], f"{key} intrinsics")
    if len(intrinsics) != 4:
        raise CameraImportError(f"{key} intrinsics must be [fu, fv, pu, pv] for a pinhole, not {len(intrinsics)} numbers")
    resolution = numbers(d["resolution"], f"{key} resolution")
    if len(resolution) != 2:
        raise CameraImportError(f"{key} resolution must be [width, height]")
    width, height = count(resolution[0], f"{key} resolution"), count(resolution[1], f"{key} resolution")
    dist_model = str(d.get("distortion_model", "none"))
    coefficients = numbers(d.get("distortion_coeffs") or [], f"{key} distortion_coeffs")
    expected = KALIBR_DISTORTION_COEFFICIENTS.get(dist_model)
    if expected is None:
        raise CameraImportError(
            f"{key}: unknown distortion_model {dist_model[:20]} (Kalibr's: {', '.join(KALIBR_DISTORTION_COEFFICIENTS)})"
        )
    if len(coefficients) != expected:
        raise CameraImportError(f"{key}: distortion_model {dist_model} takes {expected} coefficients, not {len(coefficients)}")
    fu, fv, pu, pv = intrinsics
    notes = []
    if dist_model == "equidistant" and fu > 0:
        edge_deg = np.degrees(width / fu)  # r = f theta at the image's side edges, coefficients aside
        notes.append(
            f"Distortion model equidistant (Kannala-Brandt, a fisheye): the image edge is about {edge_deg:.0f}° across where "
            f"the planner's pinhole model puts it at {np.degrees(field_of_view(width, fu)):.0f}°; "
            "the planner's numbers hold near the centre."
        )
    elif dist_model == "fov":
        notes.append(
            "Distortion model fov (Devernay-Faugeras, a wide-angle lens): the planner's pinhole model holds near the centre."
        )
    k = _Intrinsics(
        name,
        width,
        height,
        [fu, 0.0, pu, 0.0, fv, pv, 0.0, 0.0, 1.0],
        f"{key} intrinsics",
        coefficients or None,
        dist_model,
        notes=tuple(notes),
    )
    return _from_intrinsics(k, options, f"Kalibr {key}")


def parse_kalibr(doc: dict, options: ImportOptions) -> Found:
    """Every camera of a Kalibr ``camchain.yaml`` (cam0, cam1, ...); the extrinsics are not read.

    Kalibr gives pixels only: like OpenCV files, it needs ``pixel_size_um`` (or the sensor size).
    """
    found = Found()
    for i, (key, cam) in enumerate(_kalibr_cameras(doc)):
        topic = cam.get("rostopic") if isinstance(cam, dict) and isinstance(cam.get("rostopic"), str) else None
        name = (f"{options.name} {key}" if options.name else f"Kalibr {key}" + (f" ({topic})" if topic else ""))[:80]
        found.entry(i, name, lambda key=key, cam=cam, name=name: _kalibr_camera(key, cam, name, options))
    return found


# --- detection and entry point ------------------------------------------------------------------


def yaml_format(doc: dict, text: str) -> str:
    low = plain_keys(doc)
    if "!!opencv-matrix" in text or opencv_directive(text):
        return "opencv-yaml"
    if any(isinstance(v, dict) and "intrinsics" in v for _, v in _kalibr_cameras(doc)):
        return "kalibr-camchain"
    if any(k in low for k in ("cameraname", "distortionmodel", "projectionmatrix", "rectificationmatrix", "k")):
        return "ros-camera-info"
    if any(k in low for k in ("cameramatrix", "cammat")):
        return "opencv-yaml"
    raise CameraImportError("a YAML file without camera_matrix: not an OpenCV calibration nor a ROS camera_info")


YAML_PARSERS = {"opencv-yaml": parse_opencv_yaml, "ros-camera-info": parse_ros, "kalibr-camchain": parse_kalibr}
