"""Camera files of other tools turned into custom cameras: pure functions from bytes to results.

Formats: a QGroundControl camera list, definition or ``.plan`` (JSON), ArduPilot Mission Planner's
``cameras.xml``, an OpenCV calibration (YAML or XML), a ROS ``camera_info`` YAML and a Kalibr
``camchain.yaml``. Hostile input is refused, never evaluated, and every cost is bounded before it is
paid (:mod:`app.services.cameras.import_safety`).

A list is imported entry by entry: an entry outside the planner's bounds, or unlike any real camera
(:mod:`~app.services.cameras.plausibility`), is skipped with its reason and the others come in. A camera
imported that few real cameras are like carries flags (a wide angle of view, non-square or
sub-micrometre pixels, a focal length long for the sensor); each threshold is a constant there with its
basis.

The readers, by format: :mod:`~app.services.cameras.planners` (QGroundControl, Mission Planner) and
:mod:`~app.services.cameras.calibrations` (OpenCV, ROS, Kalibr), on the shared reading of values and
entries in :mod:`~app.services.cameras.entries`.

OpenCV, ROS and Kalibr files give the camera in pixels. The focal length in millimetres is f_px times the
pixel pitch, so these files need ``pixel_size_um`` (or the sensor size, sent or in the file as
``sensor_width_mm`` and ``sensor_height_mm``, as :mod:`app.services.cameras.export` writes it): without it
the camera comes back with ``camera = null`` and ``needs = ["pixel_size_um"]``. When an OpenCV file carries the
standard deviations of the intrinsics (fx, fy, cx, cy, ... under one of :data:`~app.services.cameras.calibrations.STD_KEYS`),
m_f = sigma_f [px] x pixel [mm]; without them a note says that m_f was not found.
"""

from app.schemas.camera_import import (
    FORMAT_LABELS,
    ImportOptions,
    ImportResult,
)
from app.services.cameras.calibrations import YAML_PARSERS, parse_opencv_xml, yaml_format
from app.services.cameras.import_safety import (
    CameraImportError,
    Deadline,
    decode,
    load_json,
    load_xml,
    load_yaml,
    syntax_of,
)
from app.services.cameras.planners import parse_mission_planner, parse_qgroundcontrol

__all__ = ["CameraImportError", "import_cameras"]


def import_cameras(data: bytes, options: ImportOptions | None = None, deadline: Deadline | None = None) -> ImportResult:
    """The cameras a file describes, its format detected from its content unless ``options.format`` says.

    A list (QGroundControl, Mission Planner, Kalibr) is imported entry by entry: an entry refused is
    in ``skipped`` with its reason, and the others come in. Refused whole with
    :class:`CameraImportError` (the reason, naming the field) when the file is too large for its
    syntax, hostile, malformed, takes longer than ``deadline`` to read, or has no camera that can be
    imported (a single calibration that is refused among them).
    """
    options = options or ImportOptions()
    deadline = deadline or Deadline()
    deadline.start()
    text = decode(data)
    hinted = options.format
    try:
        syntax = syntax_of(text)
        if syntax == "json":
            fmt, found = "qgroundcontrol", parse_qgroundcontrol(load_json(text), deadline)
        elif syntax == "xml":
            root = load_xml(data)
            fmt = "opencv-xml" if str(root.tag).lower() == "opencv_storage" else "mission-planner"
            found = parse_opencv_xml(root, options) if fmt == "opencv-xml" else parse_mission_planner(root)
        else:
            doc = load_yaml(text, deadline)
            if not isinstance(doc, dict):
                raise CameraImportError("not a camera file: expected JSON, XML or a YAML mapping")
            fmt = yaml_format(doc, text)
            found = YAML_PARSERS[fmt](doc, options)
    except RecursionError as exc:
        raise CameraImportError("the file is nested too deeply for a camera file") from exc
    if hinted is not None and hinted != fmt:
        raise CameraImportError(f"the file reads as {FORMAT_LABELS[fmt]}, not as the format given ({hinted})")
    return found.result(fmt)
