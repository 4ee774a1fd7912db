"""The analyses of OptoNav Planner, each declared once.

Every route, page, JSON twin, CSV, PDF report, plot download and navigation entry is generated from
:data:`ANALYSES`:

- ``POST /api/v1/<name><api_path>`` runs the whole plan, each :class:`Part` adds an endpoint under
  ``/api/v1/<name>``, and ``POST /api/v1/<name>/report`` prints the PDF (``app/api/analyses.py``);
- an analysis with a page gets ``/<name>`` (page), ``/<name>/results`` (the htmx fragment),
  ``/<name>.json`` and ``/<name>.csv`` (its twins), ``/<name>/report.pdf`` and
  ``/<name>/plots/<id>.csv|json`` (``app/web/analysis_pages.py``), and a place in the navigation.

Adding an analysis is its model, schema, service, templates (``templates/<name>/page.html`` and
``_results.html``), tests, and one entry here.
"""

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import partial
from typing import Any

from pydantic import BaseModel

from app.cache import LRUCache
from app.catalog import CameraCatalog
from app.figures.export import key_numbers_csv
from app.forms import Form, form_of
from app.models.sea_state import DOUGLAS_SCALE, describe_sea_state, sea_state_wave_height_m
from app.papers import BENNETT_1982, BOBKIEWICZ, HARE_1995, IHO_S44, NAUS_2019, NAUS_WAZ
from app.plans import FormResult, PlanForm, parse_plan, plan_values
from app.plans import compare as compare_plan
from app.schemas import bearing as bearing_s
from app.schemas import celestial as celestial_s
from app.schemas import compare as compare_s
from app.schemas import horizon as horizon_s
from app.schemas import lab as lab_s
from app.schemas import survey as survey_s
from app.schemas.operating_point import OperatingPointResult, RequirementResult
from app.schemas.plots import without_plots
from app.schemas.survey_impact import SurveyImpactRequest
from app.services import bearing, celestial, compare, horizon, lab
from app.services.cameras import camera_choices, camera_sources
from app.services.horizon.catalog_fit import catalog_fit
from app.services.survey import impact as survey_impact
from app.units import angle_text

RESULTS_PER_ANALYSIS = 16
"""Results kept per analysis, by plan: the page, its fragment, its twins, the plot downloads and the
PDF of one plan then compute it once."""


class ResultCache(LRUCache):
    """Results by the plan's canonical JSON (:data:`RESULTS_PER_ANALYSIS` of them). The analyses are pure
    functions of the plan and the catalog, so a cached result is always the right one; results are never
    mutated."""

    def __init__(self, size: int = RESULTS_PER_ANALYSIS):
        super().__init__(size)


@dataclass(frozen=True)
class Part:
    """One more API endpoint of an analysis, for a piece of it (``POST /api/v1/<name><path>``)."""

    path: str
    request: type[BaseModel]
    result: type[BaseModel] | None
    run: Callable[[CameraCatalog, Any], Any]
    summary: str
    encode: Callable[[Any], bytes | str] | None = None
    """Serialises what ``run`` returns when it is not the result model itself (the accuracy map's arrays)."""
    media_type: str = "application/json"
    filename: str | None = None
    """Offered as a download under this name (a CSV)."""
    cached: bool = True
    """False for a part whose results are too big to keep (the accuracy map: up to a million cells)."""
    cache: ResultCache = field(default_factory=ResultCache, compare=False, repr=False)

    def compute(self, catalog: CameraCatalog, req: BaseModel):
        """``run(catalog, req)``, once per request body (the parts are pure functions too)."""
        if not self.cached:
            return self.run(catalog, req)
        return self.cache.get_or_compute((id(catalog), req.model_dump_json()), lambda: self.run(catalog, req))


@dataclass(frozen=True)
class Section:
    """A part of a page computed only when the reader scrolls to it, at ``/<name>/sections/<id>``.

    For a question whose answer costs more than the rest of the page together (the catalog asked the
    plan's question camera by camera), so that an input change answers at the page's usual speed and
    the section fills in when it comes into view. Its template is ``templates/<name>/_<id>.html``; it
    gets the section's result as ``section`` beside the page's context."""

    id: str
    run: Callable[[CameraCatalog, Any], BaseModel]
    """The section's result from the catalog and the page's plan (a pure function, cached by plan)."""
    cache: ResultCache = field(default_factory=ResultCache, compare=False, repr=False)

    def compute(self, catalog: CameraCatalog, plan: BaseModel):
        return self.cache.get_or_compute((id(catalog), plan.model_dump_json()), lambda: self.run(catalog, plan))


