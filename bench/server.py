"""A uvicorn of the app on a free loopback port, for benchmarks and the load test."""

import contextlib
import os
import socket
import subprocess
import sys
import tempfile
import time

import httpx

from app.settings import ROOT


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def running_server(workers: int = 1):
    """The server on a data folder of its own, emptied at the end: the lab's results are kept in the
    shared job database, so a server on the default folder would answer a bench's "new" lab plans from
    an earlier run's results."""
    data_dir = tempfile.TemporaryDirectory(prefix="optonav-bench-")
    port = free_port()
    cmd = [
        sys.executable,
        "-m",
        "uvicorn",
        "app.main:app",
        "--host",
        "127.0.0.1",
        "--port",
        str(port),
        "--log-level",
        "warning",
        "--no-access-log",
    ]
    if workers > 1:
        cmd += ["--workers", str(workers)]
    proc = subprocess.Popen(cmd, cwd=ROOT, env={**os.environ, "OPTONAV_DATA_DIR": data_dir.name})
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                if httpx.get(url + "/healthz", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError("uvicorn did not start")
            time.sleep(0.2)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
        data_dir.cleanup()
