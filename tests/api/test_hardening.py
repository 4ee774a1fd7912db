"""Hardening (issue 13): no request starves the others, no 500 without headers, no injected link."""

import re

import pytest
from fastapi.testclient import TestClient

from app.deps import get_catalog
from app.main import app


def _run(coroutine):
    """asyncio.run in a thread of its own: Playwright's sync API (the browser tests of this session)
    keeps an event loop running in the main thread."""
    import asyncio
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=1) as pool:
        return pool.submit(asyncio.run, coroutine).result()


SECURITY_HEADERS = ("content-security-policy", "x-content-type-options", "x-frame-options", "referrer-policy")


def _broken_catalog():
    raise RuntimeError("secret internal detail")


@pytest.mark.parametrize(
    "method,path,accept", [("POST", "/api/v1/horizon/analysis", "application/json"), ("GET", "/horizon", "text/html")]
)
def test_a_500_carries_the_security_headers(method, path, accept):
    app.dependency_overrides[get_catalog] = _broken_catalog
    try:
        with TestClient(app, raise_server_exceptions=False) as c:
            r = c.request(method, path, json={} if method == "POST" else None, headers={"accept": accept})
    finally:
        app.dependency_overrides.clear()
    assert r.status_code == 500
    assert "secret" not in r.text
    for name in SECURITY_HEADERS:
        assert name in r.headers, name
    assert "frame-ancestors 'none'" in r.headers["content-security-policy"]


# --- numbers: subnormal magnitudes ---------------------------------------------------------------


@pytest.mark.parametrize("heading", [1e-310, -5e-324, 2.2e-308])
def test_a_subnormal_heading_is_a_422_naming_it(client, heading):
    r = client.post("/api/v1/bearing/analysis", json={"heading_deg": heading})
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"] == ["body", "heading_deg"]


@pytest.mark.parametrize("heading", ["TINY", 1e-200, 1e-300])
def test_the_smallest_headings_accepted_give_numbers_in_the_plan_view(client, heading):
    from app.schemas.common import TINY

    # the plots round to 7 significant digits of their largest value: the decimals are capped, so a
    # value near 1e-300 never overflows the rounding into NaN (sent as null)
    r = client.post("/api/v1/bearing/analysis?include=plots", json={"heading_deg": TINY if heading == "TINY" else heading})
    assert r.status_code == 200
    plan = next(p for p in r.json()["plots"] if p["id"] == "plan_view")
    axis = next(s for s in plan["series"] if s["name"] == "optical axis")
    assert all(isinstance(v, float) for v in axis["x"] + axis["values"])


def test_a_subnormal_inside_a_custom_camera_is_refused(client):
    camera = {
        "sensor_width_mm": 6.16,
        "sensor_height_mm": 4.62,
        "image_width_px": 4000,
        "image_height_px": 3000,
        "focal_length_mm": 5,
        "m_f_mm": 1e-320,
    }
    r = client.post("/api/v1/horizon/analysis", json={"camera": camera})
    assert r.status_code == 422
    # the camera is a catalog id or a custom camera: pydantic reports both branches of the union
    assert ["body", "camera", "CustomCamera", "m_f_mm"] in [d["loc"] for d in r.json()["detail"]]


# --- request-body limit ---------------------------------------------------------------------------


def _largest_compare_body() -> bytes:
    """The longest legitimate compare request: 8 custom cameras, names of 80 characters that JSON
    writes as \\u escapes, every number with 17 significant digits, every list at its longest."""
    import json

    from app.schemas.compare import MAX_CAMERAS, MAX_LIST

    camera = {
        "name": "\U0001f600" * 80,
        "sensor_width_mm": 6.1600000000000001,
        "sensor_height_mm": 4.6200000000000001,
        "image_width_px": 4000,
        "image_height_px": 3000,
        "focal_length_mm": 5.0000000000000001,
        "aperture_mm": 2.5000000000000001,
        "m_f_mm": 0.0012345678901234567,
    }
    plan = {
        "cameras": [
            {"camera": dict(camera, name=f"{i}" + "\U0001f600" * 79), "focal_length_mm": 5.0000000000000001}
            for i in range(MAX_CAMERAS)
        ],
        "wave_heights_m": [0.50000000000000001 + i for i in range(MAX_LIST)],
        "betas_deg": [1.0000000000000001 + i for i in range(MAX_LIST)],
    }
    return json.dumps(plan, indent=2).encode()