@dataclass(frozen=True)
class ReportParts:
    """What an analysis' PDF report takes from its page's results fragment, and what it adds.

    The parts are named by their kind, the class they carry in ``templates/<name>/_results.html``
    (``.key-numbers``, ``.advice``, ``.plots``): the report writes them into its print rules
    (``templates/report.html``), so the report layer and ``static/print.css`` never name an analysis.
    """

    first: tuple[str, ...] = (".key-numbers", ".advice")
    """The parts that open page 1 after the fragment's heading, in this order (selectors of its children)."""
    unwrap: tuple[str, ...] = ()
    """Wrappers whose children are laid out as parts of their own, so that ``first`` can order them."""
    appendix: tuple[str, ...] = (".plots", ".discrepancies")
    """The parts a client report leaves to its analysis appendix (``appendix=analysis``)."""
    extras: Callable[[Any], list[tuple[str, str]]] = lambda result: []
    """Topics and sentences page 1 adds under ``extras_title`` (the comparison's best cameras)."""
    extras_title: str = ""
    cameras: Callable[[CameraCatalog, Any, Any], list[tuple[str, list[str]]]] | None = None
    """Each camera of a plan and result with where its numbers come from; default the result's ``camera``."""
    inputs: Callable[[Any, Any], list[tuple[str, str]]] | None = None
    """Label and value of the inputs a page's own widget holds (the comparison's camera rows), for the
    inputs table, which reads every other field from the form's declaration."""
    inputs_covered: tuple[str, ...] = ()
    """The request's fields those rows stand for."""


@dataclass(frozen=True)
class Analysis:
    name: str
    """URL segment and template folder: ``/horizon``, ``/api/v1/horizon``, ``templates/horizon/``."""
    title: str
    request: type[BaseModel]
    result: type[BaseModel]
    run: Callable[[CameraCatalog, Any], BaseModel]
    summary: str
    """What the whole-plan endpoint returns, for the API documentation."""
    papers: tuple[str, ...] = ()
    """Full references of the papers the analysis implements, cited in its report."""
    nav_label: str | None = None
    """Its entry in the navigation; None: an API-only analysis, without a page or a report."""
    api_path: str = "/analysis"
    parts: tuple[Part, ...] = ()
    parse: Callable[[Mapping], PlanForm] | None = None
    """Reads a plan from a query string; default :func:`app.plans.parse_plan` on ``request``."""
    form_of: Callable[[Any], PlanForm] | None = None
    """The form of a plan validated from a JSON body, whose query reproduces it (a report's plan link);
    default the plan's fields as :func:`app.plans.plan_values` writes them."""
    context: Callable[[CameraCatalog, PlanForm, Any], dict] = lambda catalog, form, result: {}
    """What the page's templates need beyond the form and the result."""
    key_sections: tuple[str, ...] = ()
    """Result fields (dotted for a nested one) whose numbers make the page's key-number CSV, in order."""
    csv: Callable[[Any], str] | None = None
    """The page's CSV twin; default its key numbers (:func:`app.figures.export.key_numbers_csv` of
    ``key_sections``); the comparison: its table."""
    csv_filename: str | None = None
    """Name of the CSV download; default ``<name>-key-numbers.csv``."""
    validation_papers: tuple[str, ...] = ()
    """Papers of ``validation/cases.yaml`` whose published numbers the report's appendix lists."""
    report: ReportParts = ReportParts()
    """How its PDF report is laid out from the page's results (:class:`ReportParts`)."""
    sections: tuple[Section, ...] = ()
    """Parts of the page computed when they come into view (:class:`Section`)."""
    plots_optional: bool = False
    """``run`` takes ``plots=False`` and then builds no plots (nor what only they draw), leaving the result's plot
    lists empty: what the JSON API answers without ``include=plots``, at the cost of the numbers alone."""

    cache: ResultCache = field(default_factory=ResultCache, compare=False, repr=False)
    bare_cache: ResultCache = field(default_factory=ResultCache, compare=False, repr=False)
    """Results without their plots (:attr:`plots_optional`), by plan."""

    def __post_init__(self):
        if self.csv is None:
            object.__setattr__(self, "csv", partial(key_numbers_csv, sections=self.key_sections))

    @property
    def has_page(self) -> bool:
        return self.nav_label is not None

    @property
    def form(self) -> Form | None:
        """The page's form (:data:`app.forms.FORMS`), declared beside the request it fills."""
        return form_of(self.request)

    def compute(self, catalog: CameraCatalog, plan: BaseModel, plots: bool = True):
        """``run(catalog, plan)``, once per plan: the result of a plan seen before comes from the cache.

        ``plots=False``: the result with its plot lists empty (:func:`app.schemas.plots.without_plots`), the whole
        result's when it is kept, else, for an analysis whose plots are optional, one computed without them."""
        key = (id(catalog), plan.model_dump_json())
        if plots or not self.plots_optional:
            result = self.cache.get_or_compute(key, lambda: self.run(catalog, plan))
            return result if plots else without_plots(result)
        whole = self.cache.get(key)
        if whole is not None:
            return without_plots(whole)
        return self.bare_cache.get_or_compute(key, lambda: self.run(catalog, plan, plots=False))

    def parse_plan(self, params: Mapping) -> PlanForm:
        return (self.parse or partial(parse_plan, self.request))(params)

    def plan_form(self, plan: BaseModel) -> PlanForm:
        return self.form_of(plan) if self.form_of else FormResult(plan=plan, values=plan_values(plan), model=self.request)


