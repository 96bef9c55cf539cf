"""Run independent points in parallel: a local process pool, or a Dask cluster.

`map_points(fn, items)` returns ``[fn(item) for item in items]`` in input
order, whatever the number of workers or the order of completion, so results
never depend on how the work was spread.  By default a local process pool
uses every core; with ``scheduler="tcp://host:port"`` (or a
`distributed.Client`) the same points run on a Dask distributed cluster.

Nothing is lost when a worker dies: a local pool that breaks (a worker killed)
is rebuilt and its unfinished points resubmitted, and Dask reschedules the
tasks of a lost worker (``retries``).  `on_result(k, result)` is called in the
main process as each point finishes (for journaling, `journal.Journal`), and points
listed in `done` are not computed again.  Progress goes to stderr.

Local workers never outlive the main process: each asks the kernel to kill it when its
parent dies (Linux ``PR_SET_PDEATHSIG``) and also polls its parent every
`PARENT_POLL_S` seconds, so a ``kill -9`` of the main process leaves no idle workers.
Workers ignore SIGINT; on Ctrl-C the main process kills them and returns at once, with
every finished point already passed to `on_result` (the journal).  At most
`IN_FLIGHT` × workers points are submitted at a time, so the bookkeeping stays small for
long sweeps.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from ..errors import InputError, NumericalError

#: How often one point may be resubmitted after its worker died.
RETRIES = 3

#: Seconds between a worker's checks that its parent is alive.
PARENT_POLL_S = 0.25

#: Points submitted per worker at a time.
IN_FLIGHT = 2

_PR_SET_PDEATHSIG = 1


def _worker_init(parent_pid: int):
    """Initializer of the local pool's workers: ignore SIGINT (the main process stops the
    pool), and exit when the parent dies."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    ppid = os.getppid()
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):
            pass  # the polling below still works

    def watch():
        while True:
            if os.getppid() != ppid or not _alive(parent_pid):
                os._exit(1)
            time.sleep(PARENT_POLL_S)

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _progress(total, desc, enabled, initial=0):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(
        total=total,
        initial=initial,
        desc=desc,
        file=sys.stderr,
        unit="pt",
        leave=False,
        disable=None,  # on a terminal only: piped or captured output stays clean
    )


def map_points(
    fn,
    items,
    *,
    workers: int | None = None,
    scheduler=None,
    progress: bool = True,
    desc: str = "sweep",
    connect_timeout: float = 10.0,
    on_result=None,
    done: dict | None = None,
):
    """[fn(i) for i in items], computed in parallel; input order is kept.

    Parameters
    ----------
    fn : a picklable top-level function.
    workers : local processes (default: all cores); 1 runs in this process.
    scheduler : a Dask scheduler address or `distributed.Client`; if given,
        the points run on that cluster instead of the local pool.
    connect_timeout : seconds to wait for the scheduler at an address.
    on_result : called as ``on_result(k, result)`` when point k finishes.
    done : {k: result} of points already finished (e.g. read back from a
        journal); they are returned as given and not computed.
    """
    items = list(items)
    results = [None] * len(items)
    done = dict(done or {})
    for k, r in done.items():
        results[k] = r
    todo = [k for k in range(len(items)) if k not in done]
    bar = _progress(len(items), desc, progress, initial=len(done))

    def finish(k, r):
        results[k] = r
        if on_result is not None:
            on_result(k, r)
        if bar:
            bar.update()

    try:
        if not todo:
            return results
        if scheduler is not None:
            _dask_map(fn, items, todo, scheduler, finish, connect_timeout)
            return results
        n = workers or os.cpu_count() or 1
        if not (isinstance(n, int) and n >= 1):
            raise InputError(
                f"workers must be an integer ≥ 1, got {workers!r}", parameter="workers"
            )
        if n == 1 or len(todo) == 1:
            for k in todo:
                finish(k, fn(items[k]))
            return results
        _pool_map(fn, items, todo, min(n, len(todo)), finish)
        return results
    finally:
        if bar:
            bar.close()


def _stop_pool(ex: ProcessPoolExecutor):
    """Kill the pool's workers and drop its queued points, without waiting for them."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    for p in procs:
        try:
            p.kill()
        except (OSError, AttributeError):
            pass
    ex.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        p.join(1.0)


def _fill(ex, fn, items, queue, futs, limit):
    """Submit the next points of `queue` until `limit` are in flight."""
    while len(futs) < limit:
        k = next(queue, None)
        if k is None:
            return
        futs[ex.submit(fn, items[k])] = k


def _pool_map(fn, items, todo, n, finish):
    """Local process pool; rebuilt, and its unfinished points resubmitted, if it breaks."""
    pending = list(todo)  # not yet finished, in input order
    tries = dict.fromkeys(todo, 0)
    while pending:
        lost = []
        finished = set()
        ex = ProcessPoolExecutor(
            max_workers=min(n, len(pending)),
            initializer=_worker_init,
            initargs=(os.getpid(),),
        )
        try:
            queue = iter(pending)
            futs = {}
            _fill(ex, fn, items, queue, futs, IN_FLIGHT * n)
            while futs:
                ready, _ = wait(futs, return_when=FIRST_COMPLETED)
                for fut in ready:
                    k = futs.pop(fut)
                    try:
                        r = fut.result()
                    except BrokenProcessPool:
                        lost.append(k)
                        continue
                    finish(k, r)
                    finished.add(k)
                if lost:
                    lost += list(futs.values())
                    break
                _fill(ex, fn, items, queue, futs, IN_FLIGHT * n)
        except BaseException:  # Ctrl-C (KeyboardInterrupt) or an error of fn: stop now
            _stop_pool(ex)
            raise
        if lost:
            _stop_pool(ex)
        else:
            ex.shutdown(wait=True)
        pending = [k for k in pending if k not in finished]
        for k in lost:
            tries[k] += 1
            if tries[k] > RETRIES:
                raise NumericalError(
                    f"point {k} ({items[k]!r}) lost its worker {RETRIES + 1} times; "
                    "the worker may run out of memory: try fewer workers"
                )


def _dask_map(fn, items, todo, scheduler, finish, timeout):
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError:
        raise InputError(
            "scheduler needs Dask: pip install 'demembrane[dask]'", parameter="scheduler"
        ) from None
    own = not isinstance(scheduler, Client)
    try:
        client = Client(scheduler, timeout=timeout) if own else scheduler
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(
            f"cannot reach the Dask scheduler {scheduler!r}: {exc}", parameter="scheduler"
        ) from None
    try:
        futs = client.map(fn, [items[k] for k in todo], pure=False, retries=RETRIES)
        index = {f.key: k for k, f in zip(todo, futs)}
        for fut in dask_completed(futs):
            finish(index[fut.key], fut.result())
    finally:
        if own:
            client.close()
