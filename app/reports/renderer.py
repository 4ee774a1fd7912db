"""HTML to PDF with one warm headless Chromium (Playwright, async API).

The browser is launched on the first report and kept for the next ones. Reports are printed from a
small pool of warm pages (at most ``max_pages``, which also bounds the reports printed at once): each
page has loaded the report shell once (``templates/report_shell.html``: styles, plotly.js and
``static/report.js``), since parsing plotly.js took most of a report's time. A page serves one report
at a time; the report replaces the page's whole body and is cleared after printing, and a page that
failed is closed rather than reused, so two reports never mix.

If the browser has died (crashed, or killed), the report is retried once on a newly launched one.

Playwright objects belong to the event loop that created them, so the renderer runs them on an event
loop of its own, in one daemon thread; callers on any loop (uvicorn's, a TestClient's) await it.

No report can hold up the others for long:

- at most ``max_pages`` print at once and ``max_queue`` wait; past that :class:`RendererBusy` (the
  route's 503 with ``Retry-After``), at once;
- a report whose client has gone (``is_disconnected``) is cancelled, waiting or printing;
- each report has a deadline, waiting included (:class:`RenderTimeout`);
- reports of more than ``big_html_chars`` share all pages but one, so a small report always finds
  a page while big ones print;
- :meth:`PdfRenderer.close` cancels what is pending (:class:`RendererClosed`) and is bounded in time.

Every refusal is a :class:`RendererUnavailable` with a plain sentence for its message; what went
wrong in detail (Chromium's command line and log) goes to the server log.
"""

import asyncio
import contextlib
import logging
import math
import os
import tempfile
import threading
from collections.abc import Awaitable, Callable
from html import escape
from pathlib import Path
from typing import Literal

from app.settings import CHROMIUM_FLAGS, ROOT
from app.templating import templates

log = logging.getLogger(__name__)

Paper = Literal["a4", "letter"]

RENDERER_MARKER = "--optonav-pdf-renderer"
"""A flag on the report browser's command line that lets the renderer, a test or an operator find it
among other Chromiums."""
CHROMIUM_ARGS = [*CHROMIUM_FLAGS, RENDERER_MARKER]
PDF_FORMAT = {"a4": "A4", "letter": "Letter"}
MARGIN_MM = {"top": 14, "right": 14, "bottom": 16, "left": 14}
PAPER_WIDTH_MM = {"a4": 210.0, "letter": 215.9}
PX_PER_MM = 96 / 25.4
REPORT_JS = ROOT / "static" / "report.js"
FIGURE_TEXT_JS = ROOT / "static" / "figure_text.js"
STYLESHEETS = (ROOT / "static" / "app.css", ROOT / "static" / "print.css")
DRAW_TIMEOUT_MS = 15_000
POLL_S = 0.25
"""How often a waiting caller asks whether its client is still there. [s]"""
CLOSE_TIMEOUT_S = 5.0
"""Longest :meth:`PdfRenderer.close` waits for cancelled reports and the browser to end. [s]"""
BIG_HTML_CHARS = 300_000
"""A report's HTML past this is a big one (the default reports of the analyses are 90 to 270 kB)."""

FOOTER = (
    '<div style="width:100%;font:8px system-ui,sans-serif;color:#5c677d;padding:0 14mm;display:flex;'
    'justify-content:space-between"><span>{title}</span>'
    '<span>Page <span class="pageNumber"></span> of <span class="totalPages"></span></span></div>'
)


class RendererUnavailable(RuntimeError):
    """No PDF can be printed now; the message says why in a plain sentence (the route's 503)."""


class RendererBusy(RendererUnavailable):
    """Every page is printing and the queue is full; try again after ``retry_after`` seconds."""

    def __init__(self, message: str, retry_after: int):
        super().__init__(message)
        self.retry_after = retry_after


class RenderTimeout(RendererBusy):
    """The report passed its deadline, waiting included."""


class RendererClosed(RendererBusy):
    """The renderer is closing (the server is shutting down)."""


class ClientGone(RendererUnavailable):
    """The client closed the connection; its report was cancelled and nobody will read this."""


def _process_tree() -> dict[int, list[int]]:
    """Children of each process, from ``/proc`` (Linux)."""
    children: dict[int, list[int]] = {}
    for entry in os.scandir("/proc"):
        if not entry.name.isdigit():
            continue
        try:
            with open(f"/proc/{entry.name}/stat", "rb") as f:
                stat = f.read()
        except OSError:  # ended meanwhile
            continue
        parent = int(stat[stat.rindex(b")") + 2 :].split()[1])
        children.setdefault(parent, []).append(int(entry.name))
    return children