def _cameras(catalog: CameraCatalog, form: PlanForm, result) -> dict:
    return {"cameras": camera_choices(catalog)}


def _horizon_context(catalog: CameraCatalog, form: PlanForm, result) -> dict:
    return {
        "cameras": camera_choices(catalog),
        "sea_states": [(n, f"{describe_sea_state(n)} (planner uses {sea_state_wave_height_m(n):g} m)") for n in DOUGLAS_SCALE],
    }


def _compare_context(catalog: CameraCatalog, form: compare_plan.CompareForm, result) -> dict:
    return {
        "values": compare_plan.form_values(form),
        "rows": compare_plan.display_rows(form),
        "table": compare.table(result) if result is not None else None,
        "cameras": camera_choices(catalog),
        "error_names": compare_plan.ERROR_NAMES,
        "error_labels": compare_plan.ERROR_LABELS,
    }


def _compare_ranking(result: compare_s.CompareResult) -> list[tuple[str, str]]:
    """The comparison's best cameras by the table's own measures (two cameras or more)."""
    rows = result.rows
    if len(rows) < 2:
        return []
    steadiest = min(rows, key=lambda r: r.roll_sigma_deg)
    finest = min(rows, key=lambda r: r.r_beta_deg)
    rotated = min(rows, key=lambda r: r.rotated_m_beta_deg)
    return [
        (
            "Smallest field roll σ",
            f"{steadiest.label}: roll σ {angle_text(steadiest.roll_sigma_deg, 4)}, pitch σ "
            f"{angle_text(steadiest.pitch_sigma_deg, 4)} (1σ) at {result.height_m:g} m over {result.sea_description}.",
        ),
        ("Finest slope resolution", f"{finest.label}: r_β = {angle_text(finest.r_beta_deg, 4)} per pixel (eq. 8)."),
        (
            "Smallest slope error",
            f"{rotated.label}: m_β = {angle_text(rotated.rotated_m_beta_deg, 4)} at β = {result.beta_deg:g}°, "
            f"rotated by the recommended ψ = {rotated.recommended_rotation_deg:.1f}° (best over ±{result.beta_max_deg:g}° "
            f"for a slope measured in pixel coordinates; the diagonal is {rotated.diagonal_rotation_deg:.1f}°).",
        ),
    ]


def _compare_cameras(catalog: CameraCatalog, plan: compare_s.CompareRequest, result) -> list[tuple[str, list[str]]]:
    named: dict[str, list[str]] = {}
    for entry, row in zip(plan.cameras, result.rows):
        named.setdefault(row.camera_name, camera_sources(catalog, entry.camera))
    return list(named.items())


def _compare_inputs(plan: compare_s.CompareRequest, result) -> list[tuple[str, str]]:
    """Each camera as the table names it, at the focal length used."""
    return [(f"Camera {i}", r.label + (" (custom)" if not r.camera_id else "")) for i, r in enumerate(result.rows, 1)]


