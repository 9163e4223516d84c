"""Runs one task per detector: in this process (1 worker), in local worker processes (default for > 1), or on a
Dask distributed cluster (`--scheduler ADDRESS`). Results come back in task order whatever finishes first, so the
outputs do not depend on the number of workers.

Local processes use the standard library's ProcessPoolExecutor (spawned, so no thread or random state is
inherited); Dask is Debian's python3-distributed. The shared inputs are sent once per worker, not once per task.
"""
import concurrent.futures
import multiprocessing
import uuid
from typing import Callable, Dict, List, Optional

from tqdm import tqdm

_SHARED = None


def _init_worker(shared):
    global _SHARED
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
                                                    initializer=_init_worker, initargs=(shared,)) as ex:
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