def _browser_processes() -> tuple[list[int], list[int]]:
    """This process' report browsers (their main processes) and every process of theirs (zygotes,
    renderers, utilities), from ``/proc``."""
    tree = _process_tree()
    ours, stack = [], list(tree.get(os.getpid(), []))
    while stack:  # this process' descendants: Playwright's driver and the browsers it launched
        pid = stack.pop()
        ours.append(pid)
        stack += tree.get(pid, [])
    browsers = []
    for pid in ours:
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                args = f.read().split(b"\0")
        except OSError:
            continue
        if RENDERER_MARKER.encode() in args and not any(a.startswith(b"--type=") for a in args):
            browsers.append(pid)
    found, stack = [], list(browsers)
    while stack:
        pid = stack.pop()
        found.append(pid)
        stack += tree.get(pid, [])
    return browsers, found


def lower_browser_priority(nice: int) -> None:
    """Run this process' report browser at ``nice``.

    Playwright starts the browser in a session of its own, which Linux schedules as a group of its own
    (autogroup) against the worker's: the group's nice is what weighs there, so it is set first. Where
    the kernel schedules by thread instead (autogroup off, or cgroups), every thread's nice is raised
    too; Chromium gives some threads it starts later a normal priority of its own, which the next call
    (each new page) lowers again."""
    browsers, processes = _browser_processes()
    for pid in browsers:
        with contextlib.suppress(OSError):  # no autogroup in this kernel, or the browser ended
            with open(f"/proc/{pid}/autogroup", "w") as f:
                f.write(str(nice))
    for pid in processes:
        try:
            tids = os.listdir(f"/proc/{pid}/task")
        except OSError:
            continue
        for tid in map(int, tids):
            with contextlib.suppress(OSError):  # the thread ended meanwhile
                if os.getpriority(os.PRIO_PROCESS, tid) < nice:
                    os.setpriority(os.PRIO_PROCESS, tid, nice)


def install_hint(path: Path) -> str:
    return f"Chromium is not installed at {path}: apt-get install -y chromium (or set OPTONAV_CHROMIUM_PATH)"


def _browser_gone(exc: Exception) -> bool:
    # Playwright reports a killed or crashed browser as "... has been closed" / "Target crashed",
    # possibly before is_connected() turns false
    text = str(exc).lower()
    return "closed" in text or "crash" in text


def column_width_px(paper: Paper) -> float:
    """Width of the printed column, between the page margins: the report page's viewport, and the width
    the figures are laid out for (:mod:`app.reports.figures`). [px]"""
    return (PAPER_WIDTH_MM[paper] - MARGIN_MM["left"] - MARGIN_MM["right"]) * PX_PER_MM