HORIZON = Analysis(
    name="horizon",
    title="Roll & pitch from the sea horizon",
    nav_label="Horizon tilt",
    request=horizon_s.HorizonAnalysisRequest,
    result=horizon_s.HorizonAnalysisResult,
    run=horizon.analysis,
    summary="The whole horizon plan, as the page shows it",
    papers=(NAUS_2019, HARE_1995, IHO_S44),
    validation_papers=("naus2019", "survey"),
    report=ReportParts(
        # page 1: the verdict, what to change, what the order needs and the S-44 table; then how the
        # sigma are made (the field budget's terms and what they rest on); the paper's analysis is an appendix
        first=(
            ".verdict-block > :not(.operating-detail)",
            ".survey > .table-scroll:has(.survey-orders)",
            ".operating-detail",
        ),
        unwrap=(".verdict-block", ".survey"),
        # the S-44 table's caption names it; the camera's line (sensor, sources) is the report's camera data
        appendix=(
            ".survey > h2",
            ".survey > .lede",
            ".survey > .key-numbers",
            ".table-scroll:has(.survey-sensors)",
            ".survey .plots",
            ".camera-source",
        ),
    ),
    context=_horizon_context,
    sections=(Section("catalog_fit", catalog_fit),),
    plots_optional=True,
    key_sections=("verdict", "survey.selected", "operating_point", "camera", "sea_state", "summary"),
    parts=(
        Part(
            "/resolution",
            horizon_s.HorizonResolutionRequest,
            horizon_s.HorizonResolutionResult,
            horizon.resolution,
            "FOV_H and r_beta, eqs. (7)-(8)",
        ),
        Part(
            "/threshold-height",
            horizon_s.ThresholdRequest,
            horizon_s.ThresholdResult,
            horizon.threshold,
            "Height where c_beta = r_beta",
        ),
        Part("/sagitta", horizon_s.SagittaRequest, horizon_s.SagittaResult, horizon.sagitta, "Horizon sagitta, eqs. (10)-(14)"),
        Part(
            "/mean-error",
            horizon_s.HorizonMeanErrorRequest,
            horizon_s.HorizonMeanErrorResult,
            horizon.mean_error,
            "m_beta and its components, eq. (3)",
        ),
        Part(
            "/monte-carlo",
            horizon_s.MonteCarloRequest,
            horizon_s.MonteCarloResult,
            horizon.monte_carlo,
            "m_beta by Monte Carlo beside eq. (3)",
        ),
        Part(
            "/operating-point",
            horizon_s.OperatingPointRequest,
            OperatingPointResult,
            horizon.operating_point_analysis,
            "Roll and pitch sigma at one height over a sea state, with their components and what limits them",
        ),
        Part(
            "/requirement",
            horizon_s.RequirementRequest,
            RequirementResult,
            horizon.requirement,
            "The heights, focal lengths and rotation at which roll and pitch sigma fit a survey order's budget share",
        ),
    ),
)

LAB = Analysis(
    name="lab",
    title="Horizon image lab",
    nav_label="Horizon lab",
    request=lab_s.LabRequest,
    result=lab_s.LabResult,
    run=lab.analysis,
    summary=f"Render the horizon the camera would see, detect it and measure m_beta: a run of at most {lab.SYNC_MAX_IMAGES} "
    "small images answered at once, or the result of a plan already run (longer runs: POST /api/v1/lab/jobs)",
    papers=(NAUS_2019,),
    validation_papers=("naus2019",),
    context=lab.page_context,
    key_sections=(
        "best_method",
        "operating_point_sigma_deg",
        "analytic_m_beta_deg",
        "height_m",
        "wave_height_m",
        "n_done",
        "camera",
    ),
)

