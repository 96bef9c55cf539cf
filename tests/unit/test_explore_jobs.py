"""The explorer's background jobs (`demembrane.explore.jobs`): real `demembrane` child
processes, no mocks of the process.  Each job costs a few seconds (a Python start and the
solver's imports), so the jobs that must run to the end are marked slow."""

from __future__ import annotations

import importlib.resources
import json
import os
import signal
import subprocess
import sys
import time

import pytest
import tomllib

from demembrane.explore.jobs import VIEWS, Job, Slot, _end, cancel_all, parse_bar

psutil = pytest.importorskip("psutil")
tomli_w = pytest.importorskip("tomli_w")

PRESET = importlib.resources.files("demembrane.presets").joinpath("vhb4905.toml").read_text()
F1_HZ = 58.8246  # vhb4905's f1 (`demembrane modes --case vhb4905`): only centres the ranges


def _case(**loads) -> str:
    doc = tomllib.loads(PRESET)
    doc["loads"].update(loads)
    return tomli_w.dumps(doc)


def _wait(job, timeout=120.0):
    """Poll `job` as the page does until it ends; the progress values seen, in order."""
    seen, t0 = [], time.monotonic()
    while True:
        running = job.state == "running"
        p = job.progress  # read after the state: the last one read is the final value
        if p is not None and (not seen or seen[-1] != p):
            seen.append(p)
        if not running:
            return seen
        assert time.monotonic() - t0 < timeout, f"job still running: {job!r}"
        time.sleep(0.02)


def _wait_started(job, processes=1, timeout=60.0):
    """The job's pid once its command runs with at least `processes` processes."""
    t0 = time.monotonic()
    while job.pid is None or len(_group(job.pid)) < processes:
        assert job.state == "running" and time.monotonic() - t0 < timeout, repr(job)
        time.sleep(0.02)
    return job.pid


def _group(pid):
    """The process `pid` and every process it started (alive now)."""
    p = psutil.Process(pid)
    return [p, *p.children(recursive=True)]


def _running(p) -> bool:
    try:
        return p.status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def _assert_gone(pid, procs):
    # the leader is our child and reaped by cancel: no such process any more
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    # its workers (children of the leader) were sent SIGKILL with it; a loaded machine may
    # take a moment to schedule their death, hence the wait (not a timing: a process left
    # running, as one outside the group would be, is still there after 5 s)
    _, alive = psutil.wait_procs(procs[1:], timeout=5)
    assert [p for p in alive if _running(p)] == []


def test_parse_bar_reads_tqdm_updates():
    assert parse_bar(" 45%|████      | 9/20 [00:01<00:02, 4.1pt/s]") == ("", 0.45)
    assert parse_bar("sweep:  11%|█▎    | 1/9 [00:00<00:03,  2.57pt/s]") == ("sweep", 1 / 9)
    stage, f = parse_bar("\x1b[Apath: points:  56%|███ | 19/34 [00:00<00:00, 184it/s]")
    assert (stage, f) == ("points", 19 / 34)
    assert parse_bar("figure written to x.png") is None
    assert parse_bar("12it [00:00, 80.0it/s]") is None  # no total: unknown


def test_unknown_view_or_option_is_refused():
    with pytest.raises(ValueError, match="no explorer view"):
        Job.start("spectrum", PRESET)
    with pytest.raises(ValueError, match="do not apply"):
        Job.start("margins", PRESET, {"points": 3})
    assert set(VIEWS) == {"margins", "curve", "sweep", "chart", "path"}


def test_a_view_that_cannot_run_fails_at_once_and_close_removes_its_folder():
    job = Job.start("sweep", PRESET, {"f1_hz": None})  # the page has no f1 (infeasible)
    assert job.state == "failed" and "needs f1" in job.message and job.pid is None
    assert os.path.isdir(job.folder)
    job.close()
    job.close()  # idempotent
    assert not os.path.exists(job.folder)