class PdfRenderer:
    def __init__(
        self,
        chromium_path: Path,
        plotly_js: Path,
        max_pages: int = 4,
        max_queue: int = 4,
        deadline_s: float = 30.0,
        big_html_chars: int = BIG_HTML_CHARS,
        nice: int = 0,
    ):
        self.nice = nice
        self.chromium_path = chromium_path
        self.plotly_js = plotly_js
        self.max_pages = max_pages
        self.max_queue = max_queue
        self.deadline_s = deadline_s
        self.big_html_chars = big_html_chars
        self._admitted = 0
        self._closing = False
        self._mean_render_s = 2.0
        self._count = threading.Lock()
        self._tasks: set[asyncio.Task] = set()
        self._big: asyncio.Semaphore | None = None
        self._pw = None
        self._browser = None
        self._idle: list = []
        self._shell_dir: tempfile.TemporaryDirectory | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread: threading.Thread | None = None
        self._start = threading.Lock()
        self._lock: asyncio.Lock | None = None
        self._pages: asyncio.Semaphore | None = None

    # -- public API, callable from any event loop -------------------------------------------------

    async def pdf(
        self, html: str, paper: Paper, title: str, is_disconnected: Callable[[], Awaitable[bool]] | None = None
    ) -> bytes:
        """The PDF of one report (a document rendered from ``templates/report.html``).

        ``is_disconnected`` (Starlette's ``request.is_disconnected``) is polled while the report waits
        and prints; once it says True the report is cancelled and :class:`ClientGone` raised.
        """
        self._admit()
        future = asyncio.run_coroutine_threadsafe(self._pdf(html, paper, title), self._own_loop())
        future.add_done_callback(self._release)
        waiting = asyncio.wrap_future(future)
        try:
            while not (await asyncio.wait({waiting}, timeout=POLL_S))[0]:
                if is_disconnected is not None and await is_disconnected():
                    future.cancel()
                    raise ClientGone("the client closed the connection before its report was printed")
        except asyncio.CancelledError:
            future.cancel()
            raise
        if waiting.cancelled():
            raise RendererClosed("the server is shutting down: try again in a moment", retry_after=5)
        return waiting.result()

    async def close(self, timeout_s: float = CLOSE_TIMEOUT_S) -> None:
        """Cancel pending reports, close the browser and stop the renderer's loop, in at most about
        ``timeout_s``; a later report starts them again."""
        with self._start:
            loop, thread, self._loop, self._thread = self._loop, self._thread, None, None
        if loop is None:
            return
        with self._count:
            self._closing = True
        try:
            await asyncio.wait_for(
                asyncio.wrap_future(asyncio.run_coroutine_threadsafe(self._cancel_and_shutdown(), loop)), timeout_s
            )
        except TimeoutError:
            log.warning("PDF renderer: browser not closed within %.0f s; leaving it to the process exit", timeout_s)
        loop.call_soon_threadsafe(loop.stop)
        thread.join(timeout=timeout_s)
        if not thread.is_alive():
            loop.close()
        self._lock = self._pages = self._big = None
        with self._count:
            self._closing = False

    def check_capacity(self) -> None:
        """Raise :class:`RendererBusy` now if a report would be refused, so that a route can refuse
        before it computes the analysis and the report's HTML."""
        with self._count:
            self._refuse_if_full()

    # -- admission, on the callers' side ---------------------------------------------------------

    def _refuse_if_full(self) -> None:
        if self._closing:
            raise RendererClosed("the server is shutting down: try again in a moment", retry_after=5)
        waiting = self._admitted - self.max_pages
        if waiting >= self.max_queue:
            retry = max(1, math.ceil(self._mean_render_s * (waiting + 1) / self.max_pages))
            raise RendererBusy(
                f"{self._admitted} reports are being printed or waiting: try again in {retry} s", retry_after=retry
            )

    def _admit(self) -> None:
        with self._count:
            self._refuse_if_full()
            self._admitted += 1

    def _release(self, _future=None) -> None:
        with self._count:
            self._admitted -= 1

    # -- on the renderer's own loop ---------------------------------------------------------------

    def _own_loop(self) -> asyncio.AbstractEventLoop:
        with self._start:
            if self._loop is None:
                self._loop = asyncio.new_event_loop()
                self._thread = threading.Thread(target=self._loop.run_forever, name="pdf-renderer", daemon=True)
                self._thread.start()
            return self._loop

    def _sync_primitives(self) -> None:
        if self._lock is None:
            self._lock = asyncio.Lock()
            self._pages = asyncio.Semaphore(self.max_pages)
            self._big = asyncio.Semaphore(max(1, self.max_pages - 1))

    async def _pdf(self, html: str, paper: Paper, title: str) -> bytes:
        """One report within its deadline, a big one on all pages but one."""
        self._sync_primitives()
        task = asyncio.current_task()
        self._tasks.add(task)
        start = asyncio.get_running_loop().time()
        try:
            async with asyncio.timeout(self.deadline_s):
                async with self._big if len(html) > self.big_html_chars else contextlib.nullcontext():
                    async with self._pages:
                        pdf = await self._print_retrying(html, paper, title)
        except TimeoutError as exc:
            raise RenderTimeout(
                f"the report took longer than {self.deadline_s:g} s: try again in a moment", retry_after=5
            ) from exc
        finally:
            self._tasks.discard(task)
        self._mean_render_s = 0.8 * self._mean_render_s + 0.2 * (asyncio.get_running_loop().time() - start)
        return pdf

    async def _cancel_and_shutdown(self) -> None:
        pending = [t for t in self._tasks if not t.done()]
        for t in pending:
            t.cancel()
        await asyncio.gather(*pending, return_exceptions=True)
        await self._shutdown()

    async def _print_retrying(self, html: str, paper: Paper, title: str) -> bytes:
        """Print one report, retrying once on a new browser if the current one has died."""
        browser = await self._ready_browser()
        try:
            return await self._print(browser, html, paper, title)
        except RendererUnavailable:
            raise
        except Exception as exc:
            if browser.is_connected() and not _browser_gone(exc):
                raise
            log.warning("PDF browser gone (%s); launching a new one", exc)
        browser = await self._ready_browser(dead=browser)
        return await self._print(browser, html, paper, title)

    async def _ready_browser(self, dead=None):
        """The running browser, launched anew if there is none, or it is ``dead`` or disconnected."""
        async with self._lock:
            if self._browser is None or self._browser is dead or not self._browser.is_connected():
                await self._launch()
            return self._browser

    async def _launch(self):
        from playwright.async_api import async_playwright

        if not self.chromium_path.is_file():
            raise RendererUnavailable(install_hint(self.chromium_path))
        await self._shutdown()
        self._pw = await async_playwright().start()
        try:
            self._browser = await self._pw.chromium.launch(
                executable_path=str(self.chromium_path), args=CHROMIUM_ARGS, headless=True
            )
            self._lower_priority()
        except Exception as exc:
            # Playwright's message holds the whole command line and the browser's log: for the log only
            log.error("Chromium at %s did not start: %s", self.chromium_path, exc)
            await self._shutdown()
            raise RendererUnavailable("the PDF renderer could not start its browser; the server log says why") from exc

    def _shell_uri(self) -> str:
        if self._shell_dir is None:
            self._shell_dir = tempfile.TemporaryDirectory(prefix="optonav-report-")
            scripts = [self.plotly_js.as_uri(), FIGURE_TEXT_JS.as_uri(), REPORT_JS.as_uri()]
            assets = {"styles": [p.as_uri() for p in STYLESHEETS], "scripts": scripts}
            shell = Path(self._shell_dir.name) / "shell.html"
            shell.write_text(templates.get_template("report_shell.html").render(assets=assets), encoding="utf-8")
        return (Path(self._shell_dir.name) / "shell.html").as_uri()

    async def _page(self, browser):
        """An idle warm page of this browser, or a new one once it has loaded the shell."""
        while self._idle:
            page = self._idle.pop()
            if not page.is_closed() and page.context.browser is browser:
                return page
        return await self._new_page(browser)

    async def _new_page(self, browser):
        page = await browser.new_page()
        try:
            await page.emulate_media(media="print")
            await page.goto(self._shell_uri(), wait_until="load")
            await page.wait_for_function("window.optonavReport !== undefined", timeout=DRAW_TIMEOUT_MS)
        except Exception:
            await self._discard(page)
            raise
        self._lower_priority()  # the page's renderer process, should it not have inherited it
        return page

    def _replace_later(self, browser) -> None:
        """Load a warm page in the background for one discarded (its report cancelled or failed), so
        that the next report does not wait for a page to load the shell (plotly.js: 1.8 s after the
        abandoned reports of ``make abuse``'s storm, with the browser at nice 5; 0.14 s with a warm page)."""
        if self._closing or not browser.is_connected() or len(self._idle) >= self.max_pages:
            return
        task = asyncio.get_running_loop().create_task(self._spare(browser))
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)

    async def _spare(self, browser) -> None:
        try:
            page = await self._new_page(browser)
        except Exception as exc:  # the browser went meanwhile: the next report launches one
            log.debug("spare report page: %s", exc)
            return
        if len(self._idle) < self.max_pages and not self._closing:
            self._idle.append(page)
        else:
            await self._discard(page)

    def _lower_priority(self) -> None:
        if self.nice > 0:
            lower_browser_priority(self.nice)

    async def _print(self, browser, html: str, paper: Paper, title: str) -> bytes:
        page = await self._page(browser)
        try:
            await page.set_viewport_size({"width": round(column_width_px(paper)), "height": 1000})
            await asyncio.wait_for(page.evaluate("html => window.optonavReport.show(html)", html), DRAW_TIMEOUT_MS / 1000)
            pdf = await page.pdf(
                format=PDF_FORMAT[paper],
                print_background=True,
                display_header_footer=True,
                header_template="<span></span>",
                footer_template=FOOTER.format(title=escape(title)),
                margin={k: f"{v}mm" for k, v in MARGIN_MM.items()},
            )
            await page.evaluate("() => window.optonavReport.clear()")
        except BaseException:
            await self._discard(page)
            self._replace_later(browser)
            raise
        self._idle.append(page)
        return pdf

    async def _discard(self, page) -> None:
        try:
            await page.close()
        except Exception as exc:  # the browser died under this page; nothing to keep
            log.debug("closing report page: %s", exc)

    async def _shutdown(self) -> None:
        browser, pw, self._browser, self._pw, self._idle = self._browser, self._pw, None, None, []
        for closer in (browser.close if browser else None, pw.stop if pw else None):
            if closer is None:
                continue
            try:
                await closer()
            except Exception as exc:  # a dead browser cannot be closed cleanly; nothing to keep
                log.debug("closing PDF browser: %s", exc)
        if self._shell_dir is not None:
            self._shell_dir.cleanup()
            self._shell_dir = None
