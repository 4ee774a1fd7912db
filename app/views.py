"""What every analysis page shows, the same way for the page, its fragment, its twins and its PDF.

:func:`evaluate` reads the plan from the query string and runs the analysis once; :func:`context` is
what the templates get. The web routes (``app/web/analysis_pages.py``) and the PDF report
(``app/reports``) both take them from here, so the report shows what the page shows.
"""

from collections.abc import Mapping
from typing import Any
from urllib.parse import parse_qsl

from pydantic import BaseModel

from app.analyses import Analysis
from app.cache import LRUCache
from app.catalog import CameraCatalog
from app.errors import InputError
from app.figures.export import plots_of
from app.figures.plotly import figure, heatmap
from app.plans import CUSTOM_PREFIX, PlanForm, form_defaults
from app.schemas.common import CustomCamera
from app.schemas.form_bounds import form_bounds
from app.schemas.plots import HeatmapData, PlotData

FIGURE_SETS = 16
"""Figure sets kept, by result: a cached result's page, fragment and lazily loaded plots build them once."""
_FIGURES: LRUCache[tuple[BaseModel, dict[str, dict]]] = LRUCache(FIGURE_SETS)
FIGURES_KEPT = 256
"""Figures kept by their plot's content: a new plan changes a few of a page's plots (a new slope 5 of the horizon's 17),
and the others' figures, the same plot data, are not built again."""
_FIGURE_OF_PLOT: LRUCache[dict] = LRUCache(FIGURES_KEPT)


def _figure(plot: PlotData | HeatmapData) -> dict:
    """The figure of one plot; a figure is a pure function of its plot's data, and is never changed once built."""
    key = (type(plot).__name__, plot.model_dump_json())
    return _FIGURE_OF_PLOT.get_or_compute(key, lambda: heatmap(plot) if isinstance(plot, HeatmapData) else figure(plot))


def figures_of(result: BaseModel) -> dict[str, dict]:
    """Plotly figures of every PlotData / HeatmapData found in the result's top-level lists (built once
    per result object; results are never mutated, and the entry holds the result so its id stays its own)."""
    key = id(result)
    kept = _FIGURES.get(key)
    if kept is not None and kept[0] is result:
        return kept[1]
    built = {pid: _figure(p) for pid, p in plots_of(result).items()}
    _FIGURES.put(key, (result, built))
    return built


def evaluate(analysis: Analysis, params: Mapping, catalog: CameraCatalog, plots: bool = True) -> tuple[PlanForm, Any]:
    """The plan of a query string and its result (None when the plan is not valid); ``plots=False``: the
    result without its plots, which an analysis with optional plots does not build."""
    form = analysis.parse_plan(params)
    result = None
    if form.plan is not None:
        try:
            result = analysis.compute(catalog, form.plan, plots=plots)
        except InputError as exc:
            form.absorb(exc)
    return form, result


def bounds(analysis: Analysis) -> dict[str, dict]:
    """The form's min and max of every number field: the schema's bounds, a scaled field's in its units."""
    out = {**form_bounds(analysis.request), **form_bounds(CustomCamera, CUSTOM_PREFIX)}
    for f in analysis.form.scaled.values() if analysis.form else ():
        if f.target in out:
            out[f.name] = {k: (v / f.factor if k in ("min", "max") else v) for k, v in out[f.target].items()}
    return out


def urls(analysis: Analysis, form: PlanForm) -> dict:
    q = form.query
    suffix = f"?{q}" if q else ""
    name = analysis.name
    return {
        "plan_url": f"/{name}{suffix}",
        "json_url": f"/{name}.json{suffix}",
        "csv_url": f"/{name}.csv{suffix}",
        "pdf_url": f"/{name}/report.pdf{suffix}",
        "query": q,
        "query_pairs": parse_qsl(q),
        "section_urls": {sec.id: f"/{name}/sections/{sec.id}{suffix}" for sec in analysis.sections},
    }


EAGER_FIGURES = 2
"""Figures a page or fragment carries inline; the others load from /<name>/figures/<id>.json as they
come into view, which keeps a fragment small. The PDF carries them all."""


def figures(result: BaseModel, lazy: bool = False) -> dict[str, dict]:
    everything = figures_of(result)
    return dict(list(everything.items())[:EAGER_FIGURES]) if lazy else everything


def context(analysis: Analysis, catalog: CameraCatalog, form: PlanForm, result, lazy: bool = False) -> dict:
    return {
        "title": analysis.title,
        "page": analysis.name,
        "form": form,
        "form_declaration": analysis.form,
        "values": {**form_defaults(analysis.request), **form.values},
        "bounds": bounds(analysis),
        "errors": form.errors,
        "result": result,
        "figures": figures(result, lazy) if result is not None else {},
        "figure_heights": {k: f["layout"].get("height") for k, f in figures_of(result).items()} if result is not None else {},
        **urls(analysis, form),
        **analysis.context(catalog, form, result),
    }


def json_link(analysis: Analysis, form: PlanForm) -> dict[str, str]:
    return {"Link": f'<{urls(analysis, form)["json_url"]}>; rel="alternate"; type="application/json"'}


def html_link(analysis: Analysis, form: PlanForm) -> dict[str, str]:
    return {"Link": f'<{urls(analysis, form)["plan_url"]}>; rel="alternate"; type="text/html"'}