def test_the_largest_legitimate_request_fits_under_the_body_limit(client):
    from app.settings import get_settings

    body = _largest_compare_body()
    assert len(body) < get_settings().max_body_bytes
    r = client.post("/api/v1/compare", content=body, headers={"content-type": "application/json"})
    assert r.status_code == 200, r.text


def test_a_body_past_the_limit_is_a_413_with_the_headers(client):
    from app.settings import get_settings

    filler = b" " * (get_settings().max_body_bytes + 1)
    r = client.post("/api/v1/compare", content=b"{}" + filler, headers={"content-type": "application/json"})
    assert r.status_code == 413
    assert "content-security-policy" in r.headers


def test_the_body_limit_stops_reading_at_the_limit():
    """The middleware on a route that reads everything: it is refused after one chunk past the limit."""
    from starlette.requests import Request

    from app.middleware.limits import BodyLimitMiddleware

    async def reads_everything(scope, receive, send):
        await Request(scope, receive).body()
        await send({"type": "http.response.start", "status": 200, "headers": []})
        await send({"type": "http.response.body", "body": b""})

    chunk, pulled, sent = b"x" * 16_384, [], []

    async def endless_body():
        pulled.append(len(chunk))
        return {"type": "http.request", "body": chunk, "more_body": True}

    async def send(message):
        sent.append(message)

    scope = {"type": "http", "method": "POST", "path": "/api/v1/compare", "headers": [], "query_string": b""}
    _run(BodyLimitMiddleware(reads_everything, limit=65_536)(scope, endless_body, send))
    assert sent[0]["status"] == 413
    assert sum(pulled) <= 65_536 + len(chunk)


# --- load shedding --------------------------------------------------------------------------------


def test_past_the_concurrency_limit_a_503_comes_at_once_and_healthz_still_answers():
    import asyncio

    from app.middleware.limits import LoadShedMiddleware

    async def call(app, path):
        sent = []

        async def receive():
            return {"type": "http.request", "body": b"", "more_body": False}

        async def send(message):
            sent.append(message)

        await app({"type": "http", "method": "GET", "path": path, "headers": []}, receive, send)
        return sent[0]

    async def scenario():
        release = asyncio.Event()

        async def analysis_waits(scope, receive, send):
            if scope["path"].startswith("/api/"):
                await release.wait()
            await send({"type": "http.response.start", "status": 200, "headers": []})
            await send({"type": "http.response.body", "body": b"ok"})

        shed = LoadShedMiddleware(analysis_waits, limit=2)
        held = [asyncio.create_task(call(shed, "/api/v1/horizon/analysis")) for _ in range(2)]
        await asyncio.sleep(0)  # both hold their slot now
        answers = [
            await call(shed, path) for path in ("/api/v1/horizon/analysis", "/healthz", "/static/app.css", "/assets/htmx.min.js")
        ]
        release.set()
        return answers, [await t for t in held]

    (refused, probe, static, asset), held = _run(scenario())
    assert refused["status"] == 503 and (b"retry-after", b"1") in refused["headers"]
    assert probe["status"] == static["status"] == asset["status"] == 200
    assert [m["status"] for m in held] == [200, 200]


