"""Camera import: sample files of each format (tests/data/import, written for these tests) and broken or
hostile ones, each refused with its reason."""

import json
import math
from pathlib import Path
from xml.sax.saxutils import escape

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.models.camera import field_of_view
from app.schemas.camera_import import MAX_IMPORT_BYTES, ImportOptions
from app.services.cameras.importer import CameraImportError, import_cameras
from app.services.cameras.plausibility import (
    FOV_REFUSE_DEG,
    PIXEL_ASPECT_REFUSE,
    PIXEL_REFUSE_UM,
)

DATA = Path(__file__).resolve().parents[1] / "data" / "import"


def _read(name: str) -> bytes:
    return (DATA / name).read_bytes()


def _refused(data: bytes, *fragments: str, options: ImportOptions | None = None) -> str:
    with pytest.raises(CameraImportError) as info:
        import_cameras(data, options)
    message = str(info.value)
    for fragment in fragments:
        assert fragment in message
    return message


# --- formats -------------------------------------------------------------------------------------


def test_qgroundcontrol_plan_file_camera_calc():
    result = import_cameras(_read("qgc_survey.plan"))
    assert result.format == "qgroundcontrol"
    (found,) = result.cameras
    cam = found.camera
    assert cam.name == "DJI Mavic Pro FC220"
    assert (cam.sensor_width_mm, cam.sensor_height_mm, cam.image_width_px, cam.image_height_px, cam.focal_length_mm) == (
        6.16,
        4.62,
        4000,
        3000,
        5.0,
    )


def test_qgroundcontrol_camera_list_lower_camel_case():
    result = import_cameras(_read("qgc_cameras.json"))
    assert [c.name for c in result.cameras] == ["Sony ILCE-QX1", "Parrot Sequoia RGB"]
    assert result.cameras[1].camera.focal_length_mm == 4.88


def test_mission_planner_cameras_xml():
    result = import_cameras(_read("cameras.xml"))
    assert result.format == "mission-planner"
    canon, sony = (c.camera for c in result.cameras)
    assert canon.name == "Canon SX260 HS" and canon.focal_length_mm == 4.5 and canon.sensor_width_mm == 6.17
    assert (sony.image_width_px, sony.image_height_px, sony.sensor_height_mm) == (6000, 4000, 15.6)


def test_opencv_yaml_without_pixel_size_asks_for_it():
    result = import_cameras(_read("opencv_calibration.yml"))
    assert result.format == "opencv-yaml"
    (found,) = result.cameras
    assert found.camera is None
    assert found.needs == ["pixel_size_um"]
    assert found.focal_length_px == pytest.approx(3246.7532467532465)
    assert found.principal_point_px == (1998.2, 1503.9)
    assert found.distortion_coefficients == [0.0123, -0.0456, 0.0001, -0.0002, 0.0311]
    assert any("pixel_size_um" in n for n in found.notes)


def test_opencv_yaml_with_pixel_size_gives_mm_and_m_f_from_the_standard_deviations():
    found = import_cameras(_read("opencv_calibration.yml"), ImportOptions(pixel_size_um=1.54)).cameras[0]
    cam = found.camera
    assert cam.focal_length_mm == pytest.approx(5.0, rel=1e-12)  # 3246.75 px x 1.54 um
    assert cam.sensor_width_mm == pytest.approx(6.16) and cam.sensor_height_mm == pytest.approx(4.62)
    assert cam.m_f_mm == pytest.approx(1.2987012987012987 * 0.00154, rel=1e-12)  # sigma_f [px] x pixel [mm]
    # independent of the px -> mm conversion: the field of view from pixels alone, 2 atan(W / 2 fx)
    fov_px = 2 * math.atan(4000 / (2 * found.focal_length_px))
    assert float(field_of_view(cam.sensor_width_mm, cam.focal_length_mm)) == pytest.approx(fov_px, rel=1e-12)


