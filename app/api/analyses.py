"""The API routes of every analysis in the registry (:mod:`app.analyses`), under ``/api/v1``:

- ``POST /<name><api_path>``: the whole plan (``/horizon/analysis``, ``/compare``, ``/survey/impact``);
- ``POST /<name><part.path>``: each of its parts (``/horizon/sagitta``, ``/compare.csv``);
- ``POST /<name>/report``: the plan's PDF report, for an analysis with a page.
"""

from typing import Annotated, Literal

from fastapi import APIRouter, Query, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import Response

from app.analyses import ANALYSES, Analysis, Part
from app.api import ResultResponse
from app.deps import AppSettings, Catalog
from app.reports.pdf import PDF_RESPONSES, PaperQuery, Renderer, pdf_response


def _slug(path: str) -> str:
    return path.strip("/.").replace("-", "_").replace("/", "_") or "analysis"


def _part_endpoint(part: Part):
    model = part.request
    headers = {"Content-Disposition": f'attachment; filename="{part.filename}"'} if part.filename else None

    def endpoint(req: model, catalog: Catalog):  # type: ignore[valid-type]
        result = part.compute(catalog, req)
        if part.encode is None:
            return ResultResponse(result)
        return Response(part.encode(result), media_type=part.media_type, headers=headers)

    return endpoint


IncludeQuery = Annotated[
    Literal["plots"] | None,
    Query(
        description="'plots' adds every plot's data to the result; without it the plot lists are empty "
        "(the numbers, verdict and recommendations are all there; each plot is also at /<name>/plots/<id>.json)."
    ),
]


def _whole_endpoint(analysis: Analysis):
    model = analysis.request

    def endpoint(req: model, catalog: Catalog, include: IncludeQuery = None):  # type: ignore[valid-type]
        return ResultResponse(analysis.compute(catalog, req, plots=include == "plots"))

    return endpoint


def _report_endpoint(analysis: Analysis):
    from app.reports.pdf import TitleQuery

    model = analysis.request

    async def report(
        plan: model,
        request: Request,
        catalog: Catalog,
        settings: AppSettings,  # type: ignore[valid-type]
        renderer: Renderer,
        title_block: TitleQuery,
        paper: PaperQuery = "a4",
    ) -> Response:
        result = await run_in_threadpool(analysis.run, catalog, plan)
        form = analysis.plan_form(plan)
        return await pdf_response(analysis, request, catalog, settings, renderer, form, result, paper, title_block)

    return report


def add_routes(router: APIRouter, analysis: Analysis) -> None:
    """The API routes of one analysis, added to ``router``."""
    router.add_api_route(
        f"/{analysis.name}{analysis.api_path}",
        _whole_endpoint(analysis),
        methods=["POST"],
        tags=[analysis.name],
        response_model=analysis.result,
        summary=analysis.summary,
        name=f"{analysis.name}_{_slug(analysis.api_path)}",
    )
    for part in analysis.parts:
        # a part without a result model (the CSV) documents its media type instead
        plain = (
            {"response_class": Response, "responses": {200: {"content": {part.media_type: {}}}}} if part.result is None else {}
        )
        router.add_api_route(
            f"/{analysis.name}{part.path}",
            _part_endpoint(part),
            methods=["POST"],
            tags=[analysis.name],
            response_model=part.result,
            summary=part.summary,
            name=f"{analysis.name}_{_slug(part.path)}",
            **plain,
        )
    if analysis.has_page:
        router.add_api_route(
            f"/{analysis.name}/report",
            _report_endpoint(analysis),
            methods=["POST"],
            tags=[analysis.name],
            response_class=Response,
            responses=PDF_RESPONSES,
            summary="The plan's PDF report (A4 or Letter)",
            name=f"{analysis.name}_report",
        )


def router_for(analyses: tuple[Analysis, ...]) -> APIRouter:
    """The API routes of ``analyses`` (a test builds one from a registry of its own)."""
    router = APIRouter()
    for analysis in analyses:
        add_routes(router, analysis)
    return router


router = router_for(ANALYSES)
