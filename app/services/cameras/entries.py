"""Reading a camera file's values and entries: numbers checked as they are read, keys compared
without case, and a list imported entry by entry (:class:`Found`)."""

import re
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from pydantic import ValidationError

from app.schemas.camera_import import (
    FORMAT_LABELS,
    ImportedCamera,
    ImportResult,
    PlanSurvey,
    SkippedCamera,
)
from app.schemas.common import FROM_TEXT, CustomCamera
from app.services.cameras.import_safety import (
    CameraImportError,
)

MAX_CAMERAS = 100
MAX_PIXELS = next(m.le for m in CustomCamera.model_fields["image_width_px"].metadata if hasattr(m, "le"))
MAX_FOCAL_PX = 5e7
"""Largest fx or fy of a camera matrix: 5000 mm on 0.1 µm pixels, the bounds of a custom camera. [px]"""


# --- numbers -----------------------------------------------------------------------------------


def number(value, what: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise CameraImportError(f"{what} is not a number: {str(value)[:40]!r}") from None
    if not np.isfinite(x):
        raise CameraImportError(f"{what} is not a finite number" + ("" if np.isnan(x) else ": too large"))
    return x


def count(value, what: str) -> int:
    x = number(value, what)
    if x != int(x) or x <= 0:
        raise CameraImportError(f"{what} must be a positive whole number of pixels, not {x:g}")
    if x > MAX_PIXELS:
        raise CameraImportError(f"{what} must be at most {MAX_PIXELS} pixels, not {x:g}")
    return int(x)


def numbers(value, what: str) -> list[float]:
    if isinstance(value, str):
        value = value.split()
    if not isinstance(value, list):
        raise CameraImportError(f"{what} is not a list of numbers")
    return [number(v, what) for v in value[:64]]


def lower_keys(d: dict) -> dict:
    return {str(k).lower(): v for k, v in d.items()}


def plain_key(name) -> str:
    return re.sub(r"[\s_-]", "", str(name)).lower()


def plain_keys(d: dict) -> dict:
    """Keys compared without case, ``_`` or ``-`` (OpenCV's tools write both camelCase and snake_case)."""
    return {plain_key(k): v for k, v in d.items()}


def custom_camera(data: dict, source: str) -> CustomCamera:
    try:
        return CustomCamera.model_validate(data, context=FROM_TEXT)
    except ValidationError as exc:
        problems = "; ".join(f"{'.'.join(map(str, e['loc'])) or 'camera'}: {e['msg']}" for e in exc.errors())
        raise CameraImportError(f"{source}: outside what the planner accepts ({problems})") from exc


# --- a file's entries, each imported or skipped with its reason --------------------------------------


@dataclass
class Found:
    cameras: list[ImportedCamera] = field(default_factory=list)
    skipped: list[SkippedCamera] = field(default_factory=list)
    surveys: list[PlanSurvey] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def entry(self, index: int, name: str, build: Callable[[], ImportedCamera]) -> None:
        """Import one entry of a list; a refusal skips it with its reason and the others go on."""
        if index >= MAX_CAMERAS:
            if index == MAX_CAMERAS:
                self.notes.append(f"The file lists more than {MAX_CAMERAS} cameras: the first {MAX_CAMERAS} were read.")
            return
        try:
            self.cameras.append(build())
        except CameraImportError as exc:
            reason = str(exc).removeprefix(f"{name}: ")  # the entry is named beside its reason
            self.skipped.append(SkippedCamera(index=index, name=name, reason=reason))

    def result(self, fmt: str) -> ImportResult:
        if not self.cameras and self.skipped and not self.surveys:
            reasons = "; ".join(f"'{s.name}': {s.reason}" for s in self.skipped[:5])
            raise CameraImportError(f"no camera of the file could be imported: {reasons}")
        return ImportResult(
            format=fmt,
            format_label=FORMAT_LABELS[fmt],
            cameras=self.cameras,
            skipped=self.skipped,
            surveys=self.surveys,
            notes=self.notes,
        )