def test_opencv_yaml_with_sensor_size_instead_of_pixel_size():
    cam = (
        import_cameras(_read("opencv_calibration.yml"), ImportOptions(sensor_width_mm=6.16, sensor_height_mm=4.62))
        .cameras[0]
        .camera
    )
    assert cam.focal_length_mm == pytest.approx(5.0, rel=1e-12)


def test_opencv_xml():
    result = import_cameras(_read("opencv_calibration.xml"), ImportOptions(pixel_size_um=3.76, name="X5 calibration"))
    assert result.format == "opencv-xml"
    (found,) = result.cameras
    assert found.name == "X5 calibration"
    assert found.camera.focal_length_mm == pytest.approx(15.0, rel=1e-12)
    assert (found.camera.image_width_px, found.camera.image_height_px) == (4608, 3456)
    assert found.camera.m_f_mm is None  # no standard deviations in this file
    assert found.distortion_coefficients == [-0.012, 0.034, 0.0, 0.0, -0.021]


def test_ros_camera_info():
    result = import_cameras(_read("ros_camera_info.yaml"), ImportOptions(pixel_size_um=3.45))
    assert result.format == "ros-camera-info"
    (found,) = result.cameras
    assert found.name == "blackfly_s_bow"
    assert found.camera.focal_length_mm == pytest.approx(16.2, rel=1e-12)
    assert found.camera.sensor_width_mm == pytest.approx(2448 * 0.00345)


def test_ros_message_form_k_d_width_height():
    text = (
        b"height: 480\nwidth: 640\ndistortion_model: plumb_bob\nD: [0.1, -0.2, 0, 0, 0]\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
    )
    found = import_cameras(text, ImportOptions(pixel_size_um=6.0)).cameras[0]
    assert found.camera.focal_length_mm == pytest.approx(3.0)
    assert (found.image_width_px, found.image_height_px) == (640, 480)


def test_format_hint_must_match_the_content():
    assert import_cameras(_read("cameras.xml"), ImportOptions(format="mission-planner")).format == "mission-planner"
    _refused(_read("cameras.xml"), "not as the format given (opencv-xml)", options=ImportOptions(format="opencv-xml"))


def test_non_square_pixels_are_flagged():
    text = (
        b"image_width: 640\nimage_height: 480\n"
        b"camera_matrix: {rows: 3, cols: 3, data: [500, 0, 320, 0, 520, 240, 0, 0, 1]}\ncamera_name: odd\n"
    )
    found = import_cameras(text, ImportOptions(pixel_size_um=6.0)).cameras[0]
    (flag,) = found.flags
    assert flag.check == "non_square_pixels" and "not square" in flag.message and "4.0 %" in flag.message  # 520 / 500


# --- broken and hostile files ------------------------------------------------------------------------


def test_malformed_json():
    _refused(_read("malformed.json"), "malformed JSON")


def test_malformed_xml():
    _refused(_read("malformed.xml"), "malformed XML")


def test_malformed_yaml():
    _refused(_read("malformed.yaml"), "malformed YAML")


def test_billion_laughs_xml_is_refused_without_expansion():
    _refused(_read("billion_laughs.xml"), "DTD or entity declarations is refused")


def test_external_entity_xml_is_refused():
    message = _refused(_read("external_entity.xml"), "refused")
    assert "root:" not in message


def test_yaml_python_tag_is_refused_never_constructed():
    _refused(_read("python_object.yaml"), "YAML tag refused", "python/object/apply:os.system", "only !!opencv-matrix")


@pytest.mark.parametrize("tag", ["!!python/name:os.system", "!!binary aGVsbG8=", "!custom {}"])
def test_other_yaml_tags_are_refused(tag):
    _refused(f"image_width: 4000\nimage_height: 3000\ncamera_matrix: {tag}\n".encode(), "YAML tag refused")


def test_yaml_alias_bomb_is_refused():
    _refused(_read("yaml_aliases.yaml"), "aliases")


