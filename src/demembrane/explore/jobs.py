"""Background jobs of the explorer: the heavier views run as `demembrane` child processes.

Each view of `VIEWS` (``margins``, ``curve``, ``sweep``, ``chart``, ``path``; their command
lines and options in `explore.job_commands`) is one or two real CLI commands,
``python -m demembrane COMMAND --case DIR/<name>.toml … --json``, run in a fresh temporary
folder DIR that also receives the command's figure (``figure.png``) and
dataset (``data.nc``) where the command writes them.  The CLI validates the inputs, gives its
one-line errors (``demembrane: error: …``, kept as `Job.message`) and draws its tqdm bars,
from which `Job.progress` is read.  The project's bars show only where stderr is a terminal
(tqdm's ``disable=None``), so the child's stderr is a pseudo-terminal (`pty`) that a runner
thread reads; without `pty` (not POSIX) the job runs the same, its progress None.

A `Job` is started in its own session (process group), so `Job.cancel` ends the command and
every worker it started (SIGTERM, then SIGKILL after 1 s) and reaps it; a job that runs past
`WALL_LIMIT_S` is stopped the same way and fails with a message.  A `Slot` holds at most one
job of a view for one browser session; `cancel_all` cancels (or closes) the jobs of a set of
slots.  Everything here is safe to call from any thread; the page polls `Job.state`,
`Job.progress` and `Job.message` from a periodic callback.  Standard library only (no Panel,
no numerics): the explorer's page process never imports the solvers for these views.
"""

from __future__ import annotations

import atexit
import codecs
import json
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import weakref

from .job_commands import VIEWS, Refused, Step

#: The most seconds one job may run before it is stopped (and fails with a message).
WALL_LIMIT_S = 300.0
#: Seconds between SIGTERM and SIGKILL when a job is cancelled.
KILL_GRACE_S = 1.0

_ERROR = "demembrane: error: "
_ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")
#: A tqdm bar: ``desc: 45%|████ | 9/20 [00:01<00:02, …]`` (the count, not the rounded %).
_BAR = re.compile(r"^(?P<desc>.*?)\s*\d{1,3}%\|.*?\|\s*(?P<n>\d+)/(?P<total>\d+)")
_LIVE: weakref.WeakSet = weakref.WeakSet()  # jobs not yet closed, ended at interpreter exit


def parse_bar(segment: str) -> tuple[str, float] | None:
    """``(stage, fraction)`` of one tqdm update such as ``path: points:  56%|██ | 19/34 […]``
    (the stage is the last ``: ``-separated word of the bar's description), or None."""
    m = _BAR.match(_ANSI.sub("", segment).strip())
    if m is None or int(m["total"]) <= 0:
        return None
    stage = m["desc"].rstrip(": ").rpartition(": ")[2].strip()
    return stage, min(1.0, int(m["n"]) / int(m["total"]))


def _safe_name(name: str) -> str:
    return name if re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}", name or "") else "case"


def _exited(pid: int) -> bool:
    """Whether the child `pid` has ended, without reaping it (its group stays reserved)."""
    try:
        return os.waitid(os.P_PID, pid, os.WEXITED | os.WNOWAIT | os.WNOHANG) is not None
    except ChildProcessError:
        return True


def _signal_group(pgid: int, sig) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _end(proc: subprocess.Popen) -> None:
    """End `proc` and its process group: SIGTERM, SIGKILL after `KILL_GRACE_S`, reaped."""
    if proc.returncode is None:
        _signal_group(proc.pid, signal.SIGTERM)
        deadline = time.monotonic() + KILL_GRACE_S
        while not _exited(proc.pid) and time.monotonic() < deadline:
            time.sleep(0.02)
        _signal_group(proc.pid, signal.SIGKILL)  # workers too; the leader is not reaped yet
    proc.wait()


#: The niceness of a job's processes (its workers inherit it): the page's own solves and
#: the server come first on a machine of few cores.
NICENESS = 10


def _lower_priority(pid: int) -> None:
    """Run `pid` (and what it starts later) at `NICENESS`, where the OS allows."""
    try:
        os.setpriority(os.PRIO_PROCESS, pid, NICENESS)
    except (AttributeError, OSError):
        pass


def _open_stderr():
    """(read fd, child's stderr fd): a pseudo-terminal 120 columns wide where `pty` exists
    (the CLI's bars show on a terminal only), else a pipe."""
    try:
        import fcntl
        import pty
        import struct
        import termios

        master, slave = pty.openpty()
        fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 120, 0, 0))
        return master, slave
    except (ImportError, OSError):
        return os.pipe()


