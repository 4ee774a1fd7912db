"""Application settings: one class, read from the environment (prefix ``OPTONAV_``)."""

from functools import lru_cache
from pathlib import Path
from typing import Annotated

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

ROOT = Path(__file__).resolve().parent.parent


CHROMIUM_FLAGS = (
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
)
"""Flags for Debian's headless Chromium, for the PDF renderer, the browser tests and benchmarks."""


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="OPTONAV_")

    cameras_dir: Path = ROOT / "cameras"
    node_modules_dir: Path = ROOT / "node_modules"
    chromium_path: Path = Path("/usr/bin/chromium")
    data_dir: Path = ROOT / "var"
    """Folder of the server's own state: the lab's job database (SQLite, WAL), shared by every worker
    of this host. On a local disk (SQLite over a network file system is not safe)."""
    public_base_url: str = ""
    trusted_hosts: Annotated[list[str], NoDecode] = ["127.0.0.1", "localhost", "testserver"]
    """Host names the app answers to, comma-separated in ``OPTONAV_TRUSTED_HOSTS`` (``*.example.org``
    for subdomains, ``*`` for any); other Host headers get a 400. Add the public name of a deployment."""
    max_body_bytes: int = 65_536
    """Largest request body of the JSON API (the largest legitimate one, a compare of 8 custom
    cameras with the longest names, is 10.4 kB); the camera import has its own. [bytes]"""
    worker_threads: int = 4
    """Threads that run the routes' computations in one worker. More only wait for each other's GIL
    and hold up the event loop: 8 computing at once gave /healthz a p99 of 206 ms under load, 4 gave 43 ms."""
    max_concurrent_requests: int = 8
    """Requests one worker serves at once, PDF reports apart; past it a 503 with Retry-After, at once.
    /healthz, /static and /assets are not counted."""
    heavy_requests: int = 2
    """Requests of each heavy kind (lab runs answered at once, lab pictures, photos) one worker serves
    at once, apart from the analyses and from each other; past it a 503 with Retry-After."""
    heavy_per_client: int = 2
    """Requests of one heavy kind, PDF reports included, one client address may have in progress in a
    worker; past it a 429 with Retry-After."""
    body_timeout_s: float = 10.0
    """Longest a request body may take to arrive, beyond the time its bytes take at
    ``body_min_rate``; past it a 408 and the connection closed. [s]"""
    body_min_rate: float = 131_072.0
    """Slowest an upload may arrive on average, 1 Mbit/s: a 12 MP JPEG in 50 s. [bytes/s]"""
    upload_buffer_bytes: int = 256 * 2**20
    """Upload bytes (photos, camera files) one worker receives at once, by their declared length;
    past it a 503 before any is read. [bytes]"""
    lab_job_deadline_s: float = 600.0
    """Longest one lab job may run; past it the job stops as if cancelled, saying so. [s]"""
    dask_scheduler: str = ""
    """Address of a Dask distributed scheduler (``tcp://host:8786``) whose workers run the lab's
    Monte Carlo; empty: the local process pool."""
    pdf_pages: int = 4
    """PDF reports printed at once per worker, each on a warm page of the worker's Chromium."""
    pdf_queue: int = 4
    """PDF reports waiting for a page of the renderer, per worker; past it a 503 with Retry-After."""
    pdf_deadline_s: float = 30.0
    """Longest one PDF report may take, waiting included. [s]"""
    pdf_nice: Annotated[int, Field(ge=0, le=19)] = 5
    """Nice value of the report browser (0: the worker's own). Chromium drawing a report is the heaviest
    work of a worker, and at the worker's priority it took the cores from the event loops. ``make
    abuse``'s storm (40 reports, 3 imports, 128 connections), alternated on this 2-core machine: /healthz
    p99 106 and 37 ms at nice 0, 31 and 37 ms at nice 5, 20 ms at nice 10 (load 1.3-4.3); while other
    work kept it at load 7-12, 174 and 241 ms at nice 0, 31 and 33 ms at nice 5. The cost: while the
    cores are wanted elsewhere, a report waits for them; on an idle machine it runs at full speed."""

    @field_validator("trusted_hosts", mode="before")
    @classmethod
    def _comma_separated(cls, value):
        return [h.strip() for h in value.split(",") if h.strip()] if isinstance(value, str) else value


@lru_cache
def get_settings() -> Settings:
    return Settings()