def test_over_one_megabyte_is_refused_before_parsing():
    data = b'{"name": "' + b"x" * MAX_IMPORT_BYTES + b'"}'
    _refused(data, "too large", str(MAX_IMPORT_BYTES))


def test_exactly_at_the_limit_is_read():
    body = (
        b'{"CameraName": "edge", "SensorWidth": 6.16, "SensorHeight": 4.62, '
        b'"ImageWidth": 4000, "ImageHeight": 3000, "FocalLength": 5}'
    )
    data = body + b" " * (MAX_IMPORT_BYTES - len(body))
    assert len(data) == MAX_IMPORT_BYTES
    assert import_cameras(data).cameras[0].name == "edge"


@pytest.mark.parametrize(
    ("data", "fragment"),
    [
        (b"", "empty"),
        (b"   \n", "empty"),
        (b"\xff\xfe\x00\x01binary", "not UTF-8"),
        (b"abc\x00def: 1", "binary"),
        (b"[" * 50_000 + b"]" * 50_000, "nested too deeply"),
        (b"just some words", "not a camera file"),
        (b"{}", "no camera in the JSON"),
        (b"<Cameras><Lens/></Cameras>", "no <Camera>"),
        (b"<Cameras><Camera><name>x</name><flen>5</flen></Camera></Cameras>", "lacks <imgw>"),
        (
            b"<Cameras><Camera><name>x</name><flen>five</flen><imgw>4000</imgw><imgh>3000</imgh><senw>6</senw><senh>4</senh></Camera></Cameras>",
            "not a number",
        ),
        (
            b"<Cameras><Camera><name>x</name><flen>5</flen><imgw>4000.5</imgw><imgh>3000</imgh><senw>6</senw><senh>4</senh></Camera></Cameras>",
            "whole number",
        ),
        (
            b"<Cameras><Camera><name>x</name><flen>5</flen><imgw>4000</imgw><imgh>3000</imgh><senw>600</senw><senh>4</senh></Camera></Cameras>",
            "outside what the planner accepts",
        ),
        (b'{"SensorWidth": NaN, "SensorHeight": 4.62, "ImageWidth": 4000, "ImageHeight": 3000, "FocalLength": 5}', "finite"),
        (b"image_width: 4000\nimage_height: 3000\ncamera_matrix: [1, 2, 3]\n", "not 9"),
        (b"image_width: 4000\nimage_height: 3000\ncamera_matrix: [-1, 0, 0, 0, 1, 0, 0, 0, 1]\n", "positive"),
        (b"image_width: 4000\ncamera_matrix: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n", "no image size"),
        (b"image_width: 4000\nimage_height: 3000\n", "without camera_matrix"),
    ],
)
def test_broken_files_say_why(data, fragment):
    _refused(data, fragment)


# --- any camera written by the other tool comes back -------------------------------------------------

_printable = st.text(st.characters(blacklist_categories=("Cc", "Cs", "Cn", "Co", "Zl", "Zp")), min_size=1, max_size=80).filter(
    lambda s: s == s.strip()
)
_cameras = st.fixed_dictionaries(
    {
        "name": _printable,
        "sensor_width_mm": st.floats(0.5, 100),
        "sensor_height_mm": st.floats(0.5, 100),
        "image_width_px": st.integers(16, 100_000),
        "image_height_px": st.integers(16, 100_000),
        "focal_length_mm": st.floats(0.5, 5_000),
    }
)


def _refused_by_plausibility(c: dict) -> bool:
    """The refusals of the import, computed here from their definitions: an angle of view of 160 deg or more
    across the longer side, pixels twice as tall as wide (or wide as tall), a pitch under 0.5 µm."""
    w, h, f = c["sensor_width_mm"], c["sensor_height_mm"], c["focal_length_mm"]
    px, py = w / c["image_width_px"], h / c["image_height_px"]
    fov_deg = math.degrees(2 * math.atan(max(w, h) / (2 * f)))
    return fov_deg >= FOV_REFUSE_DEG or max(px, py) / min(px, py) >= PIXEL_ASPECT_REFUSE or min(px, py) * 1000 < PIXEL_REFUSE_UM


