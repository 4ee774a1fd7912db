"""PDF reports, opened with pypdf: the numbers the analysis returns, every plot as vectors, page
numbers and paper size, the inputs under the form's labels; 422 for bad plans and bad title-block
fields, 503 without Chromium; the plan link from the public base URL or a trusted host only; a killed
browser is replaced and concurrent reports all succeed, none mixing with another. The layout of the
pages is tests/api/test_report_layout.py's.

Each report takes about a second, so the module renders few: one A4 report read by most tests, one
Letter report, one after killing the browser and eight concurrent ones.
"""

import contextlib
import io
import os
import re
import signal
import time
import unicodedata
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from pypdf import PdfReader
from starlette.requests import Request

from app.reports.report import NO_BASE_URL, absolute_links, host_is_trusted, plan_link
from app.settings import Settings, get_settings

PLAN = {"camera": "sony-ilce-7rm2", "beta_deg": 7.0, "sea_state": 3}
MARKER = "--optonav-pdf-renderer"


def _pdf(response) -> PdfReader:
    assert response.status_code == 200, response.text[:500]
    assert response.headers["content-type"] == "application/pdf"
    assert response.content.startswith(b"%PDF-")
    return PdfReader(io.BytesIO(response.content))


def _text(reader: PdfReader) -> str:
    # NFKC undoes the typographic ligatures of the PDF fonts ("ﬀ" -> "ff")
    return unicodedata.normalize("NFKC", "\n".join(page.extract_text() for page in reader.pages))


@pytest.fixture(scope="module")
def analysis(client):
    r = client.post("/api/v1/horizon/analysis?include=plots", json=PLAN)
    assert r.status_code == 200
    return r.json()


@pytest.fixture(scope="module")
def report(client):
    """The full report: the default pages and both appendices (the paper's analysis, the validation table)."""
    return _pdf(client.post("/api/v1/horizon/report", json=PLAN, params={"appendix": "analysis,validation"}))


def test_report_shows_the_key_numbers_of_the_json_analysis(report, analysis):
    text = _text(report)
    sm = analysis["summary"]
    for shown in (
        f"{sm['fov_h_deg']:.2f}°",
        f"{sm['r_beta_deg']:.4f}°",
        f"{sm['m_beta_deg']:.4f}°",
        f"{sm['threshold_height_m']:.1f} m",
    ):
        assert shown in text, shown
    assert "54.30°" in text  # Sony ILCE-7RM2 FOV_H, Naus 2019 Table 2


def test_report_names_camera_source_plan_version_and_paper(report, analysis):
    text = " ".join(_text(report).split())
    assert analysis["camera"]["name"] in text
    assert analysis["camera"]["sources"][0][:40] in text
    assert "/horizon?" in text and "camera=sony-ilce-7rm2" in text and "beta_deg=7" in text
    assert "OptoNav Planner 0." in text  # software version
    assert "UTC" in text
    assert "Sensors 19(21):4644" in text and "Papers cited" in text


def test_report_has_inputs_recommendations_and_discrepancies(report, analysis):
    text = " ".join(_text(report).split())
    # the inputs under the form's labels, with the values given: β = 7° and sea state 3
    assert "Inputs" in text and "Expected roll β 7°" in text and "Height of the L(f) curve 100 m" in text
    assert "Sea state (Douglas) 3 – Slight" in text
    assert "beta_deg" not in text.split("Inputs")[-1] and "reference_height_m" not in text
    for item in analysis["recommendations"][:3] + analysis["discrepancies"][:3]:
        assert item["topic"] in text


def test_every_plot_is_in_the_report_as_vectors(report, analysis):
    text = _text(report)
    for plot in analysis["plots"]:
        words = plot["title"].split()[:4]
        assert " ".join(words) in " ".join(text.split()), plot["title"]
    plot_pages = [p for p in report.pages if "Camera height h [m]" in p.extract_text()]
    assert plot_pages
    for page in plot_pages:
        content = page.get_contents().get_data()
        assert content.count(b" l\n") + content.count(b" l ") > 100  # line-to operators of the curves
        xobjects = page.get("/Resources", {}).get("/XObject", {})
        assert not any(x.get_object().get("/Subtype") == "/Image" for x in xobjects.values())  # no raster plots


