"""The ASGI application: ``app.main:app``."""

import threading
from contextlib import asynccontextmanager
from importlib.metadata import PackageNotFoundError, version

import anyio.to_thread
from fastapi import FastAPI
from fastapi.staticfiles import StaticFiles

from app.api import openapi
from app.api.router import router as api_router
from app.deps import load_catalog
from app.middleware import install
from app.reports.pdf import new_renderer
from app.schemas.common import ErrorResponse
from app.services.child import start_fork_server
from app.services.lab.cluster import close_clients
from app.settings import ROOT, get_settings
from app.templating import templates
from app.web import analysis_pages, assets, cameras_page, lab, pages, validation

try:
    VERSION = version("optonav-planner")
except PackageNotFoundError:
    VERSION = "0.1.0"


NO_ROUTE_SCOPE = {"type": "http", "method": "GET", "path": "/\x00", "root_path": "", "query_string": b"", "headers": []}
"""A request no route matches: each router, asked whether it matches, builds its routes' matching."""


def warm_up(app: FastAPI) -> None:
    """Do before serving what a worker's first requests would otherwise do while holding the GIL.

    Jinja compiles a template at its first use, and FastAPI builds an included router's route matching
    at the first request that reaches it, on the event loop. Done lazily in a worker that has just
    started, both fell on the first reports and analyses of a storm: the templates alone take about
    0.3 s of Python, and with them the worker's /healthz answered in 345-548 ms instead of under 50
    (``make abuse``'s reports, the first after start). Both are cached for the life of the process,
    so a second call costs microseconds."""
    for name in templates.env.list_templates(extensions=["html"]):
        templates.env.get_template(name)
    for route in app.router.routes:
        route.matches(dict(NO_ROUTE_SCOPE))


@asynccontextmanager
async def lifespan(app: FastAPI):
    # Validate the catalog before serving: a bad camera file stops start-up, naming file and field.
    load_catalog(get_settings().cameras_dir)
    warm_up(app)
    # the fork server of the photos, camera files and lab pools, started in the background: the first
    # photo or camera file does not wait for its start and preload (a second or two)
    threading.Thread(target=start_fork_server, name="optonav-fork-server-start", daemon=True).start()
    # Chromium starts with the first report. A lifespan closes the renderer it made and gives back the
    # one it found, so an app started twice (a test client inside another) keeps one browser.
    previous = getattr(app.state, "pdf_renderer", None)
    renderer = app.state.pdf_renderer = new_renderer(get_settings())
    try:
        yield
    finally:
        await renderer.close()
        app.state.pdf_renderer = previous
        # the lab's Dask clients (OPTONAV_DASK_SCHEDULER) leave the scheduler at shutdown, not when the
        # process is killed; closing one waits for its connection, off the event loop
        await anyio.to_thread.run_sync(close_clients)


def create_app() -> FastAPI:
    app = FastAPI(
        title="OptoNav Planner",
        version=VERSION,
        summary="How accurately can this camera measure the angle I need?",
        lifespan=lifespan,
        docs_url=None,  # app.web.assets.docs_router serves /docs under the app's CSP
        responses={400: {"model": ErrorResponse, "description": "Malformed request body (not JSON)"}},
    )
    install(app)
    app.include_router(assets.docs_router)

    app.mount("/static", StaticFiles(directory=ROOT / "static"), name="static")
    # the lab's router before the registry's: its page opens without running the plan
    for router in (assets.router, pages.router, lab.router, analysis_pages.router, cameras_page.router, api_router):
        app.include_router(router)
    app.include_router(validation.router)
    openapi.install(app)
    return app


app = create_app()