def _imported_or_skipped(cams: list[dict], data: bytes) -> None:
    """Every camera written comes back as written, or is skipped with its reason when no real camera is like it."""
    refused = [i for i, c in enumerate(cams) if _refused_by_plausibility(c)]
    if len(refused) == len(cams):
        with pytest.raises(CameraImportError, match="no camera of the file could be imported"):
            import_cameras(data)
        return
    result = import_cameras(data)
    assert [c.camera.model_dump(exclude={"aperture_mm", "m_f_mm"}) for c in result.cameras] == [
        c for i, c in enumerate(cams) if i not in refused
    ]
    assert [s.index for s in result.skipped] == refused
    assert all(s.reason for s in result.skipped)


@given(cams=st.lists(_cameras, min_size=1, max_size=5))
@settings(max_examples=60, deadline=None)
def test_any_mission_planner_file_round_trips(cams):
    body = "".join(
        f"<Camera><name>{escape(c['name'])}</name><flen>{c['focal_length_mm']!r}</flen><imgw>{c['image_width_px']}</imgw>"
        f"<imgh>{c['image_height_px']}</imgh><senw>{c['sensor_width_mm']!r}</senw><senh>{c['sensor_height_mm']!r}</senh></Camera>"
        for c in cams
    )
    _imported_or_skipped(cams, f'<?xml version="1.0" encoding="utf-8"?><Cameras>{body}</Cameras>'.encode())


@given(cams=st.lists(_cameras, min_size=1, max_size=5))
@settings(max_examples=60, deadline=None)
def test_any_qgroundcontrol_list_round_trips(cams):
    keys = {
        "name": "CameraName",
        "sensor_width_mm": "SensorWidth",
        "sensor_height_mm": "SensorHeight",
        "image_width_px": "ImageWidth",
        "image_height_px": "ImageHeight",
        "focal_length_mm": "FocalLength",
    }
    doc = [{keys[k]: v for k, v in c.items()} for c in cams]
    _imported_or_skipped(cams, json.dumps({"items": doc}).encode())


# --- hardening (issue 13): bounded cost, no 500 from a number, sigma under any of its names ------------

K_ROWS = "image_width: 4000\nimage_height: 3000\ncamera_matrix: [3246.75, 0, 2000, 0, 3246.75, 1500, 0, 0, 1]\n"


def test_yaml_is_built_by_libyaml_when_pyyaml_has_it():
    import yaml

    from app.services.cameras.import_safety import _CameraYamlLoader

    assert yaml.__with_libyaml__, "PyYAML without libyaml: reading YAML is ~30x slower"
    assert issubclass(_CameraYamlLoader, yaml.CSafeLoader)


def test_deep_yaml_nesting_is_refused_before_the_document_is_built():
    from app.services.cameras.import_safety import MAX_DEPTH

    _refused((K_ROWS + "x: " + "[" * (MAX_DEPTH + 1) + "]" * (MAX_DEPTH + 1) + "\n").encode(), "nested too deeply")
    # 60 kB of depth-300 lists took 5 s to compose in pure Python
    _refused((K_ROWS + "x: [" + ", ".join(["[" * 300 + "]" * 300] * 100) + "]\n").encode(), "nested too deeply")
    assert import_cameras((K_ROWS + "x: " + "[" * 8 + "1" + "]" * 8 + "\n").encode(), ImportOptions(pixel_size_um=1.54)).cameras


def test_a_yaml_file_of_too_many_nodes_is_refused():
    from app.services.cameras.import_safety import MAX_YAML_EVENTS

    _refused((K_ROWS + "points:\n" + "- 1\n" * (MAX_YAML_EVENTS + 10)).encode(), "YAML nodes")