class Job:
    """One background run of a view (see the module's docstring); start with `Job.start`.

    `state` is ``"running"``, ``"done"``, ``"failed"`` or ``"cancelled"``; `progress` a
    fraction 0…1 (1 when done), None while unknown; `message` the CLI's one-line error when
    failed (the text after ``demembrane: error: ``), else a short status; `result` the parsed
    ``--json`` output when done (for ``margins``: ``{"critical_pressure": Pa,
    "critical_voltage": V, "pressure": <critical --find pressure>, "voltage": <… voltage>}``);
    `files` the outputs written so far (``"png"``, ``"nc"``, ``"json"``); `warnings` the
    CLI's ``warning:`` lines; `elapsed` seconds since the start (to the end once ended)."""

    def __init__(self, view: str, steps: list[Step], folder: str, limit_s: float):
        self.view, self.folder, self.limit_s = view, folder, limit_s
        self._steps, self._lock = steps, threading.Lock()
        self._state, self._message, self._progress = "running", "starting", None
        self._result, self._warnings, self._outputs, self._parts = None, [], {}, {}
        self._error = None
        self._proc, self._closed, self._t0, self._t1 = None, False, time.monotonic(), None
        self._thread = threading.Thread(target=self._run, name=f"explore-{view}", daemon=True)
        weakref.finalize(self, shutil.rmtree, folder, True)

    @classmethod
    def start(
        cls,
        view: str,
        case_toml: str,
        options: dict | None = None,
        *,
        name: str = "case",
        limit_s: float = WALL_LIMIT_S,
    ) -> Job:
        """Write `case_toml` as ``<name>.toml`` (the case's name in the CLI's messages) into
        a fresh temporary folder and start `view` (a key of `VIEWS`) on it in the
        background.  `options` are the view's (unknown ones raise ValueError); options with
        which it cannot run give a job that has already failed with a message."""
        if view not in VIEWS:
            raise ValueError(f"no explorer view {view!r}; one of {', '.join(VIEWS)}")
        options = dict(options or {})
        unknown = set(options) - VIEWS[view].options
        if unknown:
            raise ValueError(f"options {sorted(unknown)} do not apply to the {view} view")
        folder = tempfile.mkdtemp(prefix=f"demembrane-explore-{view}-")
        case = os.path.join(folder, f"{_safe_name(name)}.toml")
        with open(case, "w", encoding="utf-8") as fh:
            fh.write(case_toml)
        try:
            steps = VIEWS[view].build(case, folder, options)
        except Refused as exc:
            job = cls(view, [], folder, limit_s)
            job._settle("failed", str(exc))
            return job
        except Exception:
            shutil.rmtree(folder, ignore_errors=True)
            raise
        job = cls(view, steps, folder, limit_s)
        _LIVE.add(job)
        job._thread.start()
        return job

    def _get(self, name):
        with self._lock:
            return getattr(self, name)

    state = property(lambda self: self._get("_state"), doc="running, done, failed or cancelled")
    progress = property(lambda self: self._get("_progress"), doc="fraction 0…1, or None")
    message = property(lambda self: self._get("_message"), doc="the error, or a status")
    result = property(lambda self: self._get("_result"), doc="the parsed JSON when done")
    warnings = property(lambda self: list(self._get("_warnings")), doc="warning: lines")
    files = property(lambda self: dict(self._get("_outputs")), doc="outputs: png, nc, json")

    @property
    def pid(self) -> int | None:
        """The running command's process id (its process group's id), None between runs."""
        with self._lock:
            p = self._proc
            return p.pid if p is not None and p.returncode is None else None

    @property
    def elapsed(self) -> float:
        with self._lock:
            return (self._t1 or time.monotonic()) - self._t0

    def _settle(self, state: str, message: str) -> bool:
        """Move a running job to `state` (once); False if it had already ended."""
        with self._lock:
            if self._state != "running":
                return False
            self._state, self._message, self._t1 = state, message, time.monotonic()
            if state == "done":
                self._progress = 1.0
            return True

    def cancel(self) -> None:
        """Stop the job and every process it started, and reap them (idempotent)."""
        self._settle("cancelled", "cancelled")  # first: the runner then ignores the exit
        with self._lock:
            proc = self._proc
        if proc is not None:
            _end(proc)
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(KILL_GRACE_S + 1)

    def close(self) -> None:
        """Cancel the job and delete its folder (its files with it)."""
        self.cancel()
        with self._lock:
            self._closed, self._outputs = True, {}
        shutil.rmtree(self.folder, ignore_errors=True)
        _LIVE.discard(self)

    def __repr__(self):
        return f"<explore Job {self.view} {self.state} {self.message!r}>"

    def _run(self) -> None:
        try:
            for i, step in enumerate(self._steps):
                rc = self._one(i, step)
                if rc is None:
                    return  # cancelled or stopped
                if rc != 0:
                    self._settle("failed", self._error or f"{step.name}: exit status {rc}")
                    return
                self._collect(i, step)
            self._finish()
        except Exception as exc:  # an OS failure or a bug: the job fails, the page lives
            self._settle("failed", f"the {self.view} job failed: {type(exc).__name__}: {exc}")

    def _one(self, i: int, step: Step) -> int | None:
        """Run step `i`: the return code, or None if the job was stopped meanwhile."""
        read_fd, child_fd = _open_stderr()
        out = open(os.path.join(self.folder, f"{step.name}.json"), "wb")
        try:
            with self._lock:
                if self._state != "running":
                    return None
                self._message, self._error = f"running {step.name}", None
                self._proc = subprocess.Popen(
                    [sys.executable, "-m", "demembrane", *step.args],
                    stdin=subprocess.DEVNULL,
                    stdout=out,
                    stderr=child_fd,
                    cwd=self.folder,
                    env={**os.environ, "MPLBACKEND": "Agg"},
                    start_new_session=True,  # its own process group, for cancel
                )
                _lower_priority(self._proc.pid)
            os.close(child_fd)
            child_fd = None
            self._pump(read_fd, i)
            rc = self._proc.wait()
        finally:
            out.close()
            os.close(read_fd)
            if child_fd is not None:
                os.close(child_fd)
        with self._lock:
            return rc if self._state == "running" else None

    def _pump(self, fd: int, i: int) -> None:
        """Read the command's stderr until it closes (every process of the group ended),
        one tqdm update or line at a time; stop the job once past its wall-time limit."""
        decode, pending = codecs.getincrementaldecoder("utf-8")("replace").decode, ""
        while True:
            if time.monotonic() - self._t0 > self.limit_s and self._proc.returncode is None:
                _end(self._proc)  # first: the page sees it failed once nothing runs
                self._settle("failed", f"stopped after {self.limit_s:g} s, the explorer's limit")
            if not select.select([fd], [], [], 0.25)[0]:
                continue
            try:
                chunk = os.read(fd, 65536)
            except OSError:  # EIO: the pseudo-terminal's last writer closed it
                chunk = b""
            pending += decode(chunk, final=not chunk)
            *segments, pending = re.split(r"[\r\n]", pending)
            for s in segments:
                self._segment(s, i)
            if not chunk:
                self._segment(pending, i)
                return

    def _segment(self, text: str, i: int) -> None:
        text = _ANSI.sub("", text).strip()
        if not text:
            return
        with self._lock:
            if text.startswith(_ERROR):
                self._error = text[len(_ERROR) :]
            elif text.startswith("warning:"):
                self._warnings.append(text)
            elif (bar := parse_bar(text)) is not None:
                stage, f = bar
                lo, hi = VIEWS[self.view].stages.get(stage, (0.0, 1.0))
                self._advance((i + lo + (hi - lo) * f) / len(self._steps))
                if self._state == "running":
                    self._message = f"running {stage}"

    def _advance(self, p: float) -> None:
        """Raise the progress to `p` (never lowers it; below 1 until done); lock held."""
        if self._state == "running":
            self._progress = max(self._progress or 0.0, min(p, 0.99))

    def _collect(self, i: int, step: Step) -> None:
        """Read step `i`'s JSON and note the files written so far."""
        path = os.path.join(self.folder, f"{step.name}.json")
        with open(path, encoding="utf-8") as fh:
            value = json.load(fh)
        with self._lock:
            self._parts[step.name] = value
            self._outputs["json"] = path
            for key, file in (("png", "figure.png"), ("nc", "data.nc")):
                if os.path.exists(os.path.join(self.folder, file)):
                    self._outputs[key] = os.path.join(self.folder, file)
            self._advance((i + 1) / len(self._steps))

    def _finish(self) -> None:
        parts = self._parts
        if self.view == "margins":
            result = {
                "critical_pressure": parts["pressure"]["pressure"],
                "critical_voltage": parts["voltage"]["voltage_dc"],
                **parts,
            }
            path = os.path.join(self.folder, "result.json")
            with open(path, "w", encoding="utf-8") as fh:
                json.dump(result, fh)
            with self._lock:
                self._outputs["json"] = path
        else:
            (result,) = parts.values()
        with self._lock:
            if self._state != "running":
                return
            self._result = result
        self._settle("done", f"done in {self.elapsed:.1f} s")


