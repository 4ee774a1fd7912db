"""A worker compiles its templates before it serves: the first pages after a start compile none."""

import pytest
from fastapi.testclient import TestClient

from app.main import app, warm_up
from app.templating import templates

PAGES = ["/horizon", "/bearing", "/celestial", "/compare", "/lab", "/validation", "/cameras", "/horizon/results"]


@pytest.fixture
def compiled(monkeypatch):
    """The names of the templates Jinja compiles from now on, with its cache emptied."""
    names: list[str] = []
    compile_source = templates.env.compile

    def recording(source, name=None, filename=None, raw=False, defer_init=False):
        names.append(name)
        return compile_source(source, name, filename, raw, defer_init)

    monkeypatch.setattr(templates.env, "compile", recording)
    templates.env.cache.clear()
    return names


def _get_pages() -> None:
    client = TestClient(app)  # no lifespan: no warm-up of its own
    for path in PAGES:
        assert client.get(path).status_code == 200, path


def test_pages_compile_templates_at_first_use_without_warm_up(compiled):
    _get_pages()
    assert {"horizon/page.html", "base.html"} <= set(compiled)


def test_after_warm_up_no_page_compiles_a_template(compiled):
    warm_up(app)
    assert len(compiled) == len(templates.env.list_templates(extensions=["html"]))
    compiled.clear()
    _get_pages()
    assert compiled == []


def test_a_second_warm_up_compiles_nothing(compiled):
    warm_up(app)
    compiled.clear()
    warm_up(app)
    assert compiled == []
