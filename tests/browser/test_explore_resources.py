"""Issue 20, resources: after 100 rapid control changes the server's memory grows by no more
than 50 MB, the page ends on the f1 of the last inputs (no stale result overwrites it), and
no background computation is left running for stale inputs: every job still running is
for the inputs on the page, and the server's other children (its solver worker) are idle."""

from __future__ import annotations

import time

import pytest

from .explore_server import Server, set_control, wait_for_text, wait_text
from .test_explore_page import cli_f1, same_digits, shown_f1

# a group of its own, beside test_explore_page.py's "browser": each xdist worker that runs
# browser tests starts its own server and chromium (session fixtures are per worker), and
# the two halves (≈ 1.5 min each) no longer run one after the other on one worker
# slow: each test drives a page of a running server (8–30 s apiece, see conftest.py)
pytestmark = [pytest.mark.xdist_group("browser_resources"), pytest.mark.slow]

#: The issue's bound on the growth of the server's resident memory over 100 changes.
GROWTH_LIMIT = 50 * 2**20


def _change(page, i: int, state: dict) -> None:
    """Change number `i`: pressure and prestretch in turn, every value feasible (vhb4905:
    critical pressure ≈ 565 Pa near λ0 = 3); `state` keeps the inputs it leaves."""
    if i % 2 == 0:
        key, value = "pressure", f"{80 + i % 97}"
    else:
        key, value = "prestretch", f"{3.0 + 0.01 * (i // 2 % 20):.2f}"
    set_control(page, key, value)
    state[key] = value


def _settle(page, prestretch: str, pressure: str, timeout: float = 120.0) -> str:
    """Wait until the page shows the f1 of `modes` for these inputs (to its digits)."""
    # the digits the page prints, read from a shown f1 (not from 'f1 = … (solving)', which
    # the page shows while a slow solve runs: a loaded machine)
    printed = shown_f1(wait_for_text(page, ".dm-f1", " Hz", timeout=timeout))
    want = f"f1 = {same_digits(printed, cli_f1('vhb4905', prestretch, pressure))} Hz"
    return wait_for_text(page, ".dm-f1", want, timeout=timeout)


def _live_children(proc) -> list:
    import psutil

    out = []
    for child in proc.children(recursive=True):
        try:
            if child.status() != psutil.STATUS_ZOMBIE:
                out.append(child)
        except psutil.NoSuchProcess:
            pass
    return out


def test_rapid_changes_keep_memory_and_leave_no_stale_jobs(page, explore_server):
    import psutil

    server = psutil.Process(explore_server.proc.pid)
    state = {"prestretch": "3.00", "pressure": "80"}
    for i in range(6):  # warm-up: the caches and lazy imports a first change fills
        _change(page, i, state)
    _settle(page, state["prestretch"], state["pressure"])
    before = server.memory_info().rss
    for view in ("sweep", "chart", "path"):  # heavy jobs, to be cancelled by the changes
        page.locator(f".dm-run-{view}").first.click()
    for i in range(6, 106):  # 100 changes, typed without waiting for the page
        _change(page, i, state)
    final = _settle(page, state["prestretch"], state["pressure"])
    after = server.memory_info().rss
    growth = after - before
    assert growth <= GROWTH_LIMIT, f"RSS grew by {growth / 2**20:.1f} MB ({final})"
    # the jobs still running (the margins and the curve start again 0.4 s after the last
    # change) are for the inputs on the page, never for the stale ones the changes left
    deadline = time.monotonic() + 15  # cancelled jobs are reaped within a few seconds
    while _stale_jobs(server, state) and time.monotonic() < deadline:
        time.sleep(0.25)
    assert not _stale_jobs(server, state)
    # and the other children (the fork server, the page's worker) are idle: no solve of an
    # old state goes on in them (a busy one burns 2 s of CPU in 2 s)
    _wait_for_jobs_to_end(server, timeout=60)
    cpu = _children_cpu(server)
    time.sleep(2.0)
    assert _children_cpu(server) - cpu < 0.3, "a child process of the server is computing"


def _job_case(child) -> dict | None:
    """The case file a `demembrane` job runs (`--case FILE`), parsed; None for the other
    children (the fork server and the page's solver worker)."""
    import tomllib

    args = child.cmdline()
    if "demembrane" not in args or "--case" not in args:
        return None
    path = args[args.index("--case") + 1]
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except OSError:  # the job's folder went with it
        return {}


def _stale_jobs(server, state: dict) -> list:
    """The server's `demembrane` jobs whose inputs are not those on the page."""
    stale = []
    for child in _live_children(server):
        try:
            case = _job_case(child)
        except Exception:  # ended meanwhile
            continue
        if case is None:
            continue
        membrane, loads = case.get("membrane", {}), case.get("loads", {})
        same = float(membrane.get("prestretch", -1)) == float(state["prestretch"]) and str(
            loads.get("pressure", "")
        ).split()[:1] == [state["pressure"]]
        if not same:
            stale.append((child.pid, " ".join(child.cmdline())[:120]))
    return stale


def _wait_for_jobs_to_end(server, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if not any(_job_case(c) is not None for c in _live_children(server)):
            return
        time.sleep(0.25)
    raise AssertionError("the margins and curve jobs of the last inputs did not finish")


def _children_cpu(server) -> float:
    """The CPU seconds of the server's children other than its `demembrane` jobs (the
    curve of the last inputs may start after their margins, legitimately)."""
    import psutil

    total = 0.0
    for child in _live_children(server):
        try:
            if _job_case(child) is not None:
                continue
            t = child.cpu_times()
            total += t.user + t.system
        except psutil.NoSuchProcess:
            pass
    return total


def _jobs(proc, timeout: float = 15.0) -> list:
    """The server's child processes once a `demembrane` job is among them."""
    deadline = time.monotonic() + timeout
    while True:
        children = _live_children(proc)
        if any("demembrane" in " ".join(c.cmdline()) for c in children):
            return children
        assert time.monotonic() < deadline, f"no background job started: {children}"
        time.sleep(0.1)


@pytest.mark.parametrize("signame", ["SIGINT", "SIGTERM"])
def test_stopping_the_server_takes_its_jobs(browser, signame):
    """Ctrl-C (SIGINT, exit 0) and SIGTERM stop the server and the background jobs of the
    page with it: none is left running as an orphan."""
    import signal

    import psutil

    server = Server("vhb4905")
    try:
        context = browser.new_context()
        page = context.new_page()
        page.goto(server.url)
        wait_text(page, ".dm-f1", timeout=60)
        set_control(page, "pressure", "90")  # a change: the background views start
        for view in ("sweep", "chart", "path"):  # and the heavy ones
            page.locator(f".dm-run-{view}").first.click()
        children = _jobs(psutil.Process(server.proc.pid))
        server.proc.send_signal(getattr(signal, signame))
        status = server.proc.wait(30)
        assert status in ((0,) if signame == "SIGINT" else (0, -signal.SIGTERM)), status
        context.close()
    finally:
        server.stop()
    _, alive = psutil.wait_procs(children, timeout=3)  # a cancelled job gets 1 s, then KILL
    left = [
        (c.pid, " ".join(c.cmdline())[:100])
        for c in alive
        if c.is_running() and c.status() != psutil.STATUS_ZOMBIE
    ]
    assert not left, f"jobs of the stopped server still running: {left}"
