"""Class 9 of issue 13: pool workers do not outlive a killed main process, Ctrl-C stops a
sweep within 2 s keeping its journal (and --resume completes it), and a journal that is
not one is refused in one line."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="uses /proc")

#: 24 points of ~0.1–0.3 s each on two workers: long enough to be interrupted midway.
SWEEP = [
    "sweep",
    "--pressure",
    "0.1",
    "--voltage",
    "0.1",
    "--ac",
    "0.01",
    "--omega",
    "1:6:24",
    "--duration",
    "300",
    "--workers",
    "2",
    "--quiet",
]


def _cli(*args):
    # a session of its own, as a terminal gives a foreground job: Ctrl-C signals the group
    return subprocess.Popen(
        [sys.executable, "-m", "demembrane", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _children(pid):
    """Pids of the live processes whose parent is `pid`."""
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            fields = stat.rsplit(")", 1)[1].split()
            if int(fields[1]) == pid and fields[0] != "Z":
                out.append(int(d.name))
    return out


def _alive(pid):
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"  # a zombie has exited


def _wait_for_points(journal, p, n, timeout=120):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if journal.exists() and len(journal.read_text().splitlines()) > n:
            return
        assert p.poll() is None, p.stderr.read()
        time.sleep(0.05)
    raise AssertionError("the sweep journaled no points")


@pytest.mark.parametrize("workers", ["2"])
def test_sigkill_of_the_parent_leaves_no_worker(tmp_path, workers):
    out = tmp_path / "s.json"
    p = _cli(*SWEEP[:-3], "--workers", workers, "--quiet", "--out", str(out))
    try:
        _wait_for_points(Path(str(out) + ".journal"), p, 1)
        kids = _children(p.pid)
        assert len(kids) >= 2  # the two workers (and possibly multiprocessing's helpers)
        p.send_signal(signal.SIGKILL)
        t0 = time.monotonic()
        p.wait(timeout=10)
        while time.monotonic() - t0 < 5.0 and any(_alive(k) for k in kids):
            time.sleep(0.05)
        assert not [k for k in kids if _alive(k)]  # the limit: gone within 5 s
    finally:
        for k in _children(p.pid):
            os.kill(k, signal.SIGKILL)


@pytest.mark.skipif(
    int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")) > 1,
    reason="timing-sensitive: .ci/run runs it alone (-n 0); beside another xdist worker the "
    "signal lands late or after the sweep ends (measured 5.3-5.5 s, once exit 0)",
)
@pytest.mark.parametrize("sig", [signal.SIGINT])
def test_ctrl_c_stops_within_2_s_keeping_the_journal_then_resume_completes(tmp_path, sig):
    out = tmp_path / "s.json"
    journal = Path(str(out) + ".journal")
    p = _cli(*SWEEP, "--out", str(out))
    _wait_for_points(journal, p, 2)
    kids = _children(p.pid)
    os.killpg(p.pid, sig)  # Ctrl-C reaches the whole foreground group, workers included
    t0 = time.monotonic()
    try:
        p.wait(timeout=30)
    finally:
        elapsed = time.monotonic() - t0
    # the limit, from the signal to the exit: 2 s (measured 1–2 s alone), scaled
    # by the load average beyond the cores
    load = max(1.0, os.getloadavg()[0] / (os.cpu_count() or 1))
    assert elapsed <= 2.0 * load + 0.5, (elapsed, load)  # 0.5 s: the exit of a loaded Python
    err = p.stderr.read()
    assert p.returncode == 130 and ("interrupted" in err or "aborted" in err), err
    assert "Traceback" not in err
    time.sleep(0.5)
    assert not [k for k in kids if _alive(k)]
    lines = journal.read_text().splitlines()
    assert len(lines) - 1 >= 2 and not out.exists()
    records = [json.loads(line) for line in lines]  # every line whole
    assert records[0]["journal"] == "demembrane"
    done = len(records) - 1
    assert done < 24  # interrupted midway
    p = _cli(*SWEEP, "--out", str(out), "--resume")
    assert p.wait(timeout=300) == 0, p.stderr.read()
    d = json.loads(out.read_text())
    assert d["stats"]["resumed"] == done and len(d["points"]["omega"]) == 24
    assert all(a is not None for a in d["points"]["amplitude"]) and not journal.exists()


@pytest.mark.parametrize(
    "content",
    [b"[1,2,3]\n", b"\x00\xff\xfe binary\n", b"not json at all\n", b'{"journal": 3}\n', b"\xff"],
)
def test_a_journal_that_is_not_one_is_refused_in_one_line(tmp_path, content):
    from click.testing import CliRunner

    from demembrane.cli import main

    out = tmp_path / "s.json"
    Path(str(out) + ".journal").write_bytes(content)
    args = ["sweep", "--ac", "0.01", "--omega", "1:2:2", "--duration", "5", "--workers", "1"]
    args += ["--quiet", "--out", str(out)]
    r = CliRunner().invoke(main, [*args, "--resume"])
    assert r.exit_code == 2 and "journal" in r.stderr and len(r.stderr.splitlines()) == 1
    assert "Traceback" not in r.stderr