def test_no_number_of_the_full_report_is_in_exponent_notation(report):
    """The appendices too: the paper's tables of small input errors, the validation table's values."""
    text = _text(report)
    assert not re.findall(r"(?<![\w.])\d+(?:\.\d+)?[eE][+-]?\d+(?!\w)", text)  # a plan id is hex: not a number
    assert "none to 12" not in text


def test_report_pages_are_numbered_and_a4(report):
    n = len(report.pages)
    assert n >= 2
    first, last = report.pages[0].extract_text(), report.pages[-1].extract_text()
    assert f"Page 1 of {n}" in first and f"Page {n} of {n}" in last
    box = report.pages[0].mediabox
    assert abs(float(box.width) - 595.3) < 2 and abs(float(box.height) - 841.9) < 2  # 210 x 297 mm


def test_letter_paper_from_the_page_link(client):
    reader = _pdf(client.get("/horizon/report.pdf", params={**PLAN, "paper": "letter"}))
    box = reader.pages[0].mediabox
    assert abs(float(box.width) - 612) < 2 and abs(float(box.height) - 792) < 2  # 8.5 x 11 in


@pytest.mark.parametrize(
    "body", [{"beta_deg": 99}, {"camera": "no-such-camera"}, {"height_min_m": 50, "height_max_m": 10}, {"bogus": 1}]
)
def test_bad_plan_is_a_422_like_the_json_endpoint(client, body):
    r = client.post("/api/v1/horizon/report", json=body)
    twin = client.post("/api/v1/horizon/analysis?include=plots", json=body)
    assert r.status_code == twin.status_code == 422
    assert r.json() == twin.json()


def test_bad_paper_and_bad_page_link_are_422(client):
    assert client.post("/api/v1/horizon/report?paper=a5", json={}).status_code == 422
    r = client.get("/horizon/report.pdf?beta_deg=99")
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["query", "beta_deg"]


TITLE_FIELDS = {"project": 120, "client": 120, "surveyor": 80, "revision": 20}


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        *((f, "x" * (n + 1), f"at most {n} characters") for f, n in TITLE_FIELDS.items()),
        ("client", "Port of Gdynia\x00", "plain text only"),
        ("surveyor", "A. Kowalska\u202e", "plain text only"),
        # invisible format characters: zero-width, byte-order mark, and tag characters spelling a hidden "hi"
        *(
            ("project", f"Harbour{c}survey", "plain text only")
            for c in ("\u200b", "\u200c", "\u200d", "\u200e", "\u200f", "\u2060", "\ufeff")
        ),
        ("project", "Harbour survey\U000e0068\U000e0069\U000e007f", "plain text only"),
    ],
)
def test_a_bad_title_block_field_is_a_422_naming_it_on_both_routes(client, field, value, message):
    for r in (
        client.post("/api/v1/horizon/report", params={field: value}, json=PLAN),
        client.get("/horizon/report.pdf", params={**PLAN, field: value}),
    ):
        assert r.status_code == 422, r.text[:300]
        (detail,) = r.json()["detail"]
        assert detail["loc"] == ["query", field] and message in detail["msg"]


def test_the_title_block_fields_are_documented_query_parameters_with_their_bounds(client):
    operation = client.get("/openapi.json").json()["paths"]["/api/v1/horizon/report"]["post"]
    params = {p["name"]: p for p in operation["parameters"] if p["in"] == "query"}
    for field, n in TITLE_FIELDS.items():
        assert not params[field]["required"]
        assert {"maxLength": n, "type": "string"} in params[field]["schema"]["anyOf"]