def test_reports_past_the_renderers_capacity_are_shed_at_once_other_requests_still_served():
    import asyncio

    from app.middleware.limits import LoadShedMiddleware

    async def scenario():
        release = asyncio.Event()
        sent: dict[str, list] = {}

        async def waits(scope, receive, send):
            if scope["path"].endswith("/report"):
                await release.wait()
            await send({"type": "http.response.start", "status": 200, "headers": []})

        async def call(shed, path):
            async def send(message):
                sent.setdefault(path, []).append(message)

            await shed({"type": "http", "method": "POST", "path": path, "headers": []}, None, send)

        shed = LoadShedMiddleware(waits, limit=1, report_limit=1)
        held = asyncio.create_task(call(shed, "/api/v1/horizon/report"))
        await asyncio.sleep(0)
        await call(shed, "/api/v1/bearing/report")
        await call(shed, "/api/v1/bearing/analysis")  # reports do not count against the analyses
        release.set()
        await held
        return {path: messages[0]["status"] for path, messages in sent.items()}

    assert _run(scenario()) == {"/api/v1/horizon/report": 200, "/api/v1/bearing/report": 503, "/api/v1/bearing/analysis": 200}


def test_a_request_cancelled_at_shutdown_is_a_503_with_the_headers():
    import asyncio

    from app.middleware.errors import CatchAllMiddleware
    from app.middleware.security import SecurityHeadersMiddleware

    async def scenario():
        sent = []

        async def never_answers(scope, receive, send):
            await asyncio.Event().wait()

        async def send(message):
            sent.append(message)

        stack = SecurityHeadersMiddleware(CatchAllMiddleware(never_answers))
        task = asyncio.create_task(stack({"type": "http", "method": "GET", "path": "/horizon", "headers": []}, None, send))
        await asyncio.sleep(0)
        task.cancel()  # what uvicorn does when --timeout-graceful-shutdown runs out
        with pytest.raises(asyncio.CancelledError):
            await task
        return sent[0]

    start = _run(scenario())
    headers = dict(start["headers"])
    assert start["status"] == 503 and headers[b"retry-after"] == b"5" and b"content-security-policy" in headers


def test_the_app_sheds_load_past_its_setting():
    from app.middleware.limits import LoadShedMiddleware
    from app.settings import get_settings

    layer, found = app.build_middleware_stack(), None
    while layer is not None and found is None:
        found = layer if isinstance(layer, LoadShedMiddleware) else None
        layer = getattr(layer, "app", None)
    settings = get_settings()
    assert found is not None and found.limit == settings.max_concurrent_requests
    assert found.report_limit == settings.pdf_pages + settings.pdf_queue


def test_the_worker_thread_pool_is_sized_at_start_up():
    import anyio.to_thread

    from app.settings import get_settings

    with TestClient(app) as c:
        tokens = c.portal.call(lambda: anyio.to_thread.current_default_thread_limiter().total_tokens)
    assert tokens == get_settings().worker_threads


# --- trusted hosts --------------------------------------------------------------------------------


@pytest.mark.parametrize("host", ["evil.example", "127.0.0.1.evil.example", "localhost.evil.example:8000"])
def test_an_untrusted_host_is_refused_before_any_link_is_built_from_it(client, host):
    for method, path in (("GET", "/horizon"), ("GET", "/horizon/report.pdf"), ("POST", "/api/v1/horizon/report")):
        r = client.request(method, path, headers={"host": host}, json={} if method == "POST" else None)
        assert r.status_code == 400, (path, r.status_code)
        assert "evil" not in r.text and "content-security-policy" in r.headers


def test_trusted_hosts_and_healthz_answer(client):
    assert client.get("/horizon", headers={"host": "localhost:8000"}).status_code == 200
    assert client.get("/horizon", headers={"host": "127.0.0.1"}).status_code == 200
    assert client.get("/healthz", headers={"host": "10.0.0.7:8000"}).status_code == 200  # probes call by IP