def test_caps_are_per_syntax_json_lists_may_be_larger():
    from app.schemas.camera_import import MAX_BYTES_BY_SYNTAX

    assert MAX_BYTES_BY_SYNTAX["yaml"] < MAX_BYTES_BY_SYNTAX["json"] == MAX_IMPORT_BYTES
    yaml_file = (K_ROWS + "#" + "x" * MAX_BYTES_BY_SYNTAX["yaml"] + "\n").encode()
    _refused(yaml_file, "too large", str(MAX_BYTES_BY_SYNTAX["yaml"]), "YAML")
    xml_file = b"<Cameras>" + b" " * MAX_BYTES_BY_SYNTAX["xml"] + b"</Cameras>"
    _refused(xml_file, "too large", str(MAX_BYTES_BY_SYNTAX["xml"]), "XML")
    one = {
        "CameraName": "c",
        "SensorWidth": 6.16,
        "SensorHeight": 4.62,
        "ImageWidth": 4000,
        "ImageHeight": 3000,
        "FocalLength": 5,
    }
    listing = json.dumps([dict(one, CameraName=f"c{i}") for i in range(90)]).encode()
    padded = listing + b" " * (MAX_BYTES_BY_SYNTAX["yaml"] * 2 - len(listing))
    assert len(import_cameras(padded).cameras) == 90


def test_the_parse_stops_at_its_deadline():
    from app.services.cameras.import_safety import Deadline

    spent = Deadline(0.0)  # no processor time at all
    big = (K_ROWS + "points: [" + "1, " * 5000 + "1]\n").encode()
    with pytest.raises(CameraImportError, match="took more than"):
        import_cameras(big, deadline=spent)


@pytest.mark.parametrize(
    ("data", "field"),
    [
        (
            b'{"SensorWidth": 6.16, "SensorHeight": 4.62, "ImageWidth": '
            + b"1" * 5000
            + b', "ImageHeight": 3000, "FocalLength": 5}',
            "imageWidth",
        ),
        (
            b"image_width: " + b"9" * 5000 + b"\nimage_height: 480\ncamera_name: c\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n",
            "image_width",
        ),
        (
            b"image_width: 640\nimage_height: 480\ncamera_name: c\nK: [500, 0, 320, 0, 500, 240, 0, 0, " + b"1" * 4400 + b"]\n",
            "K",
        ),
        (b"image_width: 640\nimage_height: 480\ncamera_name: c\nK: [1.7e308, 0, 320, 0, 1.7e308, 240, 0, 0, 1]\n", "K fx"),
        (b"image_width: 640\nimage_height: 480\ncamera_name: c\nK: [500, 0, 320, 0, 1.7e308, 240, 0, 0, 1]\n", "K fy"),
        (b"image_width: 123456789\nimage_height: 480\ncamera_name: c\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n", "image_width"),
    ],
)
def test_numbers_no_camera_has_are_refused_naming_the_field(data, field):
    assert field in _refused(data)


# Spellings written by the tools: cv::calibrateCameraExtended's output as scripts name it, OpenCV's
# own camelCase, and opencv_interactive-calibration's cameraMatrix_std_dev (sigma of fx, fy, cx, cy).
@pytest.mark.parametrize(
    "key",
    [
        "std_deviations_intrinsics",
        "stdDeviationsIntrinsics",
        "cameraMatrix_std_dev",
        "camera_matrix_std_dev",
        "Std-Deviations-Intrinsics",
        "std_devs_intrinsics",
    ],
)
def test_the_standard_deviations_are_read_under_each_spelling(key):
    text = K_ROWS + f"{key}: [1.3, 1.1, 0.6, 0.5]\n"
    found = import_cameras(text.encode(), ImportOptions(pixel_size_um=1.54)).cameras[0]
    assert found.focal_length_std_px == pytest.approx(1.2)
    assert found.camera.m_f_mm == pytest.approx(1.2 * 0.00154, rel=1e-12)  # sigma_f [px] x pixel [mm]
    assert not any("No standard deviation" in n for n in found.notes)


