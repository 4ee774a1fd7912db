"""``make abuse``: the attacks of issues 13 and 21 against a local uvicorn with two workers, started as
the README documents it, on 127.0.0.1 only.

A prober measures ``/healthz`` every 20 ms from its own process throughout. First the storm: three
maximum-size camera imports, forty PDF reports abandoned after a second and a 128-connection load on
the horizon analysis at once. Then, one phase at a time: idle and slow request bodies beside the
analyses and pages, a lab job polled and cancelled across the two workers by its creator and by a
joiner, floods of lab runs, lab pictures and photos (16 clients, each its own address through
``X-Forwarded-For``) beside a victim's horizon analysis, sixteen 64 MB uploads, six many-scan JPEGs
beside a normal photo; then each refused request once, and a SIGTERM with reports in flight. Bounded
in time (each phase has a deadline, each request a timeout) and in count. Prints one table: what was
tried, what came back, how long it took, and the /healthz p99 during it; the load average beside it;
and the Chromium memory of each worker. Nothing here asserts.
"""

import asyncio
import multiprocessing
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

import cv2
import httpx
import numpy as np

from app.models.camera import PinholeCamera
from app.schemas.camera_import import MAX_BYTES_BY_SYNTAX
from app.services.cameras.import_safety import MAX_YAML_EVENTS
from app.services.lab.core import LabPlan, render

ROOT = Path(__file__).resolve().parent.parent
HOST = "127.0.0.1"
WORKERS = 2
GRACEFUL_S = 10
LOAD_CONNECTIONS = 128
LOAD_SECONDS = 8.0
LOAD_MAX_REQUESTS = 20_000
ABANDONED = 40
IMPORTS = 3
PROBE_EVERY_S = 0.02

IDLE_SOCKETS = 20
FLOOD_CLIENTS = 16
FLOOD_SECONDS = 8.0
UPLOADS = 16
UPLOAD_BYTES = 64 * 2**20
MANY_SCAN_FILES = 6
SERVER_LIMITS = ["--limit-concurrency", "256", "--timeout-keep-alive", "5", "--backlog", "1024"]
"""uvicorn's own limits, as ``make run`` and the Dockerfile set them."""

Row = tuple[str, ...]
K = b"image_width: 4000\nimage_height: 3000\ncamera_matrix: [3246.75, 0, 2000, 0, 3246.75, 1500, 0, 0, 1]\n"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind((HOST, 0))
        return s.getsockname()[1]


def start_server(port: int, data_dir: str) -> subprocess.Popen:
    cmd = [
        sys.executable,
        "-m",
        "uvicorn",
        "app.main:app",
        "--host",
        HOST,
        "--port",
        str(port),
        "--workers",
        str(WORKERS),
        "--timeout-graceful-shutdown",
        str(GRACEFUL_S),
        "--log-level",
        "warning",
        "--no-access-log",
        *SERVER_LIMITS,
    ]
    env = {**os.environ, "OPTONAV_DATA_DIR": data_dir}
    proc = subprocess.Popen(cmd, cwd=ROOT, start_new_session=True, env=env)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            if httpx.get(f"http://{HOST}:{port}/healthz", timeout=1).status_code == 200:
                return proc
        except httpx.HTTPError:
            time.sleep(0.2)
    proc.kill()
    raise RuntimeError("uvicorn did not start")