def test_trusted_hosts_setting_reads_a_comma_separated_list(monkeypatch):
    from app.settings import Settings

    monkeypatch.setenv("OPTONAV_TRUSTED_HOSTS", "planner.example.org, *.survey.example")
    assert Settings().trusted_hosts == ["planner.example.org", "*.survey.example"]
    monkeypatch.delenv("OPTONAV_TRUSTED_HOSTS")
    assert Settings().trusted_hosts == ["127.0.0.1", "localhost", "testserver"]


# --- user text in figures -------------------------------------------------------------------------

PHISH = '<a href="https://evil.example/phish">Click</a>'
PHISH_CAMERA = {
    "name": PHISH,
    "sensor_width_mm": 6.16,
    "sensor_height_mm": 4.62,
    "image_width_px": 4000,
    "image_height_px": 3000,
    "focal_length_mm": 5.0,
}


def _compare_url_with_phish() -> str:
    from urllib.parse import urlencode

    from app.plans.compare import custom_token
    from app.schemas.common import CustomCamera

    return "/compare?" + urlencode([("cam", custom_token(CustomCamera(**PHISH_CAMERA))), ("cam", "dji-fc220")])


def _strings(value):
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for v in value.values():
            yield from _strings(v)
    elif isinstance(value, list):
        for v in value:
            yield from _strings(v)


def test_a_camera_name_reaches_the_compare_figures_as_text(client):
    import json

    html = client.get(_compare_url_with_phish()).text
    blob = re.search(r'<script type="application/json" id="figures">(.*?)</script>', html, re.S).group(1)
    figures = json.loads(blob)
    texts = list(_strings(figures))
    assert not any(re.search(r"<(?!br>)", t) for t in texts)
    # the legend wraps long names with <br>: the name is there, escaped, around the break
    named = [t for t in texts if "evil.example/phish" in t]
    assert named and all(t.startswith("&lt;a") and "&gt;Click&lt;/a&gt;" in t for t in named)


def test_every_text_of_a_figure_is_escaped_once():
    from app.figures.plotly import figure, heatmap
    from app.schemas.plots import HeatmapData, PlotData, Series

    plot = PlotData(
        id="p",
        title=f"t {PHISH}",
        x_title="x & y [m]",
        y_title="<b>y</b>",
        x=[PHISH, "b"],
        series=[
            Series(name=PHISH, values=[1.0, 2.0], kind="bar"),
            Series(name="<i>2</i>", values=[2.0, 3.0], x=["<u>c</u>", "d"]),
        ],
    )
    texts = list(_strings(figure(plot)))
    assert not any(re.search(r"<(?!br>|extra>|/extra>)", t) for t in texts), texts
    assert any("&lt;a href=" in t for t in texts) and any("x &amp; y" in t for t in texts)
    assert not any("&amp;lt;" in t for t in texts)  # escaped once, not twice
    hm = heatmap(
        HeatmapData(
            id="h", title=PHISH, x_title="x", y_title="y", z_title="<z>", x=[0.0, 1.0], y=[0.0, 1.0], z=[[1.0, 2.0], [3.0, 4.0]]
        )
    )
    assert not any(re.search(r"<(?!br>|extra>|/extra>)", t) for t in _strings(hm))


def test_the_compare_legend_shows_the_name_as_text_and_no_link(live_server, page):
    page.goto(live_server + _compare_url_with_phish())
    page.wait_for_selector(".js-plotly-plot .legend")
    assert page.locator(".js-plotly-plot a[href*='evil.example']").count() == 0
    legend_texts = page.locator(".js-plotly-plot .legend text").all_text_contents()
    assert any("evil.example" in t and "Click</a>" in t for t in legend_texts), legend_texts
    assert page.problems == []


# --- the PDF renderer: bounded queue, cancelled when the client goes, deadline, small before big ----