def test_interactive_calibration_xml_with_camera_resolution():
    xml = b"""<?xml version="1.0"?>
<opencv_storage>
<framesCount>21</framesCount>
<cameraResolution>1280 720</cameraResolution>
<cameraMatrix type_id="opencv-matrix"><rows>3</rows><cols>3</cols><dt>d</dt>
  <data>1.25e+03 0. 6.4e+02 0. 1.25e+03 3.6e+02 0. 0. 1.</data></cameraMatrix>
<cameraMatrix_std_dev type_id="opencv-matrix"><rows>4</rows><cols>1</cols><dt>d</dt>
  <data>0. 1.25e+01 2.8 2.8</data></cameraMatrix_std_dev>
<dist_coeffs type_id="opencv-matrix"><rows>1</rows><cols>5</cols><dt>d</dt><data>0.1 -0.8 0. 0. 1.6</data></dist_coeffs>
</opencv_storage>"""
    found = import_cameras(xml, ImportOptions(pixel_size_um=3.0)).cameras[0]
    assert (found.image_width_px, found.image_height_px) == (1280, 720)
    assert found.camera.focal_length_mm == pytest.approx(1250 * 0.003)
    # fixed aspect ratio: OpenCV estimates one focal length and writes 0 for sigma_fx
    assert found.focal_length_std_px == pytest.approx(12.5)
    assert found.camera.m_f_mm == pytest.approx(12.5 * 0.003)
    assert found.distortion_coefficients == [0.1, -0.8, 0.0, 0.0, 1.6]


def test_no_standard_deviation_is_said_not_dropped():
    for data in (_read("opencv_calibration.xml"), (K_ROWS + "per_view_reprojection_errors: [0.2, 0.3]\n").encode()):
        found = import_cameras(data, ImportOptions(pixel_size_um=3.76)).cameras[0]
        assert found.camera.m_f_mm is None and found.focal_length_std_px is None
        assert any("No standard deviation of the focal length" in n for n in found.notes)
    zeros = import_cameras(
        (K_ROWS + "std_deviations_intrinsics: [0, 0, 0, 0]\n").encode(), ImportOptions(pixel_size_um=3.76)
    ).cameras[0]
    assert zeros.camera.m_f_mm is None and any("are 0" in n for n in zeros.notes)
    ros = import_cameras(_read("ros_camera_info.yaml"), ImportOptions(pixel_size_um=3.45)).cameras[0]
    assert not any("standard deviation" in n for n in ros.notes)  # camera_info has no field for it


def test_the_parse_deadline_counts_processor_time_not_waiting():
    import time

    from app.services.cameras.import_safety import Deadline

    deadline = Deadline(0.05)
    deadline.start()
    time.sleep(0.1)  # waiting (for the GIL, under load) spends no processor time of this thread
    deadline.check()


# --- issue 22: real files, entry by entry; plausibility; Kalibr; a plan's manual camera ------------------


def test_qgroundcontrols_own_list_imports_34_and_names_the_one_refused():
    # mavlink/qgroundcontrol src/Camera/CameraMetaData.json (tests/data/import/README.md): 35 cameras
    result = import_cameras(_read("qgc_CameraMetaData.json"))
    assert len(json.loads(_read("qgc_CameraMetaData.json"))) == 35
    assert len(result.cameras) == 34
    (skipped,) = result.skipped
    assert (skipped.index, skipped.name) == (31, "Flir Duo R")
    assert "sensor_width_mm" in skipped.reason and "sensor_height_mm" in skipped.reason  # 160 x 120 mm, over 100
    flagged = {c.name: [f.check for f in c.flags] for c in result.cameras if c.flags}
    # 1920 x 1080 on a 4.826 x 3.556 mm (4:3) sensor: 2.51 against 3.29 µm; the E90's 13.3056 x 8.656 mm on 5472 x 3648
    assert flagged == {"Workswell Wiris Security Visual Camera": ["non_square_pixels"], "Yuneec E90": ["non_square_pixels"]}
    gopro = next(c for c in result.cameras if c.name == "GoPro Hero 4")
    assert gopro.camera.focal_length_mm == 2.98 and gopro.flags == []  # 92 deg: wide, under the 120 deg flag