def test_cancel_ends_every_process_of_the_job():
    job = Job.start("sweep", PRESET, {"f1_hz": F1_HZ, "points": 400, "workers": 2})
    pid = _wait_started(job, processes=3)  # the command and its 2 pool workers
    procs = _group(pid)
    job.cancel()
    assert job.state == "cancelled" and job.pid is None
    _assert_gone(pid, procs)
    job.cancel()  # idempotent
    assert job.state == "cancelled"
    job.close()
    assert not os.path.exists(job.folder)


def test_end_kills_the_whole_group_even_if_it_ignores_sigterm():
    # the pool's workers die with their parent anyway (PR_SET_PDEATHSIG, parallel.pool), so
    # the group kill is checked on a grandchild that neither dies with its parent nor
    # minds SIGTERM: only SIGKILL of the process group after the grace ends it
    code = (
        "import signal, subprocess, sys, time; signal.signal(signal.SIGTERM, signal.SIG_IGN);"
        "subprocess.Popen([sys.executable, '-c', 'import signal, time; "
        "signal.signal(signal.SIGTERM, signal.SIG_IGN); time.sleep(60)']); time.sleep(60)"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], start_new_session=True)
    while len(_group(proc.pid)) < 2:
        time.sleep(0.02)
    procs = _group(proc.pid)
    _end(proc)
    assert proc.returncode == -signal.SIGKILL
    _assert_gone(proc.pid, procs)


def test_slot_start_cancels_the_previous_job():
    slot = Slot()
    first = slot.start("path", PRESET)
    pid = _wait_started(first)
    procs = _group(pid)
    second = slot.start("path", PRESET)
    assert first.state == "cancelled" and slot.job is second
    _assert_gone(pid, procs)
    assert not os.path.exists(first.folder)  # the slot closed it
    cancel_all([slot])
    assert second.state == "cancelled" and os.path.isdir(second.folder)
    cancel_all([slot], close=True)
    assert slot.job is None and not os.path.exists(second.folder)


def test_wall_time_limit_stops_a_job_with_a_message():
    job = Job.start("path", PRESET, limit_s=0.5)
    _wait(job, timeout=30)
    assert job.state == "failed" and "0.5 s" in job.message and job.pid is None
    job.close()


@pytest.mark.slow
def test_margins_give_the_critical_pressure_and_voltage_of_the_cli():
    job = Job.start("margins", PRESET, name="vhb4905")
    _wait(job)
    assert job.state == "done", job.message
    direct = subprocess.run(
        [sys.executable, "-m", "demembrane", "critical", "--case", "vhb4905", "--json"],
        capture_output=True,
        check=True,
        text=True,
    )
    expected = json.loads(direct.stdout)["pressure"]
    # the same command on the same case: the same digits (rel 1e-9 allows the last bit)
    assert job.result["critical_pressure"] == pytest.approx(expected, rel=1e-9)
    assert round(job.result["critical_pressure"], 1) == 564.6  # the paper's case, issue 20
    assert job.result["pressure"]["control"] == "pressure"
    assert job.result["voltage"]["control"] == "voltage"
    assert job.result["critical_voltage"] > 0 and job.progress == 1.0
    with open(job.files["json"]) as fh:
        assert json.load(fh)["critical_pressure"] == job.result["critical_pressure"]
    job.close()


@pytest.mark.slow
def test_an_infeasible_case_fails_with_the_cli_message():
    job = Job.start("margins", _case(pressure="700 Pa"), name="vhb4905")
    _wait(job)
    assert job.state == "failed"
    assert job.message.startswith("case vhb4905: no stable equilibrium at pressure 700 Pa")
    assert "critical pressure 564.6" in job.message and "\n" not in job.message
    assert job.result is None
    job.close()


@pytest.mark.slow
def test_sweep_progress_rises_to_one_and_gives_its_files():
    job = Job.start("sweep", PRESET, {"f1_hz": F1_HZ, "points": 12})
    seen = _wait(job)
    assert job.state == "done", job.message
    assert seen == sorted(seen) and seen[-1] == 1.0
    assert any(0 < p < 1 for p in seen)  # read from the CLI's bar, not only the end
    assert set(job.files) == {"png", "nc", "json"}
    assert len(job.result["points"]["omega"]) == 12
    job.close()
    assert not os.path.exists(job.folder)
