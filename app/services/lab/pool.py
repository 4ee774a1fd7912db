"""The lab's process pool: started at a process's first Monte Carlo run and kept warm between runs.

Its processes are forked from the fork server (:mod:`app.services.child`, the lab imported), run
OpenCV on one thread each, keep their heap between images, and end with the process that started
the pool however it ends.
"""

import ctypes
import multiprocessing
import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor

import cv2

ORPHAN_POLL_S = 1.0
"""How often a pool process looks whether the process that started its pool still runs. [s]"""


def _running(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False
    except OSError:  # no /proc: whether the pid exists
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        return True


def _end_with(pid: int) -> None:
    while _running(pid):
        time.sleep(ORPHAN_POLL_S)
    os._exit(0)


POOL_MMAP_THRESHOLD_B = 32 << 20
"""A pool process takes arrays up to this size from its heap rather than from pages mapped for each: glibc's
own ceiling for its sliding threshold (DEFAULT_MMAP_THRESHOLD_MAX, 64-bit), set from the start. [B]"""
POOL_TRIM_THRESHOLD_B = 128 << 20
"""Free heap a pool process keeps for its next image rather than giving it back to the kernel: several
images' arrays at quarter scale (about 17 MB of fresh pages an image of the FC220 with glibc's defaults). [B]"""
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # glibc's malloc.h


def _keep_heap() -> None:
    """Tell glibc's malloc to keep the memory one image frees for the next. With its defaults a pool
    process gave its heap back after every image and the kernel zeroed fresh pages for the next:
    4 400 page faults an image of the FC220 at quarter scale, a third of its processor time."""
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):  # not glibc: its allocator as it is
        return
    mallopt(_M_MMAP_THRESHOLD, POOL_MMAP_THRESHOLD_B)
    mallopt(_M_TRIM_THRESHOLD, POOL_TRIM_THRESHOLD_B)


def _worker_init(owner_pid: int):
    # one process per core already; OpenCV's own threads would only compete
    cv2.setNumThreads(1)
    _keep_heap()
    # a kept pool's processes wait on a queue whose writing end they hold themselves, and each holds the
    # fork server open: a server ended by a signal (uvicorn re-raises SIGTERM after its shutdown, past
    # every exit handler) would leave them and the fork server behind for good
    threading.Thread(target=_end_with, args=(owner_pid,), name="lab-pool-owner-watch", daemon=True).start()


_POOLS: dict[tuple[int, int], ProcessPoolExecutor] = {}
_POOLS_LOCK = threading.Lock()


def warm_pool(workers: int) -> ProcessPoolExecutor:
    """This process's pool of ``workers`` processes, started at the first run and kept between runs.

    A pool started for every run cost each sweep point of a lab job its start and its tail (one worker
    idle while the other finishes the run's last chunk): a tenth of the job's time at 14 images a
    point. Its processes are forked from the fork server (:mod:`app.services.child`, the lab
    imported) and wait idle between runs; they end with this process, however it ends (within
    :data:`ORPHAN_POLL_S` of a kill).
    """
    key = (os.getpid(), workers)  # a forked process does not inherit its parent's pool
    with _POOLS_LOCK:
        pool = _POOLS.get(key)
        if pool is None:
            context = multiprocessing.get_context("forkserver")
            pool = _POOLS[key] = ProcessPoolExecutor(
                max_workers=workers, mp_context=context, initializer=_worker_init, initargs=(os.getpid(),)
            )
        return pool


def drop_pool(workers: int, pool: ProcessPoolExecutor) -> None:
    with _POOLS_LOCK:
        if _POOLS.get((os.getpid(), workers)) is pool:
            del _POOLS[(os.getpid(), workers)]
    pool.shutdown(wait=False, cancel_futures=True)