def _request(host: str) -> Request:
    return Request(
        {
            "type": "http",
            "method": "GET",
            "scheme": "http",
            "path": "/horizon/report.pdf",
            "query_string": b"",
            "headers": [(b"host", host.encode())],
            "server": ("10.0.0.5", 8000),
        }
    )


@pytest.mark.parametrize(
    ("host", "trusted", "expected"),
    [
        ("planner.example.org", ["planner.example.org"], True),
        ("a.example.org", ["*.example.org"], True),
        ("example.org", ["*.example.org"], False),
        ("evil.example", ["*"], False),
        ("PLANNER.example.org.", ["planner.example.org"], True),
    ],
)
def test_a_host_is_trusted_only_by_name_or_pattern(host, trusted, expected):
    assert host_is_trusted(host, trusted) is expected


def test_the_plan_link_comes_from_the_public_base_url_then_only_a_trusted_host():
    path = "/horizon?beta_deg=7"
    public = Settings(public_base_url="https://planner.example.org/", trusted_hosts=["*"])
    assert plan_link(_request("evil.example"), public, path) == ("https://planner.example.org/horizon?beta_deg=7", "")
    assert plan_link(_request("planner.example.org:8443"), Settings(trusted_hosts=["planner.example.org"]), path) == (
        "http://planner.example.org:8443/horizon?beta_deg=7",
        "",
    )
    # any host gets in, so the Host header vouches for nothing: the path alone, with the reason
    assert plan_link(_request("evil.example"), Settings(trusted_hosts=["*"]), path) == (path, NO_BASE_URL)
    # the machine's own address means nothing to a client: the path and the plan's id, never 127.0.0.1
    assert plan_link(_request("127.0.0.1:8000"), Settings(), path) == (path, NO_BASE_URL)


def test_without_chromium_503_says_how_to_install_and_the_rest_works(client):
    client.app.dependency_overrides[get_settings] = lambda: Settings(chromium_path=Path("/nonexistent/chromium"))
    try:
        r = client.post("/api/v1/horizon/report", json={})
        assert r.status_code == 503
        assert "apt-get install -y chromium" in r.json()["detail"] and "OPTONAV_CHROMIUM_PATH" in r.json()["detail"]
        assert client.get("/horizon/report.pdf").status_code == 503
        assert client.post("/api/v1/horizon/analysis", json={}).status_code == 200
        assert client.get("/horizon").status_code == 200
    finally:
        client.app.dependency_overrides.pop(get_settings, None)


def _parent(pid: int) -> int:
    with open(f"/proc/{pid}/stat") as f:
        return int(f.read().rsplit(")", 1)[1].split()[1])


def _descends_from_us(pid: int) -> bool:
    me = os.getpid()
    try:
        while pid > 1:
            pid = _parent(pid)
            if pid == me:
                return True
    except OSError:
        return False
    return False