BEARING = Analysis(
    name="bearing",
    title="Horizontal angle between two marks",
    nav_label="Horizontal angle",
    request=bearing_s.BearingAnalysisRequest,
    result=bearing_s.BearingAnalysisResult,
    run=bearing.analysis,
    summary="The whole horizontal-angle plan, as the page shows it",
    papers=(NAUS_WAZ, IHO_S44),
    validation_papers=("naus_waz",),
    # the camera's line is the report's camera data
    report=ReportParts(
        first=(".key-numbers", ".fix-summary", ".advice"),
        appendix=(".plots", ".discrepancies", ".camera-source"),
    ),
    context=_cameras,
    plots_optional=True,
    key_sections=("summary", "position_fix", "camera"),
    parts=(
        Part(
            "/resolution",
            bearing_s.BearingResolutionRequest,
            bearing_s.BearingResolutionResult,
            bearing.resolution,
            "Resolution R = r Z / f, eq. (1)",
        ),
        Part(
            "/mean-error",
            bearing_s.BearingMeanErrorRequest,
            bearing_s.BearingMeanErrorResult,
            bearing.mean_error,
            "alpha and m_alpha of two marks from one pose, eqs. (2)-(6)",
        ),
        Part(
            "/heading-sweep",
            bearing_s.HeadingSweepRequest,
            bearing_s.HeadingSweepResult,
            bearing.heading_sweep,
            "m_alpha over the heading, with the visible band (Fig. 6)",
        ),
        Part(
            "/accuracy-map",
            bearing_s.AccuracyMapRequest,
            bearing_s.AccuracyMapResult,
            bearing.accuracy_map,
            "m_alpha over a grid of camera positions (Fig. 7)",
            encode=bearing.map_json,
            cached=False,
        ),
        Part(
            "/position-fix",
            bearing_s.PositionFixRequest,
            bearing_s.PositionFixResult,
            bearing.position_fix,
            "Three-point fix from two angles: error ellipse and DRMS",
        ),
    ),
)

CELESTIAL = Analysis(
    name="celestial",
    title="Star altitude with a camera",
    nav_label="Star altitude",
    request=celestial_s.CelestialAnalysisRequest,
    result=celestial_s.CelestialAnalysisResult,
    run=celestial.analysis,
    summary="The whole star-altitude plan, as the page shows it",
    papers=(BOBKIEWICZ, BENNETT_1982, NAUS_2019),
    validation_papers=("bobkiewicz",),
    report=ReportParts(first=(".key-numbers", "p.verdict", ".advice"), appendix=(".plots", ".discrepancies", ".calculator")),
    context=_cameras,
    plots_optional=True,
    key_sections=("verdict", "budget", "reduction", "camera"),
    parts=(
        Part(
            "/angular-distance",
            celestial_s.AngularDistanceRequest,
            celestial_s.AngularDistanceResult,
            lambda catalog, req: celestial.angular_distance(req),
            "Angular distance of two image points, eqs. (1)-(2)",
        ),
        Part(
            "/error-budget",
            celestial_s.BudgetRequest,
            celestial_s.BudgetResult,
            celestial.error_budget,
            "Error budget of a camera altitude, section 2",
        ),
    ),
)

COMPARE = Analysis(
    name="compare",
    title="Compare cameras",
    nav_label="Compare cameras",
    request=compare_s.CompareRequest,
    result=compare_s.CompareResult,
    run=compare.compare,
    summary="Cameras side by side: Naus 2019 Tables 2-3, m_beta, curves",
    papers=(NAUS_2019,),
    validation_papers=("naus2019",),
    api_path="",
    parse=compare_plan.parse_compare,
    form_of=compare_plan.compare_form,
    report=ReportParts(
        first=(".table-scroll", ".camera-source"),
        extras=_compare_ranking,
        extras_title="Best in this comparison",
        cameras=_compare_cameras,
        inputs=_compare_inputs,
        inputs_covered=("cameras",),
    ),
    context=_compare_context,
    csv=compare.to_csv,
    csv_filename="camera-comparison.csv",
    parts=(
        Part(
            ".csv",
            compare_s.CompareRequest,
            None,
            compare.compare,
            "The comparison table as CSV",
            encode=compare.to_csv,
            media_type="text/csv; charset=utf-8",
            filename="camera-comparison.csv",
        ),
    ),
)

SURVEY = Analysis(
    name="survey",
    title="Survey impact",
    request=SurveyImpactRequest,
    result=survey_s.SurveyImpactResponse,
    run=survey_impact.impact,
    summary="Attitude-induced TVU and THU of a sounding against the IHO S-44 orders",
    papers=(HARE_1995, IHO_S44),
    api_path="/impact",
    key_sections=("selected", "attitude"),
)

ANALYSES: tuple[Analysis, ...] = (HORIZON, LAB, BEARING, CELESTIAL, COMPARE, SURVEY)
BY_NAME: dict[str, Analysis] = {a.name: a for a in ANALYSES}
PAGES: tuple[Analysis, ...] = tuple(a for a in ANALYSES if a.has_page)
