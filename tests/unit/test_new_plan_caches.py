"""The caches that make a new plan fast never change its answer.

The horizon, bearing, celestial and survey services keep the parts of a result that depend on fewer inputs
than the whole plan (the camera's slope curves, the heading sweep, the calibration's Monte Carlo, the
reference INSs' rows). Each plan below changes one input of the one before it; its result, computed
after its predecessors (the caches warm), must be the result computed with every cache empty. A key
that missed an input the cached part reads would hand the later plan its predecessor's numbers.
"""

import numpy as np
import pytest

from app import views
from app.analyses import BY_NAME
from app.figures.export import plots_of
from app.figures.plotly import figure, heatmap
from app.schemas import bearing as bs
from app.schemas import celestial as cs
from app.schemas import compare as ks
from app.schemas import horizon as hs
from app.schemas.plots import HeatmapData, without_plots
from app.schemas.survey_impact import SurveyImpactRequest
from app.services import bearing, celestial, compare, horizon, survey
from app.services.horizon import rotation
from app.services.survey import impact

CACHES = (
    horizon._SLOPES,
    horizon._SLOPE_CURVES,
    horizon._AT_BETA,
    horizon._ROTATION_CURVES,
    horizon._REQUIREMENTS,
    rotation._ADVICE,
    survey._REFERENCE_ROWS,
    celestial._CALIBRATIONS,
    celestial._MAPS,
    bearing._SWEEPS,
    bearing._FOCAL_SWEEPS,
)


def _empty_caches():
    for cache in CACHES:
        cache.clear()


def _one_change_at_a_time(changes: list[dict]) -> list[dict]:
    plans, plan = [], {}
    for change in changes:
        plan = {**plan, **change}
        plans.append(plan)
    return plans


HORIZON = _one_change_at_a_time(
    [
        {},
        {"height_m": 60.0},
        {"sea_state": 6},
        {"height_m": 70.0},
        {"beta_deg": 7.5},
        {"rotation_deg": 20.0},
        {"m_f_mm": 0.0},
        {"m_w_mm": 0.002},
        {"m_alpha_rad": 0.0004},
        {"alpha_convention": "paper"},
        {"alpha_correlation": 0.3},
        {"beta_max_deg": 25.0},
        {"beta_points": 41},
        {"focal_length_mm": 8.0},
        {"camera": "dji-fc350"},
        {"budget": "field", "rig": "dual"},
        {"depth_m": 40.0, "survey_order": "special"},
        {"thu_method": "circular_2.45"},
    ]
)
BEARING = _one_change_at_a_time(
    [{}, {"heading_deg": 4.0}, {"observer_x_m": 30.0}, {"z1_x_m": -250.0}, {"m_x_mm": 0.003}, {"camera": "dji-fc350"}]
)
CELESTIAL = _one_change_at_a_time(
    [
        {},
        {"altitude_deg": 25.0},
        {"calibration_distance_deg": 30.0},
        {"location_error_px": 0.3},
        {"calibration_distance_error_arcmin": 0.5},
        {"direction_deg": 20.0},
        {"map_points": 21},
        {"camera": "dji-fc220"},
    ]
)
COMPARE = _one_change_at_a_time([{}, {"beta_deg": 7.0}, {"height_m": 80.0}, {"beta_max_deg": 25.0}, {"alpha_correlation": 0.2}])
SURVEY = _one_change_at_a_time(
    [{"roll_sigma_deg": 0.02}, {"roll_sigma_deg": 0.05}, {"depth_m": 35.0}, {"pitch_deg": 4.0}, {"order": "special"}]
)