def _renderer_browser_pids() -> list[int]:
    """This test process' report browser: the Chromium main process carrying the renderer's marker."""
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            args = (entry / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if MARKER.encode() in args and not any(a.startswith(b"--type=") for a in args) and _descends_from_us(int(entry.name)):
            pids.append(int(entry.name))
    return pids


def test_a_killed_browser_is_replaced_and_the_next_report_succeeds(client, report):
    # the module's first report has launched the browser
    (pid,) = _renderer_browser_pids()
    os.kill(pid, signal.SIGKILL)
    deadline = time.monotonic() + 10
    while pid in _renderer_browser_pids() and time.monotonic() < deadline:
        time.sleep(0.05)
    reader = _pdf(client.post("/api/v1/horizon/report", json={"beta_deg": 3.0}, params={"appendix": "analysis"}))
    assert "β = 3°" in _text(reader)
    (new_pid,) = _renderer_browser_pids()
    assert new_pid != pid


def _subtree(pid: int) -> list[int]:
    pids = [int(e.name) for e in Path("/proc").iterdir() if e.name.isdigit()]
    found, stack = [], [pid]
    while stack:
        p = stack.pop()
        found.append(p)
        stack += [q for q in pids if _safe_parent(q) == p]
    return found


def _safe_parent(pid: int) -> int | None:
    try:
        return _parent(pid)
    except OSError:
        return None


def _thread_nices(pids: list[int]) -> list[int]:
    nices = []
    for pid in pids:
        try:
            tids = os.listdir(f"/proc/{pid}/task")
        except OSError:
            continue
        for tid in tids:
            with contextlib.suppress(OSError):
                nices.append(os.getpriority(os.PRIO_PROCESS, int(tid)))
    return nices


def test_the_report_browser_runs_below_the_workers_priority(client, report):
    # the browser's scheduling group (its session, where the kernel groups by session) and its
    # threads at the settings' nice value, the worker at its own: the event loop keeps the cores first
    nice = get_settings().pdf_nice
    assert nice > 0
    (pid,) = _renderer_browser_pids()
    autogroup = Path(f"/proc/{pid}/autogroup")
    if autogroup.exists():
        assert autogroup.read_text().split()[-1] == str(nice)
    tree = _subtree(pid)
    assert len(tree) >= 3  # the browser, its zygote and at least one page's renderer
    nices = _thread_nices(tree)
    # Chromium gives a few threads it starts later its own normal priority; the others keep the value
    assert sum(n >= nice for n in nices) >= 0.9 * len(nices)
    assert os.getpriority(os.PRIO_PROCESS, 0) < nice


def test_a_page_discarded_with_its_report_is_replaced_by_a_warm_one():
    # a report cancelled or failed mid-print closes its page; a warm one is loaded in the background, so
    # the next report does not wait for a page to load the report shell
    import asyncio

    from app.reports.pdf import new_renderer

    renderer = new_renderer(get_settings())

    async def on_renderer_loop():
        (page,) = renderer._idle
        browser = page.context.browser
        renderer._idle.clear()
        await renderer._discard(page)  # as _print does when its report is cancelled
        renderer._replace_later(browser)
        spares = [t for t in renderer._tasks if not t.done()]
        await asyncio.gather(*spares)
        return len(spares), renderer._idle[:], page

    async def scenario():
        first = await renderer.pdf("<p>first</p>", "a4", "first")
        spares, idle, discarded = await asyncio.wrap_future(
            asyncio.run_coroutine_threadsafe(on_renderer_loop(), renderer._own_loop())
        )
        second = await renderer.pdf("<p>second</p>", "a4", "second")
        after = renderer._idle[:]
        await renderer.close()
        return first, spares, idle, discarded, second, after

    with ThreadPoolExecutor(max_workers=1) as pool:  # Playwright's sync API may keep a loop running in this thread
        first, spares, idle, discarded, second, after = pool.submit(asyncio.run, scenario()).result()
    assert first.startswith(b"%PDF-") and second.startswith(b"%PDF-")
    assert spares == 1 and len(idle) == 1 and idle[0] is not discarded and discarded.is_closed()
    assert after == idle  # the next report printed on the spare, which went back to the idle pages


def test_eight_concurrent_reports_all_succeed_and_never_mix(client, analysis):
    betas = [1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0]
    expected = {
        b: client.post("/api/v1/horizon/analysis", json={**PLAN, "beta_deg": b}).json()["summary"]["m_beta_deg"] for b in betas
    }
    # eight clients, each its own address: one address may have two reports in progress per worker
    clients = {b: TestClient(client.app, client=(f"192.0.2.{i + 1}", 50000)) for i, b in enumerate(betas)}
    with ThreadPoolExecutor(max_workers=8) as pool:
        responses = list(
            pool.map(
                lambda b: clients[b].post(
                    "/api/v1/horizon/report", json={**PLAN, "beta_deg": b}, params={"appendix": "analysis,validation"}
                ),
                betas,
            )
        )
    for beta, response in zip(betas, responses):
        # the plan's own pages, before the appendix of the paper's published numbers (which name slopes too)
        text = _text(_pdf(response)).split("Appendix: the papers")[0]
        assert f"β = {beta:g}°" in text
        assert f"{expected[beta]:.4f}°" in text
        others = {f"β = {b:g}°" for b in betas if b != beta}
        assert not any(o in text for o in others)


def _links(reader: PdfReader) -> list[str]:
    return [
        a.get_object()["/A"]["/URI"]
        for page in reader.pages
        for a in page.get("/Annots") or []
        if a.get_object().get("/A", {}).get("/URI")
    ]


def test_every_link_of_an_api_compare_report_is_a_planner_address_and_its_plan_link_reproduces_the_plan(client):
    plan = {"cameras": [{"camera": "dji-fc220"}, {"camera": "sony-ilce-7rm2", "focal_length_mm": 35}], "beta_deg": 5.0}
    links = _links(_pdf(client.post("/api/v1/compare/report", json=plan, params={"appendix": "validation"})))
    assert links and all(link.startswith("http://testserver/") for link in links), links
    (plan_url,) = {link for link in links if link.startswith("http://testserver/compare?")}
    assert "CompareEntry" not in plan_url
    page = client.get(plan_url.removeprefix("http://testserver").replace("/compare?", "/compare.json?"))
    assert page.status_code == 200, page.text[:300]
    assert [row["camera_name"] for row in page.json()["rows"]] == [
        row["camera_name"] for row in client.post("/api/v1/compare", json=plan).json()["rows"]
    ]
    assert any(link.startswith("http://testserver/validation") for link in links), links


def test_site_links_go_to_the_planner_address_or_stay_text_and_other_links_are_kept():
    html = '<a href="/validation?paper=x">v</a> <a href="https://doi.org/10.3390/s19214644">doi</a> <a href="//cdn/x">c</a>'
    assert absolute_links(html, "https://planner.example.org") == (
        '<a href="https://planner.example.org/validation?paper=x">v</a> '
        '<a href="https://doi.org/10.3390/s19214644">doi</a> <a href="//cdn/x">c</a>'
    )
    assert absolute_links(html, "") == '<a>v</a> <a href="https://doi.org/10.3390/s19214644">doi</a> <a href="//cdn/x">c</a>'


def test_the_default_report_is_the_client_report_and_the_appendices_come_when_asked(client, report):
    """Without an appendix: the verdict, the S-44 table, the field budget, the inputs, the sources and the signatures;
    the paper's analysis and the validation table only when asked for; a plan id and its path, never a machine address."""
    default = _pdf(client.get("/horizon/report.pdf", params={**PLAN, "surveyor": "A. Nowak"}))
    text = " ".join(_text(default).split())
    assert "within budget" in text or "over budget" in text
    assert "Field budget inputs" in text and "Exclusive Order" in text and "Inputs" in text and "Papers cited" in text
    assert "Prepared by A. Nowak" in text and "Checked by" in text
    assert re.search(r"\bID [0-9a-f]{10}\b", text) and "/horizon?" in text
    assert "127.0.0.1" not in text and "OPTONAV_PUBLIC_BASE_URL" not in text
    assert "The paper's analysis" not in text and "published numbers beside" not in text
    assert len(default.pages) < len(report.pages)
    full = " ".join(_text(report).split())
    assert "Appendix: The paper's analysis" in full and "Appendix: the papers' published numbers" in full
    only = " ".join(_text(_pdf(client.get("/horizon/report.pdf", params={**PLAN, "appendix": ["validation"]}))).split())
    assert "Appendix: the papers' published numbers" in only and "The paper's analysis" not in only


def test_an_unknown_appendix_is_a_422_naming_it(client):
    r = client.get("/horizon/report.pdf", params={**PLAN, "appendix": "everything"})
    assert r.status_code == 422 and "appendix" in r.text and "everything" in r.text
