"""The pages of every analysis in the registry (:mod:`app.analyses`) that has one.

``/<name>`` is the page, ``/<name>/results`` the fragment htmx swaps in (with the plan's page URL in
``HX-Replace-Url``), ``/<name>.json`` and ``/<name>.csv`` its twins (announced in a
``Link: rel=alternate`` header, as datasette does), ``/<name>/report.pdf`` the "Download PDF" link and
``/<name>/plots/<plot id>.csv|json`` the data under each plot. A bad plan is a 422 on every twin.
"""

from fastapi import APIRouter, HTTPException, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import HTMLResponse, JSONResponse, Response
from pydantic_core import to_json

from app import views
from app.analyses import PAGES, Analysis, ResultCache
from app.deps import AppSettings, Catalog
from app.errors import InputError
from app.figures import export
from app.plans import PlanForm
from app.reports.pdf import PaperQuery, Renderer, pdf_response
from app.templating import templates


def invalid(form: PlanForm) -> JSONResponse:
    """The 422 of a plan that could not be evaluated, one entry per form field."""
    detail = [{"loc": ["query", k], "msg": v, "type": "value_error"} for k, v in form.errors.items()]
    return JSONResponse({"detail": detail}, status_code=422)


def add_routes(router: APIRouter, analysis: Analysis) -> None:
    """The page, fragment, twins, PDF and plot routes of one analysis, added to ``router``."""
    name = analysis.name
    fragments = ResultCache()

    def page(request: Request, catalog: Catalog) -> HTMLResponse:
        form, result = views.evaluate(analysis, request.query_params, catalog)
        ctx = views.context(analysis, catalog, form, result, lazy=True)
        return templates.TemplateResponse(request, f"{name}/page.html", ctx, headers=views.json_link(analysis, form))

    def fragment(request: Request, catalog: Catalog) -> HTMLResponse:
        form, result = views.evaluate(analysis, request.query_params, catalog)
        headers = views.json_link(analysis, form)
        if result is None:
            # keep the last good results on screen; only the field messages (out of band) change
            headers["HX-Reswap"] = "none"
            ctx = {**views.context(analysis, catalog, form, result, lazy=True), "fragment": True}
            return templates.TemplateResponse(request, f"{name}/_results.html", ctx, headers=headers)
        headers["HX-Replace-Url"] = views.urls(analysis, form)["plan_url"]
        # a valid plan's fragment is a pure function of the plan and its query: rendered once
        key = (id(catalog), form.plan.model_dump_json(), form.query)
        html = fragments.get_or_compute(
            key,
            lambda: templates.get_template(f"{name}/_results.html").render(
                {**views.context(analysis, catalog, form, result, lazy=True), "fragment": True}
            ),
        )
        return HTMLResponse(html, headers=headers)

    def twin_json(request: Request, catalog: Catalog) -> Response:
        """The plan's result as the API gives it: plots only with ``include=plots``."""
        plots = request.query_params.get("include") == "plots"
        form, result = views.evaluate(analysis, request.query_params, catalog, plots=plots)
        if result is None:
            return invalid(form)
        return Response(result.model_dump_json(), media_type="application/json", headers=views.html_link(analysis, form))

    def twin_csv(request: Request, catalog: Catalog) -> Response:
        form, result = views.evaluate(analysis, request.query_params, catalog)
        if result is None:
            return invalid(form)
        disposition = f'attachment; filename="{analysis.csv_filename or name + "-key-numbers.csv"}"'
        # angles in the unit the page's picker chose (units= on its links)
        body = export.in_angle_unit(analysis.csv(result), request.query_params.get("units"))
        return Response(body, media_type="text/csv; charset=utf-8", headers={"Content-Disposition": disposition})

    async def report_pdf(
        request: Request, catalog: Catalog, settings: AppSettings, renderer: Renderer, paper: PaperQuery = "a4"
    ) -> Response:
        from app.reports.pdf import title_block_of

        title_block = title_block_of(request)
        form, result = await run_in_threadpool(views.evaluate, analysis, request.query_params, catalog)
        if result is None:
            return invalid(form)
        return await pdf_response(analysis, request, catalog, settings, renderer, form, result, paper, title_block)

    def plot_data(request: Request, plot_id: str, fmt: str, catalog) -> Response:
        form, result = views.evaluate(analysis, request.query_params, catalog)
        if result is None:
            return invalid(form)
        plot = export.plots_of(result).get(plot_id)
        if plot is None:
            raise HTTPException(404, f"no plot {plot_id!r} in the {name} analysis")
        if fmt == "csv":
            disposition = f'attachment; filename="{name}-{plot.id}.csv"'
            body = export.in_angle_unit(export.to_csv(plot), request.query_params.get("units"))
            return Response(body, media_type="text/csv; charset=utf-8", headers={"Content-Disposition": disposition})
        return Response(export.to_json(plot), media_type="application/json")

    def plot_figure(request: Request, plot_id: str, catalog: Catalog) -> Response:
        """One plot's Plotly figure, for a page that draws it when it comes into view (the result is cached)."""
        form, result = views.evaluate(analysis, request.query_params, catalog)
        if result is None:
            return invalid(form)
        fig = views.figures_of(result).get(plot_id) if plot_id in export.plots_of(result) else None
        if fig is None:
            raise HTTPException(404, f"no plot {plot_id!r} in the {name} analysis")
        return Response(
            to_json(fig, inf_nan_mode="null"), media_type="application/json", headers={"Cache-Control": "private, max-age=300"}
        )

    sections = {sec.id: sec for sec in analysis.sections}

    def section(request: Request, section_id: str, catalog: Catalog) -> HTMLResponse:
        """A part of the page computed when it comes into view (:class:`app.analyses.Section`)."""
        sec = sections.get(section_id)
        if sec is None:
            raise HTTPException(404, f"no section {section_id!r} in the {name} analysis")
        form = analysis.parse_plan(request.query_params)
        found = None
        if form.plan is not None:
            try:
                found = sec.compute(catalog, form.plan)
            except InputError as exc:
                form.absorb(exc)
        if found is None:
            return invalid(form)
        ctx = {**views.urls(analysis, form), "values": form.values, "section": found}
        return templates.TemplateResponse(request, f"{name}/_{sec.id}.html", ctx)

    def plot_csv(request: Request, plot_id: str, catalog: Catalog) -> Response:
        return plot_data(request, plot_id, "csv", catalog)

    def plot_json(request: Request, plot_id: str, catalog: Catalog) -> Response:
        return plot_data(request, plot_id, "json", catalog)

    for path, endpoint, suffix in (
        (f"/{name}", page, "page"),
        (f"/{name}/results", fragment, "results"),
        (f"/{name}.json", twin_json, "json"),
        (f"/{name}.csv", twin_csv, "csv"),
        (f"/{name}/report.pdf", report_pdf, "report_pdf"),
        (f"/{name}/plots/{{plot_id}}.csv", plot_csv, "plot_csv"),
        (f"/{name}/plots/{{plot_id}}.json", plot_json, "plot_json"),
        (f"/{name}/figures/{{plot_id}}.json", plot_figure, "plot_figure"),
        (f"/{name}/sections/{{section_id}}", section, "section"),
    ):
        router.add_api_route(path, endpoint, methods=["GET"], name=f"{name}_{suffix}")


def router_for(analyses: tuple[Analysis, ...]) -> APIRouter:
    """The page routes of ``analyses`` (a test builds one from a registry of its own)."""
    router = APIRouter(include_in_schema=False)
    for analysis in analyses:
        add_routes(router, analysis)
    return router


router = router_for(PAGES)