def _qgc_list(*cams: tuple[str, float, float, int, int, float]) -> bytes:
    keys = ("canonicalName", "sensorWidth", "sensorHeight", "imageWidth", "imageHeight", "focalLength")
    return json.dumps([dict(zip(keys, c)) for c in cams]).encode()


FC220 = ("FC220", 6.16, 4.62, 4000, 3000, 5.0)


def test_a_5_mm_lens_on_full_frame_is_flagged_a_2_mm_one_refused():
    result = import_cameras(_qgc_list(FC220, ("FF 5 mm", 36, 24, 6000, 4000, 5.0), ("FF 2 mm", 36, 24, 6000, 4000, 2.0)))
    assert [c.name for c in result.cameras] == ["FC220", "FF 5 mm"]
    (wide,) = result.cameras[1].flags
    assert wide.check == "wide_fov" and "149°" in wide.message  # 2 atan(36 / 10) = 149.0 deg
    (refused,) = result.skipped
    assert refused.name == "FF 2 mm" and "167°" in refused.reason  # 2 atan(36 / 4) = 167.3 deg, refused from 160


def test_pixels_under_1_um_are_flagged_under_half_a_micrometre_refused():
    result = import_cameras(_qgc_list(("0.8 um", 6.4, 4.8, 8000, 6000, 6.0), ("0.3 um", 1.2, 0.9, 4000, 3000, 1.0)))
    (flag,) = result.cameras[0].flags
    assert flag.check == "small_pixels" and "0.8 µm" in flag.message
    assert "0.3 µm" in result.skipped[0].reason


def test_swapped_image_sides_are_named_and_pixels_twice_as_tall_refused():
    result = import_cameras(_qgc_list(("portrait", 6.16, 4.62, 3000, 4000, 5.0), ("squeezed", 6.16, 4.62, 4000, 1000, 5.0)))
    (flag,) = result.cameras[0].flags
    assert flag.check == "non_square_pixels" and "swapped" in flag.message
    assert "factor of 3.00" in result.skipped[0].reason  # 4.62 / 1000 against 6.16 / 4000


def test_a_focal_length_long_for_the_sensor_is_flagged():
    (found,) = import_cameras(_qgc_list(("tele", 6.16, 4.62, 4000, 3000, 500.0))).cameras
    (flag,) = found.flags
    assert flag.check == "focal_length_for_sensor" and "65 times" in flag.message  # 500 / 7.70 mm


def test_a_list_of_only_refused_cameras_is_refused_with_their_reasons():
    _refused(_qgc_list(("FF 2 mm", 36, 24, 6000, 4000, 2.0)), "no camera of the file could be imported", "167°")


def test_mission_planner_list_with_a_broken_entry_imports_the_others():
    body = (
        b"<Cameras><Camera><name>good</name><flen>5</flen><imgw>4000</imgw><imgh>3000</imgh><senw>6.16</senw><senh>4.62</senh>"
        b"</Camera><Camera><name>bad</name><flen>5</flen></Camera></Cameras>"
    )
    result = import_cameras(body)
    assert [c.name for c in result.cameras] == ["good"]
    assert result.skipped[0].name == "bad" and "lacks <imgw>" in result.skipped[0].reason


