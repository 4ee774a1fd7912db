"""Loading the camera catalog from ``cameras/``: one YAML or JSON file per camera."""

import json
from collections.abc import Iterator, Mapping
from pathlib import Path

import yaml
from pydantic import ValidationError

from app.schemas.camera import CameraSpec
from app.schemas.common import FROM_TEXT


class CatalogError(RuntimeError):
    """A catalog file is unreadable or invalid; the message names the file and the field."""


def _read(path: Path) -> object:
    text = path.read_text(encoding="utf-8")
    if path.suffix == ".json":
        return json.loads(text)
    return yaml.safe_load(text)


class CameraCatalog(Mapping[str, CameraSpec]):
    """The cameras known to the app, keyed by id. Lookups never touch the file system."""

    def __init__(self, cameras: dict[str, CameraSpec]):
        self._cameras = dict(sorted(cameras.items(), key=lambda kv: kv[1].name.lower()))

    def __getitem__(self, camera_id: str) -> CameraSpec:
        return self._cameras[camera_id]

    def __iter__(self) -> Iterator[str]:
        return iter(self._cameras)

    def __len__(self) -> int:
        return len(self._cameras)

    @classmethod
    def load(cls, directory: Path) -> "CameraCatalog":
        cameras: dict[str, CameraSpec] = {}
        files = sorted(p for p in directory.iterdir() if p.suffix in {".yaml", ".yml", ".json"})
        if not files:
            raise CatalogError(f"no camera files (*.yaml, *.json) in {directory}")
        for path in files:
            try:
                spec = CameraSpec.model_validate(_read(path), context=FROM_TEXT)
            except (OSError, ValueError, yaml.YAMLError) as exc:
                if isinstance(exc, ValidationError):
                    problems = "; ".join(
                        f"field '{'.'.join(str(p) for p in e['loc']) or '(file)'}': {e['msg']}" for e in exc.errors()
                    )
                else:
                    problems = str(exc)
                raise CatalogError(f"camera file {path.name}: {problems}") from exc
            if spec.id != path.stem:
                raise CatalogError(f"camera file {path.name}: field 'id' is '{spec.id}', expected '{path.stem}'")
            cameras[spec.id] = spec
        return cls(cameras)