class Slot:
    """The place of one view in one browser session: at most one job at a time."""

    def __init__(self):
        self._lock = threading.Lock()
        self._job: Job | None = None

    @property
    def job(self) -> Job | None:
        """The latest job started here (running or ended), None before the first."""
        with self._lock:
            return self._job

    def start(self, view: str, case_toml: str, options: dict | None = None, **kw) -> Job:
        """Close the previous job (cancelled, its folder deleted: read its files first) and
        start `Job.start(view, case_toml, options, **kw)` in its place."""
        with self._lock:
            old, self._job = self._job, None
        if old is not None:
            old.close()
        job = Job.start(view, case_toml, options, **kw)
        with self._lock:
            stale, self._job = self._job, job
        if stale is not None:  # another thread started one meanwhile: one job per slot
            stale.close()
        return job

    def cancel(self) -> None:
        """Cancel the job here, if any (its files stay until the next start or close)."""
        job = self.job
        if job is not None:
            job.cancel()

    def close(self) -> None:
        """Close the job here, if any, and forget it."""
        with self._lock:
            job, self._job = self._job, None
        if job is not None:
            job.close()


def cancel_all(slots, close: bool = False) -> None:
    """Cancel the job of every slot in `slots` (on an input change); with `close`, also
    delete their folders and forget them (at the end of a browser session)."""
    for slot in slots:
        slot.close() if close else slot.cancel()


@atexit.register
def _close_live_jobs() -> None:
    for job in list(_LIVE):
        job.close()