def test_kalibr_camchain_of_euroc_with_the_pixel_size():
    # ethz-asl/voxblox euroc_camchain.yaml: two MT9V034 cameras, 752 x 480 px of 6.0 µm (Aptina's datasheet)
    result = import_cameras(_read("kalibr_euroc_camchain.yaml"), ImportOptions(pixel_size_um=6.0))
    assert result.format == "kalibr-camchain"
    cam0, cam1 = result.cameras
    assert cam0.name == "Kalibr cam0 (/cam0/image_raw)" and cam1.name == "Kalibr cam1 (/cam1/image_raw)"
    assert (cam0.image_width_px, cam0.image_height_px) == (752, 480)
    assert cam0.principal_point_px == (366.4281018364134, 248.8415565479774)
    assert cam0.distortion_model == "equidistant" and len(cam0.distortion_coefficients) == 4
    assert cam0.camera.focal_length_mm == pytest.approx((461.3418503026154 + 460.13885656354387) / 2 * 0.006, rel=1e-12)
    assert cam0.camera.sensor_width_mm == pytest.approx(752 * 0.006)
    # independent of the px -> mm conversion: the angle of view from the pixels, 2 atan(w / 2 f)
    fov_px = 2 * math.atan(752 / (2 * cam0.focal_length_px))
    assert float(field_of_view(cam0.camera.sensor_width_mm, cam0.camera.focal_length_mm)) == pytest.approx(fov_px, rel=1e-12)
    assert any("fisheye" in n for n in cam0.notes)  # equidistant: r = f theta, the edge at 752 / 461 rad = 93 deg


def test_kalibr_without_the_pixel_size_asks_for_it():
    result = import_cameras(_read("kalibr_euroc_camchain.yaml"))
    assert [c.needs for c in result.cameras] == [["pixel_size_um"], ["pixel_size_um"]]
    assert result.cameras[1].focal_length_px == pytest.approx((459.6820431465863 + 458.37659300282706) / 2)


def test_kalibr_radtan_in_omni_and_broken_skipped_with_their_reasons():
    result = import_cameras(_read("kalibr_radtan_omni_camchain.yaml"), ImportOptions(pixel_size_um=1.54))
    (cam0,) = result.cameras
    assert cam0.distortion_model == "radtan" and cam0.distortion_coefficients == [0.0123, -0.0456, 0.0001, -0.0002]
    assert cam0.camera.focal_length_mm == pytest.approx(3246.75 * 0.00154)
    omni, broken = result.skipped
    assert (omni.index, broken.index) == (1, 2)
    assert "omni is not a pinhole camera" in omni.reason
    assert "[fu, fv, pu, pv]" in broken.reason


@pytest.mark.parametrize(
    ("name", "height_m", "reference"),
    [
        ("qgc_manual_camera.plan", 50.0, "the launch point"),  # CameraCalc version 1: DistanceToSurfaceRelative
        ("qgc_manual_camera_v2.plan", 80.0, "the terrain (computed)"),  # version 2: DistanceMode 3
    ],
)
def test_a_plan_with_a_manual_camera_says_only_the_height_is_known_and_gives_it(name, height_m, reference):
    result = import_cameras(_read(name))
    assert result.cameras == [] and result.skipped == []
    (survey,) = result.surveys
    assert survey.manual_camera and survey.distance_to_surface_m == height_m and survey.distance_reference == reference
    (note,) = result.notes
    assert "manual camera" in note and f"{height_m:g} m above {reference}" in note
    assert "no camera in the JSON" not in note


def test_a_plan_with_a_camera_gives_its_survey_height_too():
    result = import_cameras(_read("qgc_survey.plan"))
    (survey,) = result.surveys
    assert (survey.camera_name, survey.manual_camera, survey.distance_to_surface_m) == ("DJI Mavic Pro FC220", False, 100.0)


def test_a_plan_without_a_survey_says_so():
    plan = json.dumps({"fileType": "Plan", "groundStation": "QGroundControl", "mission": {"items": []}}).encode()
    _refused(plan, "plan without a survey")
