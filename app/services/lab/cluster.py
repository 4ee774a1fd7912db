"""The lab's Monte Carlo on a Dask distributed cluster, when ``OPTONAV_DASK_SCHEDULER`` names one.

The run is embarrassingly parallel: image i is rendered from ``SeedSequence(seed).spawn(n)[i]``, and
:func:`app.services.lab.core._run_chunk` is a pure, picklable function of a chunk of seeds. Here
the chunks of every run of a batch (a lab job's plan and its sweep points) go to the cluster at once
with ``client.map`` (each plan scattered once), progress comes from
``as_completed``, a cancel (or the job's deadline) ``client.cancel``s what has not run, and the rows
are reduced to per-detector statistics exactly as the local pool does, so the same seed gives the
same numbers on one machine or many.

The cluster's workers must have the app installed at the same version (they unpickle its plan and
import its renderer and detectors), one thread per core (``dask worker tcp://host:8786 --nthreads 1
--nworkers auto``). One client per server process, opened at first use.
"""

import threading
import time
from collections.abc import Callable, Sequence

from app.models.horizon_detect import DETECTORS
from app.services.lab.core import MonteCarloResult, MonteCarloRun, _run_chunk, batch_results, checked_methods, run_chunks

_CLIENTS: dict[str, object] = {}
_LOCK = threading.Lock()
CONNECT_TIMEOUT_S = 10.0


def client_for(address: str):
    """The process's ``distributed.Client`` of the scheduler at ``address``, connected at first use."""
    from distributed import Client

    with _LOCK:
        client = _CLIENTS.get(address)
        if client is None or client.status in ("closed", "closing"):
            client = _CLIENTS[address] = Client(address, set_as_default=False, timeout=CONNECT_TIMEOUT_S)
        return client


def close_clients() -> None:
    """Close every client this process opened (at shutdown, and in tests)."""
    with _LOCK:
        for client in _CLIENTS.values():
            client.close()
        _CLIENTS.clear()


def monte_carlo_on_cluster(
    client,
    runs: Sequence[MonteCarloRun],
    seed: int = 0,
    methods: Sequence[str] = DETECTORS,
    progress: Callable[[int, int], None] | None = None,
    cancelled: Callable[[], bool] | None = None,
) -> list[MonteCarloResult]:
    """:func:`app.services.lab.core.monte_carlo_runs` with its chunks on the cluster of ``client``.

    Same parameters and the same :class:`MonteCarloResult` of each run (``workers``: the cluster's
    threads); ``cancelled`` is polled as each chunk comes back.
    """
    from distributed import as_completed

    methods = checked_methods(methods)
    chunks = run_chunks(runs, seed, 1)
    total = sum(run.n for run in runs)
    start = time.perf_counter()
    plans = [client.scatter(run.plan, broadcast=True) for run in runs]
    futures = client.map(
        _run_chunk,
        [plans[index] for index, _, _ in chunks],
        [methods] * len(chunks),
        [seeds for _, _, seeds in chunks],
        [runs[index].paired for index, _, _ in chunks],
        pure=False,
    )
    key_of = {f.key: (index, first) for (index, first, _), f in zip(chunks, futures)}
    rows: dict[tuple[int, int], list[dict]] = {}
    stop = False
    try:
        for future in as_completed(futures, loop=client.loop):
            rows[key_of[future.key]] = future.result()
            if progress is not None:
                progress(sum(len(r) for r in rows.values()), total)
            if cancelled is not None and cancelled():
                stop = len(rows) < len(futures)
                break
    finally:
        client.cancel([f for f in futures if not f.done()])
    return batch_results(runs, methods, rows, seed, sum(client.nthreads().values()), stop, start)
