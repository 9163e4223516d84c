"""Runs one task per detector: in this process (1 worker), in local worker processes (default for > 1), or on a
Dask distributed cluster (`--scheduler ADDRESS`). Results come back in task order whatever finishes first, so the
outputs do not depend on the number of workers.

Local processes use the standard library's ProcessPoolExecutor (spawned, so no thread or random state is
inherited); Dask is Debian's python3-distributed. The shared inputs are sent once per worker, not once per task.
Local workers die with the process that started them (die_with_parent), also when it is killed with -9.
"""
import concurrent.futures
import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time
import uuid
from typing import Callable, Dict, List, Optional

from tqdm import tqdm

_SHARED = None
PR_SET_PDEATHSIG = 1   # <linux/prctl.h>


def _exit_when_orphaned(parent_pid: int, period: float = 1.0) -> None:
    """Fallback where prctl is missing: a daemon thread that ends the process once its parent is gone."""
    def watch():
        while os.getppid() == parent_pid:
            time.sleep(period)
        os._exit(1)
    threading.Thread(target=watch, name='parent-watch', daemon=True).start()


def die_with_parent(parent_pid: int) -> None:
    """Makes this (worker) process end when its parent does, however the parent ends (kill -9 included):
    ProcessPoolExecutor's workers otherwise block for ever reading the call queue of a parent that is gone,
    each holding the shared training data (~213 MB).

    Linux: prctl(PR_SET_PDEATHSIG, SIGKILL), the kernel's own mechanism (no polling, nothing to keep running).
    It fires when the *thread* that started the worker ends: run_tasks starts them inside its `with` block,
    so that thread outlives them. If the parent died before the prctl call, the parent pid has changed: exit
    at once. Elsewhere (or if prctl fails), a thread polls the parent pid once a second."""
    armed = False
    if sys.platform.startswith('linux'):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            armed = libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0
        except (OSError, AttributeError):
            armed = False
    if os.getppid() != parent_pid:
        os._exit(1)
    if not armed:
        _exit_when_orphaned(parent_pid)


def _init_worker(shared, parent_pid=None):
    global _SHARED
    if parent_pid is not None:
        die_with_parent(parent_pid)
    _SHARED = shared


def _run_with_shared(fn, spec):
    return fn(_SHARED, spec)


def run_tasks(fn: Callable, shared: Dict, specs: List[Dict], workers: int = 1, scheduler: Optional[str] = None,
              progress: bool = True, desc: str = 'tasks') -> List:
    """[fn(shared, spec) for spec in specs], computed as configured; raises the first task error."""
    bar = tqdm(total=len(specs), desc=desc, disable=not progress, unit='task', leave=False)
    try:
        if scheduler:
            return _run_dask(fn, shared, specs, scheduler, bar)
        if workers <= 1 or len(specs) <= 1:
            out = []
            for s in specs:
                out.append(fn(shared, s))
                bar.update(1)
            return out
        ctx = multiprocessing.get_context('spawn')
        with concurrent.futures.ProcessPoolExecutor(max_workers=min(workers, len(specs)), mp_context=ctx,
                                                    initializer=_init_worker, initargs=(shared, os.getpid())) as ex:
            futures = [ex.submit(_run_with_shared, fn, s) for s in specs]
            for _ in concurrent.futures.as_completed(futures):
                bar.update(1)
            return [f.result() for f in futures]
    finally:
        bar.close()


def _run_dask(fn, shared, specs, scheduler, bar):
    try:
        from distributed import Client, as_completed
    except ImportError as e:  # pragma: no cover - python3-distributed is a declared dependency
        raise RuntimeError(f'--scheduler needs dask distributed (python3-distributed): {e}') from None
    client = Client(scheduler, timeout='30s')
    try:
        # Every key of this run is its own: keys that repeat an earlier run's (the same shared data hashed alike, the
        # same detector and seed, and id(specs), which Python reuses) meet that run's futures on the scheduler while
        # they are being released, and the tasks never ran (a test submitting the same bank twice hung so). The
        # token names the run, not a random choice of the results.
        run = uuid.uuid4().hex[:12]
        shared_future = client.scatter(shared, broadcast=True, hash=False)
        futures = [client.submit(fn, shared_future, s, pure=False,
                                 key=f'detector-{s.get("detector_id", i)}-{s.get("seed", 0)}-{run}')
                   for i, s in enumerate(specs)]
        for _ in as_completed(futures):
            bar.update(1)
        return client.gather(futures)
    finally:
        client.close()