def _renderer(**kwargs):
    """A renderer whose printing is a stand-in: a report of "block" waits until cancelled, others print at once."""
    import asyncio
    from pathlib import Path

    from app.reports.renderer import PdfRenderer

    renderer = PdfRenderer(Path("/usr/bin/chromium"), Path("/dev/null"), **kwargs)
    renderer.cancelled = []

    async def print_stand_in(html, paper, title):
        if "block" in html:
            try:
                await asyncio.sleep(3600)
            except asyncio.CancelledError:
                renderer.cancelled.append(title)
                raise
        return f"%PDF {title}".encode()

    renderer._print_retrying = print_stand_in
    return renderer


async def _settle():
    import asyncio

    for _ in range(20):  # let the renderer's thread take what it was handed
        await asyncio.sleep(0.01)


def test_past_the_queue_a_report_is_refused_at_once_with_retry_after():
    import asyncio

    from app.reports.renderer import RendererBusy, RendererClosed

    async def scenario():
        renderer = _renderer(max_pages=1, max_queue=1)
        held = [asyncio.create_task(renderer.pdf("block", "a4", f"r{i}")) for i in range(2)]
        await _settle()
        with pytest.raises(RendererBusy):
            renderer.check_capacity()  # what a route asks before computing the report
        with pytest.raises(RendererBusy) as busy:
            await asyncio.wait_for(renderer.pdf("small", "a4", "third"), timeout=10)
        await renderer.close()
        results = await asyncio.gather(*held, return_exceptions=True)
        return busy.value, results, renderer

    busy, results, renderer = _run(scenario())
    assert busy.retry_after >= 1 and "try again" in str(busy)
    assert all(isinstance(r, RendererClosed) for r in results)  # closing cancels what is pending
    assert sorted(renderer.cancelled) == ["r0"]  # r1 was still waiting for the page


def test_a_report_whose_client_has_gone_is_cancelled():
    import asyncio

    from app.reports.renderer import ClientGone

    async def scenario():
        renderer = _renderer(max_pages=1, max_queue=4)

        async def gone():
            return True

        with pytest.raises(ClientGone):
            await asyncio.wait_for(renderer.pdf("block", "a4", "abandoned", is_disconnected=gone), timeout=10)
        await _settle()
        small = await asyncio.wait_for(renderer.pdf("small", "a4", "next"), timeout=10)  # the page is free again
        await renderer.close()
        return renderer, small

    renderer, small = _run(scenario())
    assert renderer.cancelled == ["abandoned"] and small == b"%PDF next"


def test_a_report_past_its_deadline_is_refused():
    import asyncio

    from app.reports.renderer import RenderTimeout

    async def scenario():
        renderer = _renderer(deadline_s=0.2)
        try:
            with pytest.raises(RenderTimeout):
                await asyncio.wait_for(renderer.pdf("block", "a4", "slow"), timeout=10)
        finally:
            await renderer.close()
        return renderer

    assert _run(scenario()).cancelled == ["slow"]


def test_a_small_report_finds_a_page_while_big_ones_print():
    import asyncio

    async def scenario():
        renderer = _renderer(max_pages=2, max_queue=8, big_html_chars=100)
        big = "block" + "x" * 200
        bigs = [asyncio.create_task(renderer.pdf(big, "a4", f"big{i}")) for i in range(3)]
        await _settle()
        small = await asyncio.wait_for(renderer.pdf("small", "a4", "small"), timeout=10)
        pending = [not t.done() for t in bigs]
        await renderer.close()
        await asyncio.gather(*bigs, return_exceptions=True)
        return small, pending

    small, pending = _run(scenario())
    assert small == b"%PDF small" and all(pending)


