"""Camera files of flight planners, sizes given in millimetres: QGroundControl (JSON: a camera list,
a definition or a ``.plan``) and ArduPilot Mission Planner's ``cameras.xml``."""

from app.schemas.camera_import import (
    ImportedCamera,
    PlanSurvey,
)
from app.services.cameras.entries import Found, count, custom_camera, lower_keys, number
from app.services.cameras.import_safety import (
    CameraImportError,
    Deadline,
    walk_json,
)
from app.services.cameras.plausibility import checked

# --- QGroundControl (JSON) and Mission Planner (XML): millimetres given --------------------------

_QGC_KEYS = {
    "sensorwidth": "sensorWidth",
    "sensorheight": "sensorHeight",
    "imagewidth": "imageWidth",
    "imageheight": "imageHeight",
    "focallength": "focalLength",
}
QGC_MANUAL_CAMERA = "Manual (no camera specs)"
"""CameraCalc's CameraName for a survey without camera specs: the plan keeps the height only."""
_QGC_DISTANCE_MODES = {
    0: "the mission's altitude reference",
    1: "the launch point",
    2: "mean sea level",
    3: "the terrain (computed)",
    4: "the terrain (terrain frame)",
    5: "the structure",
}
"""CameraCalc version 2's DistanceMode (QGroundControlQmlGlobal::AltMode), as a height's reference."""


def _qgc_name(d: dict) -> str:
    for key in ("cameraname", "canonicalname", "name", "model"):
        if isinstance(d.get(key), str) and d[key].strip():
            brand = d.get("brand") if key == "model" and isinstance(d.get("brand"), str) else ""
            return f"{brand} {d[key]}".strip()[:80]
    return "QGroundControl camera"


def _qgc_manual(d: dict) -> bool:
    """A manual CameraCalc: CameraName 'Manual (no camera specs)', or CameraSpecType 0 of a version 0 plan."""
    name = d.get("cameraname")
    return (isinstance(name, str) and name.strip().lower() == QGC_MANUAL_CAMERA.lower()) or (
        "cameraname" not in d and d.get("cameraspectype") == 0
    )


def _qgc_survey(d: dict) -> PlanSurvey:
    """The survey a CameraCalc (versions 0 to 2) describes: its camera and its DistanceToSurface."""
    if "distancemode" in d:
        mode = d["distancemode"]
        known = isinstance(mode, int) and not isinstance(mode, bool)
        reference = _QGC_DISTANCE_MODES.get(mode, "an unknown reference") if known else "an unknown reference"
    elif isinstance(d.get("distancetosurfacerelative"), bool):
        reference = "the launch point" if d["distancetosurfacerelative"] else "mean sea level"
    else:
        reference = "the launch point"
    manual = _qgc_manual(d)
    return PlanSurvey(
        camera_name=QGC_MANUAL_CAMERA if manual else _qgc_name(d),
        manual_camera=manual,
        distance_to_surface_m=number(d["distancetosurface"], "DistanceToSurface"),
        distance_reference=reference,
    )


def _qgc_camera(d: dict, name: str) -> ImportedCamera:
    missing = [label for key, label in _QGC_KEYS.items() if key not in d]
    if missing:
        raise CameraImportError(f"'{name}' lacks {', '.join(missing)}")
    camera = custom_camera(
        {
            "name": name,
            "sensor_width_mm": number(d["sensorwidth"], f"sensorWidth of '{name}'"),
            "sensor_height_mm": number(d["sensorheight"], f"sensorHeight of '{name}'"),
            "image_width_px": count(d["imagewidth"], f"imageWidth of '{name}'"),
            "image_height_px": count(d["imageheight"], f"imageHeight of '{name}'"),
            "focal_length_mm": number(d["focallength"], f"focalLength of '{name}'"),
        },
        name,
    )
    return checked(camera, name)


def parse_qgroundcontrol(doc: object, deadline: Deadline) -> Found:
    """Every camera of a QGroundControl camera list (CameraMetaData.json), camera definition or ``.plan``.

    An object with three or more of sensorWidth, sensorHeight, imageWidth, imageHeight, focalLength
    (any case) is an entry; each is imported or skipped with its reason. A ``.plan``'s CameraCalc also
    gives its survey's height; a manual CameraCalc gives the height only.
    """
    found, entries = Found(), []

    def visit(d: dict) -> None:
        low = lower_keys(d)
        if "distancetosurface" in low:
            try:
                found.surveys.append(_qgc_survey(low))
            except CameraImportError as exc:
                found.notes.append(f"A survey's height is not read: {exc}.")
            if _qgc_manual(low):
                return  # QGroundControl ignores any sensor numbers a manual CameraCalc carries
        if sum(k in low for k in _QGC_KEYS) >= 3:
            entries.append(low)

    walk_json(doc, visit, deadline)
    for i, d in enumerate(entries):
        name = _qgc_name(d)
        found.entry(i, name, lambda d=d, name=name: _qgc_camera(d, name))
    for survey in found.surveys:
        if survey.manual_camera:
            found.notes.append(
                f"The plan's survey uses QGroundControl's manual camera ('{QGC_MANUAL_CAMERA}'): the plan keeps only its "
                f"height, {survey.distance_to_surface_m:g} m above {survey.distance_reference}, and no sensor or focal length. "
                "Choose the camera from the catalog (or import its file) and use that height."
            )
    if not entries and not found.surveys:
        plan = isinstance(doc, dict) and str(doc.get("fileType", "")).lower() == "plan"
        raise CameraImportError(
            "a QGroundControl plan without a survey (no CameraCalc): it names no camera"
            if plan
            else "no camera in the JSON: expected an object with sensorWidth, sensorHeight, imageWidth, imageHeight, focalLength"
        )
    return found


_MP_TAGS = {
    "flen": "focal_length_mm",
    "imgw": "image_width_px",
    "imgh": "image_height_px",
    "senw": "sensor_width_mm",
    "senh": "sensor_height_mm",
}


def _mission_planner_camera(fields: dict, name: str) -> ImportedCamera:
    missing = [tag for tag in _MP_TAGS if not fields.get(tag)]
    if missing:
        raise CameraImportError(f"<Camera> '{name}' lacks <{'>, <'.join(missing)}>")
    data = {"name": name}
    for tag, key in _MP_TAGS.items():
        what = f"<{tag}> of '{name}'"
        data[key] = count(fields[tag], what) if key.endswith("_px") else number(fields[tag], what)
    return checked(custom_camera(data, name), name)


def parse_mission_planner(root) -> Found:
    elements = [root] if root.tag.lower() == "camera" else [e for e in root.iter() if str(e.tag).lower() == "camera"]
    if not elements:
        raise CameraImportError(
            "no <Camera> element in the XML (Mission Planner cameras.xml: <Camera> with name, flen, imgw, imgh, senw, senh)"
        )
    found = Found()
    for i, element in enumerate(elements):
        fields = {str(child.tag).lower(): (child.text or "").strip() for child in element}
        name = (fields.get("name") or f"Mission Planner camera {i + 1}")[:80]
        found.entry(i, name, lambda fields=fields, name=name: _mission_planner_camera(fields, name))
    return found