def largest_import() -> bytes:
    """The costliest YAML accepted: a calibration whose image points fill the cap with numbers."""
    head = K + b"image_points: ["
    count = min((MAX_BYTES_BY_SYNTAX["yaml"] - len(head) - 4) // 5, MAX_YAML_EVENTS - 100)
    return head + b"1.5, " * count + b"1]\n"


def _ms(seconds: float) -> str:
    return f"{seconds * 1000:.0f} ms"


def _statuses(counter: Counter) -> str:
    return ", ".join(f"{k}: {v}" for k, v in sorted(counter.items(), key=lambda kv: str(kv[0])))


# --- the storm: imports, abandoned reports and load while /healthz is probed -------------------------


def probe(url: str, stop, results) -> None:
    """/healthz every PROBE_EVERY_S, in a process of its own: the load's client would delay it otherwise.
    Sends back (wall-clock start, latency, ok) of every probe."""
    samples = []
    with httpx.Client(base_url=url, timeout=5) as client:
        while not stop.is_set():
            start, t0 = time.time(), time.perf_counter()
            try:
                ok = client.get("/healthz").status_code == 200
            except httpx.HTTPError:
                ok = False
            samples.append((start, time.perf_counter() - t0, ok))
            time.sleep(PROBE_EVERY_S)
    results.put(samples)


class Prober:
    """The /healthz prober of the whole run, and the window of each phase to read its p99 from."""

    def __init__(self, url: str):
        spawn = multiprocessing.get_context("spawn")
        self.stop, self.results = spawn.Event(), spawn.Queue()
        self.process = spawn.Process(target=probe, args=(url, self.stop, self.results), daemon=True)
        self.windows: list[tuple[int, float, float]] = []

    def start(self) -> None:
        self.process.start()
        time.sleep(1.0)  # the prober's interpreter starting

    def phase(self, rows: list[Row], started: float) -> None:
        """The rows added since ``started`` (a wall-clock time) get the p99 of the probes after it."""
        self.windows.append((len(rows), started, time.time()))

    def finish(self, rows: list[Row]) -> list[float]:
        self.stop.set()
        samples = self.results.get(timeout=30)
        self.process.join(timeout=10)
        first = 0
        for end, t0, t1 in self.windows:
            inside = [lat for start, lat, _ in samples if t0 <= start <= t1]
            p99 = f"p99 {_ms(_p99(inside))} ({len(inside)})" if inside else "—"
            for i in range(first, end):
                rows[i] = (*rows[i][:3], p99)
            first = end
        return [lat for _, lat, _ in samples]


async def imports(client: httpx.AsyncClient, rows: list[Row]) -> None:
    body = largest_import()

    async def one():
        t0 = time.perf_counter()
        try:
            r = await client.post("/api/v1/cameras/import", content=body, headers={"content-type": "text/plain"}, timeout=30)
            return r.status_code, time.perf_counter() - t0
        except httpx.HTTPError as exc:
            return type(exc).__name__, time.perf_counter() - t0

    results = await asyncio.gather(*(one() for _ in range(IMPORTS)))
    rows.append(
        (
            f"{IMPORTS} imports of the largest YAML accepted ({len(body) // 1000} kB, {MAX_YAML_EVENTS // 1000}k nodes cap)",
            _statuses(Counter(s for s, _ in results)),
            f"max {_ms(max(t for _, t in results))}",
        )
    )


async def abandoned_reports(url: str, rows: list[Row]) -> None:
    async def one(i: int):
        async with httpx.AsyncClient(base_url=url, timeout=1.0) as c:
            try:
                r = await c.post("/api/v1/horizon/report", json={"beta_deg": 1.0 + i % 10})
                return r.status_code
            except httpx.TimeoutException:
                return "gave up at 1 s"

    results = await asyncio.gather(*(one(i) for i in range(ABANDONED)))
    rows.append((f"{ABANDONED} PDF reports, clients give up after 1 s", _statuses(Counter(results)), "—"))


async def load(client: httpx.AsyncClient, rows: list[Row]) -> None:
    deadline, budget = time.monotonic() + LOAD_SECONDS, [LOAD_MAX_REQUESTS]
    statuses: Counter = Counter()
    times: dict[str, list[float]] = {"200": [], "503": []}

    async def connection():
        while time.monotonic() < deadline and budget[0] > 0:
            budget[0] -= 1
            t0 = time.perf_counter()
            try:
                r = await client.post("/api/v1/horizon/analysis", json={}, timeout=30)
                statuses[r.status_code] += 1
                times.setdefault(str(r.status_code), []).append(time.perf_counter() - t0)
                if r.status_code == 503:
                    await asyncio.sleep(float(r.headers.get("retry-after", "1")) / 10)
            except httpx.HTTPError as exc:
                statuses[type(exc).__name__] += 1

    await asyncio.gather(*(connection() for _ in range(LOAD_CONNECTIONS)))
    shed = times.get("503") or [0.0]
    served = times.get("200") or [0.0]
    rows.append(
        (
            f"{LOAD_CONNECTIONS} connections on POST /api/v1/horizon/analysis for {LOAD_SECONDS:g} s",
            _statuses(statuses),
            f"200 p99 {_ms(_p99(served))}, 503 p99 {_ms(_p99(shed))}",
        )
    )


def _p99(values: list[float]) -> float:
    return statistics.quantiles(values, n=100)[98] if len(values) >= 2 else values[0]


async def storm(url: str, rows: list[Row]) -> None:
    limits = httpx.Limits(max_connections=LOAD_CONNECTIONS + 16, max_keepalive_connections=LOAD_CONNECTIONS + 16)
    async with httpx.AsyncClient(base_url=url, limits=limits) as client:
        await asyncio.wait_for(
            asyncio.gather(imports(client, rows), abandoned_reports(url, rows), load(client, rows)), timeout=90
        )
        t0 = time.perf_counter()
        r = await client.post("/api/v1/celestial/report", json={}, timeout=60)
        rows.append(("a small PDF report right after the abandoned ones", str(r.status_code), _ms(time.perf_counter() - t0)))


# --- issue 21: slow bodies, jobs across workers, heavy floods, uploads, costly JPEGs -------------------


async def _held_body(
    port: int, path: str, declared: int, first: bytes, every_s: float | None, hold_s: float
) -> tuple[str, float]:
    """A request that sends its headers and ``first``, then a byte every ``every_s`` (None: nothing);
    what came back and when."""
    t0 = time.perf_counter()
    reader, writer = await asyncio.open_connection(HOST, port)
    writer.write(
        (f"POST {path} HTTP/1.1\r\nHost: {HOST}\r\nContent-Type: application/json\r\nContent-Length: {declared}\r\n\r\n").encode()
        + first
    )
    await writer.drain()

    async def trickle():
        while every_s is not None:
            await asyncio.sleep(every_s)
            writer.write(b" ")
            await writer.drain()

    dripping = asyncio.create_task(trickle())
    try:
        status = (await asyncio.wait_for(reader.readline(), timeout=hold_s)).decode().split(" ", 2)[1]
    except (TimeoutError, IndexError, ConnectionError):
        status = "no answer"
    finally:
        dripping.cancel()
        writer.close()
    return status, time.perf_counter() - t0


async def _victims(client: httpx.AsyncClient, until: float, requests: list[tuple[str, str, dict]]) -> Counter:
    statuses: Counter = Counter()
    while time.monotonic() < until:
        for method, path, kwargs in requests:
            try:
                r = await client.request(method, path, timeout=30, **kwargs)
                statuses[f"{path.split('?')[0]} {r.status_code}"] += 1
            except httpx.HTTPError as exc:
                statuses[f"{path.split('?')[0]} {type(exc).__name__}"] += 1
        await asyncio.sleep(0.05)
    return statuses


async def slow_bodies(url: str, rows: list[Row]) -> None:
    port = int(url.rsplit(":", 1)[1])
    hold = 20.0
    idle = [_held_body(port, "/api/v1/horizon/analysis", 100, b"{", None, hold) for _ in range(IDLE_SOCKETS)]
    idle_pdf = [_held_body(port, "/api/v1/horizon/report", 100, b"{", None, hold) for _ in range(IDLE_SOCKETS)]
    slow_photo = [_held_body(port, "/lab/photo", 1_000_000, b"-", 1.0, hold) for _ in range(4)]
    async with httpx.AsyncClient(base_url=url) as client:
        await asyncio.sleep(0)
        held = asyncio.gather(*idle, *idle_pdf, *slow_photo)
        await asyncio.sleep(1.0)
        victims = await _victims(
            client,
            time.monotonic() + 6.0,
            [("POST", "/api/v1/horizon/analysis", {"json": {"beta_deg": 3.0}}), ("GET", "/horizon?beta_deg=4", {})],
        )
        answers = await held
        pdf = await client.post("/api/v1/celestial/report", json={}, timeout=60)
    for label, part in (
        (f"{IDLE_SOCKETS} idle bodies on the analysis (headers and 1 byte)", answers[:IDLE_SOCKETS]),
        (f"{IDLE_SOCKETS} idle bodies on /api/v1/horizon/report", answers[IDLE_SOCKETS : 2 * IDLE_SOCKETS]),
        ("4 photo bodies at 1 byte/s", answers[2 * IDLE_SOCKETS :]),
    ):
        rows.append(
            (
                label,
                _statuses(Counter(s for s, _ in part)),
                f"answered after {min(t for _, t in part):.1f}-{max(t for _, t in part):.1f} s",
            )
        )
    rows.append(("analyses and pages meanwhile", _statuses(victims), "—"))
    rows.append(("a PDF report meanwhile", str(pdf.status_code), "—"))


async def jobs_across_workers(url: str, rows: list[Row]) -> None:
    plan = {"scale": 0.1, "n": 1500, "seed": int(time.time()) % 100_000}
    async with httpx.AsyncClient(base_url=url, timeout=30) as creator:
        started = await creator.post("/api/v1/lab/jobs", json=plan)
        job = started.json()
        job_id, token = job.get("id"), job.get("cancel_token")
        polls: Counter = Counter()
        for _ in range(20):
            async with httpx.AsyncClient(base_url=url, timeout=30) as fresh:  # a new connection: either worker
                polls[(await fresh.get(f"/api/v1/lab/jobs/{job_id}")).status_code] += 1
        async with httpx.AsyncClient(base_url=url, timeout=30, headers={"x-forwarded-for": "198.51.100.7"}) as joiner:
            joined = (await joiner.post("/api/v1/lab/jobs", json=plan)).json()
            refused = await joiner.delete(f"/api/v1/lab/jobs/{job_id}")
        async with httpx.AsyncClient(base_url=url, timeout=30) as fresh:
            cancel = await fresh.delete(f"/api/v1/lab/jobs/{job_id}", headers={"x-job-token": token or ""})
        deadline = time.monotonic() + 60
        status = cancel.json().get("status")
        while status not in ("cancelled", "done", "failed") and time.monotonic() < deadline:
            await asyncio.sleep(0.5)
            status = (await creator.get(f"/api/v1/lab/jobs/{job_id}")).json().get("status")
    rows.append(("a lab job: 20 polls, each a fresh connection", _statuses(polls), f"job {started.status_code}"))
    rows.append(
        (
            "the same plan from another address, then its DELETE",
            f"joined the same job: {joined.get('id') == job_id}, "
            f"token: {joined.get('cancel_token') is not None}; DELETE {refused.status_code}",
            "—",
        )
    )
    rows.append(("the creator's DELETE with its token, on a fresh connection", f"{cancel.status_code}, then {status}", "—"))


def _forwarded(i: int) -> dict:
    return {"x-forwarded-for": f"203.0.113.{i + 1}"}


async def heavy_flood(url: str, rows: list[Row], label: str, request) -> None:
    """FLOOD_CLIENTS clients, each its own address, loop on ``request(client, i, k)`` while a victim runs its analysis."""
    until = time.monotonic() + FLOOD_SECONDS
    flood: Counter = Counter()

    async def attacker(i: int):
        k = 0
        async with httpx.AsyncClient(base_url=url, headers=_forwarded(i), timeout=60) as c:
            while time.monotonic() < until:
                k += 1
                try:
                    r = await request(c, i, k)
                    flood[r.status_code] += 1
                    if r.status_code in (429, 503):
                        await asyncio.sleep(float(r.headers.get("retry-after", "1")) / 4)
                except httpx.HTTPError as exc:
                    flood[type(exc).__name__] += 1

    async with httpx.AsyncClient(base_url=url, headers={"x-forwarded-for": "192.0.2.1"}) as victim:
        attackers = asyncio.gather(*(attacker(i) for i in range(FLOOD_CLIENTS)))
        await asyncio.sleep(0.5)
        hit = await _victims(victim, until, [("POST", "/api/v1/horizon/analysis", {"json": {"beta_deg": 5.0}})])
        await attackers
    rows.append((f"{FLOOD_CLIENTS} clients flooding {label} for {FLOOD_SECONDS:g} s", _statuses(flood), "—"))
    rows.append(("  a victim's horizon analysis meanwhile", _statuses(hit), "—"))


def normal_photo() -> bytes:
    """A JPEG of the FC220 at 10 m (800 x 600 px), as the lab renders it."""
    plan = LabPlan(
        camera=PinholeCamera("DJI FC220", 6.16, 4.62, 4000, 3000, 5.0),
        height_m=10.0,
        roll_deg=3.0,
        pitch_deg=1.0,
        scale=0.2,
        jpeg_quality=90,
        wave_height_m=0.5,
    )
    return render(plan, seed=8).jpeg


def many_scan_jpeg(scans: int = 12_000) -> bytes:
    """A 12 MP progressive JPEG with ``scans`` empty refinement scans: a minute of decoding, unscreened."""
    image = np.zeros((3000, 4000, 3), np.uint8)
    image[:1500], image[1500:] = 200, 60
    data = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_PROGRESSIVE, 1])[1].tobytes()
    last = data.rfind(b"\xff\xda")
    scan = data[last : last + 2 + int.from_bytes(data[last + 2 : last + 4], "big")]
    return data[:-2] + scan * scans + b"\xff\xd9"