def test_a_chromium_that_does_not_start_is_a_plain_sentence_and_logged(caplog):
    from pathlib import Path

    from app.reports.renderer import PdfRenderer, RendererUnavailable

    async def scenario():
        renderer = PdfRenderer(Path("/bin/false"), Path("/dev/null"))
        try:
            with pytest.raises(RendererUnavailable) as info:
                await renderer.pdf("<p>x</p>", "a4", "t")
        finally:
            await renderer.close()
        return str(info.value)

    with caplog.at_level("ERROR", logger="app.reports.renderer"):
        message = _run(scenario())
    assert "/bin/false" not in message and "--no-sandbox" not in message and "log" in message
    assert "\n" not in message and len(message) < 120
    assert any("/bin/false" in r.getMessage() for r in caplog.records)


def test_after_a_deadline_the_real_browser_prints_the_next_report():
    from pathlib import Path

    from app.deps import plotly_js_path
    from app.reports.renderer import PdfRenderer, RenderTimeout

    async def scenario():
        renderer = PdfRenderer(Path("/usr/bin/chromium"), plotly_js_path(), max_pages=1, deadline_s=0.001)
        try:
            with pytest.raises(RenderTimeout):
                await renderer.pdf("<main><p>first</p></main>", "a4", "first")
            renderer.deadline_s = 60
            return await renderer.pdf("<main><p>second</p></main>", "a4", "second")
        finally:
            await renderer.close()

    assert _run(scenario()).startswith(b"%PDF")


# --- /docs under the app's CSP --------------------------------------------------------------------


def test_docs_page_loads_its_scripts_from_the_app_with_no_inline_script(client):
    r = client.get("/docs")
    assert r.status_code == 200 and "script-src 'self'" in r.headers["content-security-policy"]
    scripts = re.findall(r"<script([^>]*)>(.*?)</script>", r.text, re.S)
    assert scripts and all('src="/' in attrs and body.strip() == "" for attrs, body in scripts)
    assert "cdn" not in r.text.lower()
    for src in re.findall(r'(?:src|href)="(/[^"]+)"', r.text):
        asset = client.get(src)
        assert asset.status_code == 200, src
    assert client.get("/assets/swagger-ui/swagger-ui.css").headers["content-type"].startswith("text/css")
    assert client.get("/assets/swagger-ui/package.json").status_code == 404
    assert client.get("/assets/swagger-ui/..%2F..%2Fpackage.json").status_code == 404


def test_docs_renders_the_operations_in_chromium(live_server, page):
    page.goto(live_server + "/docs")
    page.wait_for_selector(".opblock-summary-path", timeout=20_000)
    paths = page.locator(".opblock-summary-path").all_text_contents()
    assert "/api/v1/horizon/analysis" in [p.replace("\u200b", "") for p in paths]
    assert len(paths) >= 10
    assert page.problems == []


def test_a_json_body_with_a_number_in_quotes_is_a_422_naming_the_field(client):
    # the OpenAPI schema says number; pydantic's lax mode would read "4" as 4
    body = {"camera": "dji-fc220", "height_m": 50, "focal_length_mm": "5"}
    r = client.post("/api/v1/horizon/operating-point", json=body)
    assert r.status_code == 422
    assert "focal_length_mm" in r.text and "not text" in r.text
    nested = {
        "camera": {
            "sensor_width_mm": "6.17",
            "sensor_height_mm": 4.55,
            "image_width_px": 4000,
            "image_height_px": 3000,
            "focal_length_mm": 4.5,
        },
        "beta_deg": 5,
    }
    r = client.post("/api/v1/horizon/analysis", json=nested)
    assert r.status_code == 422 and "sensor_width_mm" in r.text
    assert client.post("/api/v1/horizon/operating-point", json={**body, "focal_length_mm": 5}).status_code == 200


def test_a_query_string_sends_its_numbers_as_text_and_is_read(client):
    # a page's form and its JSON twin read the same plan from text
    r = client.get("/horizon.json?camera=dji-fc220&beta_deg=5&height_m=50")
    posted = client.post("/api/v1/horizon/analysis", json={"camera": "dji-fc220", "beta_deg": 5, "height_m": 50})
    assert r.status_code == 200 and r.json() == posted.json()