@pytest.mark.parametrize(
    ("run", "request_of", "plans"),
    [
        (horizon.analysis, hs.HorizonAnalysisRequest, HORIZON),
        (bearing.analysis, bs.BearingAnalysisRequest, BEARING),
        (celestial.analysis, cs.CelestialAnalysisRequest, CELESTIAL),
        (compare.compare, ks.CompareRequest, COMPARE),
        (impact.impact, SurveyImpactRequest, SURVEY),
    ],
    ids=["horizon", "bearing", "celestial", "compare", "survey"],
)
def test_a_plan_after_others_gets_the_result_it_gets_alone(catalog, run, request_of, plans):
    _empty_caches()
    warm = [run(catalog, request_of(**p)).model_dump_json() for p in plans]
    for plan, got in zip(plans, warm):
        _empty_caches()
        assert got == run(catalog, request_of(**plan)).model_dump_json(), plan


def test_what_the_caches_hold_is_read_only(catalog):
    _empty_caches()
    horizon.analysis(catalog, hs.HorizonAnalysisRequest())
    bearing.analysis(catalog, bs.BearingAnalysisRequest())
    slopes = next(iter(horizon._SLOPES._items.values()))
    curves = next(iter(horizon._SLOPE_CURVES._items.values()))
    at_beta = next(iter(horizon._AT_BETA._items.values()))
    rotations = next(iter(horizon._ROTATION_CURVES._items.values()))
    focal = next(iter(bearing._FOCAL_SWEEPS._items.values()))
    for array in (curves.curve.total, curves.family[0], slopes.focal_sweep, at_beta.sweep_m_beta, rotations, *focal):
        with pytest.raises(ValueError):
            array[...] = np.nan


@pytest.mark.parametrize(
    ("analysis", "plans"),
    [(BY_NAME[name], plans) for name, plans in (("horizon", HORIZON), ("bearing", BEARING), ("celestial", CELESTIAL))],
    ids=lambda v: getattr(v, "name", ""),
)
def test_a_result_without_plots_is_the_whole_result_less_its_plots(catalog, analysis, plans):
    """What the JSON API computes without include=plots (no plot, no curve only a plot draws) is, number for number,
    the whole result with its plot lists emptied, whichever of the two a plan meets first."""
    for plan in plans:
        bare_first = analysis.run(catalog, analysis.request(**plan), plots=False)
        whole = analysis.run(catalog, analysis.request(**plan))
        assert analysis.plots_optional and whole.plots and not bare_first.plots
        assert bare_first.model_dump_json() == without_plots(whole).model_dump_json(), plan
        _empty_caches()
        whole_first = analysis.run(catalog, analysis.request(**plan))
        assert analysis.run(catalog, analysis.request(**plan), plots=False).model_dump_json() == bare_first.model_dump_json()
        assert whole_first.model_dump_json() == whole.model_dump_json(), plan


def test_the_registry_answers_without_plots_from_either_cache(catalog):
    horizon_analysis = BY_NAME["horizon"]
    plan = hs.HorizonAnalysisRequest(beta_deg=6.25)
    bare = horizon_analysis.compute(catalog, plan, plots=False)
    assert not bare.plots and horizon_analysis.compute(catalog, plan, plots=False) is bare
    whole = horizon_analysis.compute(catalog, plan)
    assert whole.plots
    assert horizon_analysis.compute(catalog, plan, plots=False).model_dump_json() == bare.model_dump_json()


def test_a_new_plan_rebuilds_only_the_figures_whose_plot_changed(catalog):
    first = horizon.analysis(catalog, hs.HorizonAnalysisRequest(beta_deg=3.0))
    second = horizon.analysis(catalog, hs.HorizonAnalysisRequest(beta_deg=4.0))
    a, b = views.figures_of(first), views.figures_of(second)
    plots_a, plots_b = plots_of(first), plots_of(second)
    same = {pid for pid in plots_a if plots_a[pid] == plots_b[pid]}
    assert same and same != set(plots_a)  # a new slope moves some plots, not all
    assert {pid for pid in a if a[pid] is b[pid]} == same
    for pid, plot in plots_b.items():
        assert b[pid] == (heatmap(plot) if isinstance(plot, HeatmapData) else figure(plot)), pid