async def _photo(client: httpx.AsyncClient, data: bytes, path: str = "/api/v1/horizon/measure") -> tuple[int | str, float]:
    t0 = time.perf_counter()
    try:
        r = await client.post(
            path, files={"file": ("p.jpg", data, "image/jpeg")}, data={"camera": "dji-fc220", "height_m": "10"}, timeout=120
        )
        return r.status_code, time.perf_counter() - t0
    except httpx.HTTPError as exc:
        return type(exc).__name__, time.perf_counter() - t0


async def photos(url: str, rows: list[Row], prober: "Prober") -> None:
    photo, bomb = normal_photo(), many_scan_jpeg()
    async with httpx.AsyncClient(base_url=url, headers={"x-forwarded-for": "192.0.2.2"}) as client:
        started = time.time()
        usual = [await _photo(client, photo) for _ in range(3)]
        rows.append(
            (
                f"a normal photo (800 x 600 px), alone ({len(photo) // 1000} kB)",
                _statuses(Counter(s for s, _ in usual)),
                f"median {_ms(statistics.median(t for _, t in usual))}",
            )
        )
        prober.phase(rows, started)
        started = time.time()

        async def bomber(i: int):
            async with httpx.AsyncClient(base_url=url, headers=_forwarded(40 + i)) as c:
                return await _photo(c, bomb)

        bombs = asyncio.gather(*(bomber(i) for i in range(MANY_SCAN_FILES)))
        await asyncio.sleep(0.2)
        during = [await _photo(client, photo) for _ in range(3)]
        answered = await bombs
        rows.append(
            (
                f"{MANY_SCAN_FILES} JPEGs of 12 000 empty scans ({len(bomb) // 1000} kB each)",
                _statuses(Counter(s for s, _ in answered)),
                f"max {_ms(max(t for _, t in answered))}",
            )
        )
        rows.append(
            (
                "  the normal photo meanwhile",
                _statuses(Counter(s for s, _ in during)),
                f"median {_ms(statistics.median(t for _, t in during))}",
            )
        )
        prober.phase(rows, started)
        started = time.time()
        junk = b"\x89PNG\r\n\x1a\n" + os.urandom(1 << 20) * (UPLOAD_BYTES // (1 << 20) - 1)

        async def upload(i: int):
            async with httpx.AsyncClient(base_url=url, headers=_forwarded(60 + i // 2)) as c:
                return await _photo(c, junk, "/lab/photo" if i % 2 else "/api/v1/horizon/measure")

        answered = await asyncio.gather(*(upload(i) for i in range(UPLOADS)))
        rows.append(
            (
                f"{UPLOADS} uploads of {UPLOAD_BYTES // 2**20} MB (photo routes, 8 addresses)",
                _statuses(Counter(s for s, _ in answered)),
                f"max {_ms(max(t for _, t in answered))}",
            )
        )
        prober.phase(rows, started)


async def floods(url: str, rows: list[Row], prober: "Prober") -> None:
    base = int(time.time()) % 100_000

    async def lab_run(c, i, k):
        return await c.post("/api/v1/lab/analysis", json={"scale": 0.1, "n": 50, "seed": base + 1000 * i + k})

    async def overlay(c, i, k):
        return await c.get(f"/lab/overlay.png?n=2&scale=1&seed={base + 1000 * i + k}")

    for label, request in (
        ("POST /api/v1/lab/analysis (50 images each, new seeds)", lab_run),
        ("GET /lab/overlay.png (12 MP each, new seeds)", overlay),
    ):
        started = time.time()
        await heavy_flood(url, rows, label, request)
        prober.phase(rows, started)


# --- each refused request once -------------------------------------------------------------------


def refused_cases() -> list[tuple[str, str, str, dict]]:
    huge_int = b"1" * 5000
    return [
        (
            "import over the YAML cap",
            "POST",
            "/api/v1/cameras/import",
            {"content": K + b"#" + b"x" * MAX_BYTES_BY_SYNTAX["yaml"], "headers": {"content-type": "text/plain"}},
        ),
        (
            "import nested 300 deep",
            "POST",
            "/api/v1/cameras/import",
            {
                "content": K + b"x: [" + b", ".join([b"[" * 300 + b"]" * 300] * 100) + b"]\n",
                "headers": {"content-type": "text/plain"},
            },
        ),
        (
            "import of too many YAML nodes",
            "POST",
            "/api/v1/cameras/import",
            {"content": K + b"p:\n" + b"- 1\n" * (MAX_YAML_EVENTS + 10), "headers": {"content-type": "text/plain"}},
        ),
        (
            "QGC imageWidth of 5000 digits",
            "POST",
            "/api/v1/cameras/import",
            {
                "content": b'{"SensorWidth": 6.16, "SensorHeight": 4.62, "ImageWidth": '
                + huge_int
                + b', "ImageHeight": 3000, "FocalLength": 5}',
                "headers": {"content-type": "text/plain"},
            },
        ),
        (
            "ROS image_width of 5000 digits",
            "POST",
            "/api/v1/cameras/import",
            {
                "content": b"image_width: "
                + huge_int
                + b"\nimage_height: 480\ncamera_name: c\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n",
                "headers": {"content-type": "text/plain"},
            },
        ),
        (
            "ROS fx = 1.7e308",
            "POST",
            "/api/v1/cameras/import?pixel_size_um=3",
            {
                "content": (
                    b"image_width: 640\nimage_height: 480\ncamera_name: c\nK: [1.7e308, 0, 320, 0, 1.7e308, 240, 0, 0, 1]\n"
                ),
                "headers": {"content-type": "text/plain"},
            },
        ),
        ("Host: evil.example on a page", "GET", "/horizon", {"headers": {"host": "evil.example"}}),
        (
            "Host: evil.example on a PDF report",
            "POST",
            "/api/v1/horizon/report",
            {"json": {}, "headers": {"host": "evil.example"}},
        ),
        ("heading_deg = 1e-310", "POST", "/api/v1/bearing/analysis", {"json": {"heading_deg": 1e-310}}),
        ("GET /docs (Swagger UI, same CSP)", "GET", "/docs", {}),
        (
            "JSON import body of 64 kB of [",
            "POST",
            "/api/v1/cameras/import",
            {"content": b"[" * 65_000, "headers": {"content-type": "application/json"}},
        ),
    ]


async def declared_body(port: int, size: int) -> Row:
    """A request that declares a 60 MB body and sends 13 bytes of it: the answer must not wait for the rest."""
    t0 = time.perf_counter()
    reader, writer = await asyncio.open_connection(HOST, port)
    head = f"POST /api/v1/compare HTTP/1.1\r\nHost: {HOST}\r\nContent-Type: application/json\r\nContent-Length: {size}\r\n\r\n"
    writer.write(head.encode() + b'{"cameras": [')
    await writer.drain()
    try:
        status = (await asyncio.wait_for(reader.readline(), timeout=10)).decode().strip()
    except TimeoutError:
        status = "no answer within 10 s"
    writer.close()
    return (f"{size // 1_000_000} MB body declared on /api/v1/compare (13 bytes sent)", status, _ms(time.perf_counter() - t0))


async def refusals(url: str, rows: list[Row]) -> None:
    rows.append(await declared_body(int(url.rsplit(":", 1)[1]), 60_000_000))
    async with httpx.AsyncClient(base_url=url, timeout=30) as client:
        for label, method, path, kwargs in refused_cases():
            t0 = time.perf_counter()
            try:
                r = await client.request(method, path, **kwargs)
                detail = r.json().get("detail") if r.headers.get("content-type", "").startswith("application/json") else None
                where = ""
                if isinstance(detail, list) and detail:
                    where = " " + (".".join(map(str, detail[0]["loc"][1:])) or "") + ": " + detail[0]["msg"][:60]
                csp = "" if "content-security-policy" in r.headers else " (no CSP!)"
                answer = f"{r.status_code}{where}{csp}"
            except httpx.HTTPError as exc:
                answer = f"connection: {type(exc).__name__}"
            rows.append((label, answer, _ms(time.perf_counter() - t0)))

        # the PDF queue: 4 pages and 8 waiting per worker; the rest is refused at once
        async def report():
            t0 = time.perf_counter()
            r = await client.post("/api/v1/bearing/report", json={}, timeout=90)
            return r.status_code, r.headers.get("retry-after"), time.perf_counter() - t0

        results = await asyncio.gather(*(report() for _ in range(36)))  # one address: its share of 2 per worker, then 429
        by_retry: dict[str, list[float]] = {}
        for status, retry, took in results:
            if status == 503:
                by_retry.setdefault(retry or "none", []).append(took)
        timing = "; ".join(f"Retry-After {k}: {len(v)} within {_ms(max(v))}" for k, v in sorted(by_retry.items()))
        rows.append(
            (
                "36 PDF reports at once (4 printing + 4 waiting per worker)",
                _statuses(Counter(s for s, _, _ in results)),
                timing or "—",
            )
        )


# --- memory and shutdown ------------------------------------------------------------------------------


def _children() -> dict[int, list[int]]:
    tree: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                ppid = int(Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            tree.setdefault(ppid, []).append(int(entry))
    return tree


def _descendants(pid: int, tree: dict[int, list[int]]) -> list[int]:
    out, stack = [], [pid]
    while stack:
        p = stack.pop()
        out.append(p)
        stack.extend(tree.get(p, []))
    return out


def _pss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/smaps_rollup").read_text().splitlines():
            if line.startswith("Pss:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return 0.0


def _command(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/comm").read_text()
    except OSError:  # the process has just ended
        return ""


def memory_rows(server: subprocess.Popen) -> list[Row]:
    tree = _children()
    rows = []
    for worker in tree.get(server.pid, []):
        procs = _descendants(worker, tree)
        chromium = [p for p in procs if p != worker and "chrom" in _command(p)]
        if not chromium:
            continue  # multiprocessing's helper (every worker here has printed reports)
        rows.append(
            (
                f"memory of worker {worker} (PSS)",
                f"Python {_pss_mb(worker):.0f} MB",
                f"Chromium {sum(_pss_mb(p) for p in chromium):.0f} MB in {len(chromium)} processes",
            )
        )
    return rows


async def shutdown_row(url: str, server: subprocess.Popen) -> Row:
    async with httpx.AsyncClient(base_url=url, timeout=60) as client:
        reports = [asyncio.create_task(client.post("/api/v1/horizon/report", json={"beta_deg": b})) for b in range(1, 9)]
        await asyncio.sleep(0.5)
        t0 = time.perf_counter()
        server.send_signal(signal.SIGTERM)
        while server.poll() is None and time.perf_counter() - t0 < 3 * GRACEFUL_S:
            await asyncio.sleep(0.05)
        took = time.perf_counter() - t0
        done = await asyncio.gather(*reports, return_exceptions=True)
    answered = Counter(r.status_code if isinstance(r, httpx.Response) else type(r).__name__ for r in done)
    return (
        f"SIGTERM with 8 reports in flight (--timeout-graceful-shutdown {GRACEFUL_S})",
        f"exit code {server.poll()}; reports: {_statuses(answered)}",
        f"exited after {took:.1f} s",
    )


def main() -> int:
    port = _free_port()
    url = f"http://{HOST}:{port}"
    data_dir = tempfile.TemporaryDirectory(prefix="optonav-abuse-")
    server = start_server(port, data_dir.name)
    rows: list[Row] = []
    prober = Prober(url)
    try:
        # warm both workers and their browsers: a connection each, since one kept alive stays with
        # the worker that accepted it and left the other's browser to start in the storm
        for _ in range(6):
            httpx.post(f"{url}/api/v1/celestial/report", json={}, timeout=60, headers={"connection": "close"})
        prober.start()
        for phase in (storm, slow_bodies, jobs_across_workers):
            started = time.time()
            asyncio.run(phase(url, rows))
            prober.phase(rows, started)
        asyncio.run(floods(url, rows, prober))
        asyncio.run(photos(url, rows, prober))
        started = time.time()
        asyncio.run(refusals(url, rows))
        prober.phase(rows, started)
        latencies = prober.finish(rows)
        load = os.getloadavg()
        rows.insert(
            0,
            (
                f"/healthz every {PROBE_EVERY_S * 1000:.0f} ms during all of the below ({len(latencies)} probes)",
                f"load average {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}",
                f"p50 {_ms(statistics.median(latencies))}, max {_ms(max(latencies))}",
                f"p99 {_ms(_p99(latencies))}",
            ),
        )
        rows += memory_rows(server)
        rows.append(asyncio.run(shutdown_row(url, server)))
    finally:
        if server.poll() is None:
            os.killpg(server.pid, signal.SIGKILL)
        if prober.process.is_alive():
            prober.process.kill()
        data_dir.cleanup()
    header = ("tried", "came back", "time", "/healthz during it")
    rows = [(*r, *([""] * (4 - len(r)))) for r in rows]
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(4)]
    for row in [header, tuple("-" * w for w in widths), *rows]:
        print(" | ".join(cell.ljust(w) for cell, w in zip(row, widths)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
