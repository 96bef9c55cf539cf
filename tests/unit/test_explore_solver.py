"""The explorer's worker process (`explore.solver`): answers, coalescing, and no stale
or runaway computation left running (issue 20, "no background computation is left
running for stale inputs")."""

from __future__ import annotations

import os
import threading
import time

import pytest

from demembrane.explore import solver as solver_module
from demembrane.explore.controls import Explorer
from demembrane.explore.snapshot import take
from demembrane.explore.solver import FastSolver

pytestmark = [pytest.mark.xdist_group("explore_solver"), pytest.mark.slow]


class Inbox:
    def __init__(self):
        self.items, self.event = [], threading.Event()

    def __call__(self, seq, shot):
        self.items.append((seq, shot))
        self.event.set()

    def wait_for(self, seq, timeout=60.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for s, shot in self.items:
                if s == seq:
                    return shot
            self.event.wait(0.05)
            self.event.clear()
        raise AssertionError(f"no result for request {seq} in {timeout} s: {self.items}")


def _alive(pid) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.fixture
def solver():
    inbox = Inbox()
    s = FastSolver(inbox)
    s.inbox = inbox
    yield s
    s.close()


def test_the_worker_answers_what_the_library_computes(solver):
    e = Explorer.from_case("vhb4905")
    e.set("pressure", 150.0)
    solver.submit(1, e.name, e.entries())
    shot = solver.inbox.wait_for(1)
    assert shot.ok
    assert shot.f1_hz == take(e).f1_hz  # the same solve in another process: bit for bit


def test_a_stale_slow_solve_is_killed_and_the_newest_request_answered(solver, monkeypatch):
    # beyond the flat loss of tension the library follows the path to prove there is no
    # equilibrium: ≥ 0.3 s quiet (seconds loaded), far beyond a stale limit of 50 ms
    monkeypatch.setattr(solver_module, "STALE_S", 0.05)
    e = Explorer.from_case("vhb4905")
    e.set("voltage", 5000.0)
    solver.submit(1, e.name, e.entries())
    time.sleep(0.02)
    slow_pid = solver.pid
    e.set("voltage", 100.0)
    solver.submit(2, e.name, e.entries())
    shot = solver.inbox.wait_for(2, timeout=30)
    assert shot.ok and shot.f1_hz > 0
    assert [s for s, _ in solver.inbox.items] == [2]  # the stale answer never came
    assert solver.pid != slow_pid
    deadline = time.monotonic() + 5  # a loaded machine may reap the killed worker late
    while _alive(slow_pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(slow_pid)


def test_a_solve_past_the_limit_is_stopped_and_refused(solver, monkeypatch):
    monkeypatch.setattr(solver_module, "LIMIT_S", 0.1)  # the 5 kV solve takes ≥ 0.3 s
    e = Explorer.from_case("vhb4905")
    e.set("voltage", 5000.0)
    solver.submit(1, e.name, e.entries())
    pid = solver.pid
    assert solver.inbox.wait_for(1, timeout=30) is None  # refused: the page says so
    assert solver.pid != pid
    monkeypatch.setattr(solver_module, "LIMIT_S", 20.0)  # a loaded machine: ≥ 0.1 s too
    e.set("voltage", 0.0)
    solver.submit(2, e.name, e.entries())
    assert solver.inbox.wait_for(2).ok  # a fresh worker answers the next request


def test_close_stops_the_worker(solver):
    pid = solver.pid
    solver.close()
    assert not _alive(pid)
