"""The cameras page ``/cameras``: the catalog with its sources, and the import of camera files.

An imported camera is never stored on the server: the page hands it back as links that carry it in
the plan URL of every analysis page, and ``static/cameras.js`` keeps a list in the browser.
"""

from urllib.parse import urlencode

from fastapi import APIRouter, Request
from fastapi.responses import HTMLResponse, Response
from pydantic import ValidationError

from app.analyses import PAGES
from app.catalog import CameraCatalog
from app.deps import Catalog
from app.errors import InputError
from app.plans import CUSTOM, CUSTOM_PREFIX
from app.plans.compare import custom_token
from app.schemas.camera_export import EXPORT_FILES, EXPORT_LABELS, ExportFormat
from app.schemas.camera_import import FORMAT_LABELS, MAX_IMPORT_BYTES, ImportResult
from app.schemas.common import FROM_TEXT, CustomCamera
from app.services.cameras import camera_out
from app.services.cameras.export import export_camera, export_filename
from app.templating import NAV, templates
from app.uploads import read_import, run_import_off_loop

router = APIRouter(include_in_schema=False)

TITLE = "Cameras"
COMPARE_WITH = ("dji-fc220", "dji-fc350@14", "dji-fc550raw", "sony-ilce-7rm2")
"""The paper's cameras an imported one is compared with by its "Use in compare" link."""
NOT_ANALYSES = ("/compare", "/cameras", "/validation")


def analysis_links(camera: CustomCamera) -> list[dict[str, str]]:
    """Links that open each analysis page (and the comparison) with the camera in the plan URL."""
    fields = {name: getattr(camera, name) for name in CustomCamera.model_fields if getattr(camera, name) is not None}
    query = urlencode(
        {"camera": CUSTOM, **{CUSTOM_PREFIX + k: (f"{v:.8g}" if isinstance(v, float) else str(v)) for k, v in fields.items()}}
    )
    links = [{"label": label, "href": f"{href}?{query}"} for href, label in NAV if href not in NOT_ANALYSES]
    cams = urlencode([("cam", custom_token(camera)), *[("cam", c) for c in COMPARE_WITH]], safe="@:,=")
    links.append({"label": "Compare cameras", "href": f"/compare?{cams}"})
    return links


def export_links(camera: CustomCamera) -> list[dict[str, str]]:
    """Links that download the camera as a file of each export format (``GET /cameras/export``)."""
    fields = {
        CUSTOM_PREFIX + k: (f"{v!r}" if isinstance(v, float) else str(v)) for k, v in camera.model_dump(exclude_none=True).items()
    }
    return [{"label": fmt, "href": f"/cameras/export?{urlencode({'format': fmt, **fields})}"} for fmt in EXPORT_FILES]


def height_links(height_m: float) -> list[dict[str, str]]:
    """Links that open each analysis taking a height (``height_m``) with a plan's survey height."""
    query = urlencode({"height_m": f"{height_m:g}"})
    return [{"label": a.nav_label, "href": f"/{a.name}?{query}"} for a in PAGES if "height_m" in a.request.model_fields]


def _imported(result: ImportResult) -> list[dict]:
    """What the browser keeps of each complete camera: its name, token and links."""
    return [
        {
            "name": c.camera.name,
            "token": custom_token(c.camera),
            "camera": c.camera.model_dump(exclude_none=True),
            "links": analysis_links(c.camera),
        }
        for c in result.cameras
        if c.camera is not None
    ]


def _context(catalog: CameraCatalog, result: ImportResult | None = None, error: str | None = None) -> dict:
    return {
        "title": TITLE,
        "page": "cameras",
        "catalog": [camera_out(spec) for spec in catalog.values()],
        "formats": FORMAT_LABELS,
        "max_bytes": MAX_IMPORT_BYTES,
        "result": result,
        "links": {i: analysis_links(c.camera) for i, c in enumerate(result.cameras) if c.camera is not None} if result else {},
        "export_links": {i: export_links(c.camera) for i, c in enumerate(result.cameras) if c.camera is not None}
        if result
        else {},
        "export_formats": EXPORT_LABELS,
        "imported": _imported(result) if result else [],
        "height_links": {i: height_links(sv.distance_to_surface_m) for i, sv in enumerate(result.surveys)} if result else {},
        "error": error,
    }


@router.get("/cameras")
def cameras_page(request: Request, catalog: Catalog) -> HTMLResponse:
    return templates.TemplateResponse(
        request,
        "cameras/page.html",
        _context(catalog),
        headers={"Link": '</api/v1/cameras>; rel="alternate"; type="application/json"'},
    )


@router.get("/cameras/export")
def cameras_export(request: Request, format: ExportFormat = "qgroundcontrol") -> Response:
    """An imported camera, carried in the URL as its ``custom_`` fields, downloaded as a file."""
    fields = {k.removeprefix(CUSTOM_PREFIX): v for k, v in request.query_params.items() if k.startswith(CUSTOM_PREFIX)}
    try:
        camera = CustomCamera.model_validate(fields, context=FROM_TEXT)
    except ValidationError as exc:
        e = exc.errors()[0]
        raise InputError(tuple(CUSTOM_PREFIX + str(p) for p in e["loc"]), e["msg"], e["type"]) from exc
    return Response(
        export_camera(camera, format),
        media_type=EXPORT_FILES[format][0],
        headers={"Content-Disposition": f'attachment; filename="{export_filename(camera, format)}"'},
    )


@router.post("/cameras/import")
async def cameras_import(request: Request, catalog: Catalog) -> HTMLResponse:
    """The import form's answer: the fragment for htmx (a refusal shown in it, status 200 so that
    htmx swaps it in), the whole page for a browser without script (a refusal as 422)."""
    result, error = None, None
    try:
        data, options = await read_import(request)
        result = await run_import_off_loop(data, options)
    except InputError as exc:
        field = str(exc.loc[-1]) if exc.loc else "file"
        error = exc.msg if field == "file" else f"{field}: {exc.msg}"
    ctx = _context(catalog, result, error)
    if request.headers.get("hx-request") == "true":
        return templates.TemplateResponse(request, "cameras/_import.html", ctx)
    return templates.TemplateResponse(request, "cameras/page.html", ctx, status_code=422 if error else 200)
