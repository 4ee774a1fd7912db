"""The PDF of an analysis plan: its report HTML printed by the app's warm Chromium.

The report's title block (project, client, surveyor, revision) comes from query parameters of both
report routes, :data:`TitleQuery` on the API's and :func:`title_block_of` on the page's link, whose
query string also holds the plan. Without Chromium the PDF answers 503 with the install command, and
everything else keeps working.
"""

from typing import Annotated

from fastapi import Depends, HTTPException, Query, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.exceptions import RequestValidationError
from fastapi.responses import Response
from pydantic import ValidationError

from app.analyses import Analysis
from app.catalog import CameraCatalog
from app.deps import plotly_js_path
from app.plans import PlanForm
from app.reports.renderer import Paper, PdfRenderer, RendererUnavailable, install_hint
from app.reports.report import footer_title, report_html
from app.schemas.common import FROM_TEXT, ErrorResponse
from app.schemas.report import TitleBlock
from app.settings import Settings, get_settings

PaperQuery = Annotated[Paper, Query(description="Paper size: a4 or letter.")]
TitleQuery = Annotated[TitleBlock, Query()]
"""The title block's project, client, surveyor and revision, each an optional query parameter."""


def title_block_of(request: Request) -> TitleBlock:
    """The title block in a query string that also holds the plan (``/<name>/report.pdf?<plan>``);
    a bad field is a 422 naming it, as :data:`TitleQuery` gives the API route."""
    try:
        params = dict(request.query_params)
        if "appendix" in params:  # the page's checkboxes send one key per appendix
            params["appendix"] = request.query_params.getlist("appendix")
        return TitleBlock.model_validate(params, context=FROM_TEXT)
    except ValidationError as exc:
        raise RequestValidationError([{**e, "loc": ("query", *e["loc"])} for e in exc.errors(include_url=False)]) from exc


PDF_RESPONSES = {
    200: {
        "content": {"application/pdf": {"schema": {"type": "string", "format": "binary"}}},
        "description": "The report as a PDF.",
    },
    503: {"model": ErrorResponse, "description": "Chromium is not installed on the server: the detail says how to install it."},
}


def new_renderer(settings: Settings) -> PdfRenderer:
    return PdfRenderer(
        settings.chromium_path,
        plotly_js_path(),
        max_pages=settings.pdf_pages,
        max_queue=settings.pdf_queue,
        deadline_s=settings.pdf_deadline_s,
        nice=settings.pdf_nice,
    )


def get_renderer(request: Request) -> PdfRenderer:
    """The app's renderer (made in the lifespan; made here when an app runs without one)."""
    renderer = getattr(request.app.state, "pdf_renderer", None)
    if renderer is None:
        renderer = request.app.state.pdf_renderer = new_renderer(get_settings())
    return renderer


Renderer = Annotated[PdfRenderer, Depends(get_renderer)]


async def pdf_response(
    analysis: Analysis,
    request: Request,
    catalog: CameraCatalog,
    settings: Settings,
    renderer: PdfRenderer,
    form: PlanForm,
    result,
    paper: Paper,
    title_block: TitleBlock,
) -> Response:
    if not settings.chromium_path.is_file():
        raise HTTPException(503, install_hint(settings.chromium_path))
    try:
        # refused before any work when the queue is full; the HTML is built off the event loop, and a
        # report whose client has gone is not printed
        renderer.check_capacity()
        html = await run_in_threadpool(report_html, analysis, request, catalog, settings, form, result, paper, title_block)
        pdf = await renderer.pdf(html, paper, footer_title(analysis, title_block), is_disconnected=request.is_disconnected)
    except RendererUnavailable as exc:
        # busy, closing or past its deadline: a plain sentence, and when to try again where that is known
        retry = getattr(exc, "retry_after", None)
        raise HTTPException(503, str(exc), headers={"Retry-After": str(retry)} if retry else None) from exc
    headers = {"Content-Disposition": f'attachment; filename="{analysis.name}-report-{paper}.pdf"'}
    return Response(pdf, media_type="application/pdf", headers=headers)
