"""The explorer's fast path in a child process: a slow solve never blocks the server.

Most snapshots take 30–40 ms, but a load far beyond the critical state makes the library
follow the path to prove that no equilibrium exists, which can take seconds (measured:
17 s at Φ = 5 kV for vhb4905 on a loaded machine).  So each page sends its snapshots to
a worker process (`FastSolver`): the server's event loop only sends the entries and
receives the pickled `Snapshot` (~0.2 MB, < 1 ms each way).  Requests coalesce: while the
worker is busy only the newest waiting request is kept; a worker still busy on a stale
request after `STALE_S` is killed and replaced, and one busy longer than `LIMIT_S` on the
current request is killed and the request refused with a message, so no computation is
left running for inputs the page no longer shows.

Workers are forked from a fork server that has imported and warmed the solvers once
(`explore.warm`), so a replacement starts in tens of milliseconds, compiled kernels
loaded.  Thread-safe; results are delivered to `on_result(seq, snapshot)` from a reader
thread (the page passes them to its document's next tick).
"""

from __future__ import annotations

import multiprocessing
import threading
import time

#: A worker busy on a request older than the newest for this long is killed, s.
STALE_S = 0.3
#: The most seconds one snapshot may take before it is stopped and refused.
LIMIT_S = 20.0
#: How often the watchdog looks at the worker, s.
WATCH_S = 0.05

_CONTEXT = None


def context():
    """The fork-server context whose server has preloaded `explore.warm`."""
    global _CONTEXT
    if _CONTEXT is None:
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(["demembrane.explore.warm"])
        _CONTEXT = ctx
    return _CONTEXT


def _work(conn) -> None:
    """The worker's loop: (seq, name, entries) in, (seq, Snapshot) out."""
    from .snapshot import take_entries

    while True:
        try:
            seq, name, entries = conn.recv()
        except (EOFError, OSError):
            return
        conn.send((seq, take_entries(name, entries)))


class FastSolver:
    """One page's worker process and its queue of one."""

    def __init__(self, on_result):
        self.on_result = on_result
        self._lock = threading.RLock()
        self._proc = self._conn = None
        self._busy = None  # (seq, started) of the request the worker is on
        self._pending = None  # the newest request waiting: (seq, name, entries)
        self._latest = 0
        self._closed = False
        self._start_worker()
        self._watch = threading.Thread(target=self._watchdog, daemon=True)
        self._watch.start()

    # ---- requests ------------------------------------------------------------------
    def submit(self, seq: int, name: str, entries: dict) -> None:
        """Ask for the snapshot of `entries` (a case's entries); the result of the newest
        request reaches `on_result`, older ones may be dropped."""
        with self._lock:
            self._latest = seq
            request = (seq, name, entries)
            if self._busy is None:
                self._send(request)
            else:
                self._pending = request

    def _send(self, request) -> None:
        self._busy = (request[0], time.monotonic())
        try:
            self._conn.send(request)
        except (OSError, ValueError):  # the worker died: a new one takes the request
            self._restart()
            self._busy = (request[0], time.monotonic())
            self._conn.send(request)

    # ---- worker --------------------------------------------------------------------
    def _start_worker(self) -> None:
        ctx = context()
        parent, child = ctx.Pipe()
        proc = ctx.Process(target=_work, args=(child,), daemon=True)
        proc.start()
        child.close()
        self._proc, self._conn = proc, parent
        threading.Thread(target=self._read, args=(parent,), daemon=True).start()

    def _stop_worker(self) -> None:
        proc, conn = self._proc, self._conn
        if proc is None:
            return
        proc.kill()
        proc.join(timeout=5)
        conn.close()
        self._proc = self._conn = None

    def _restart(self) -> None:
        self._stop_worker()
        self._busy = None
        if not self._closed:
            self._start_worker()

    def _read(self, conn) -> None:
        while True:
            try:
                seq, shot = conn.recv()
            except (EOFError, OSError, TypeError):
                return  # killed or closed
            with self._lock:
                if conn is not self._conn:
                    return
                self._busy = None
                if self._pending is not None:
                    request, self._pending = self._pending, None
                    self._send(request)
                current = seq == self._latest
            if current:
                self.on_result(seq, shot)

    def _watchdog(self) -> None:
        while not self._closed:
            time.sleep(WATCH_S)
            refused = None
            with self._lock:
                if self._busy is None:
                    continue
                seq, started = self._busy
                busy = time.monotonic() - started
                if seq != self._latest and busy > STALE_S:
                    request, self._pending = self._pending, None
                    self._restart()
                    if request is not None:
                        self._send(request)
                elif seq == self._latest and busy > LIMIT_S:
                    self._restart()
                    refused = seq
            if refused is not None:
                self.on_result(refused, None)

    @property
    def pid(self) -> int | None:
        return None if self._proc is None else self._proc.pid

    def close(self) -> None:
        """Stop the worker (the page's session ended)."""
        with self._lock:
            self._closed = True
            self._pending = None
            self._stop_worker()
