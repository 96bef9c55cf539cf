"""Fault tests: a sweep killed with SIGKILL and resumed gives bitwise the same results; a
killed pool worker or a lost Dask worker loses no points; physical limits are flagged."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import demembrane as dm
from demembrane.analyses.equilibrium import build_equilibrium
from demembrane.analyses.response import dynamic_membrane, respond
from demembrane.membrane import MembraneSpec
from demembrane.parallel import map_points

#: The sweeps' membrane: λ0 = 3 on the dynamics mesh.
DYNAMIC = MembraneSpec(3.0, mesh="dynamics")

SWEEP = [
    "sweep",
    "--pressure",
    "0.1",
    "--voltage",
    "0.1",
    "--ac",
    "0.01",
    "--omega",
    "1:6:16",
    "--duration",
    "150",
    "--workers",
    "1",
    "--quiet",
]


def _cli(*args, **kw):
    return subprocess.Popen(
        [sys.executable, "-m", "demembrane", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kw,
    )


@pytest.mark.slow
def test_sigkill_midway_then_resume_is_bitwise_identical(tmp_path):
    full = tmp_path / "full.json"
    p = _cli(*SWEEP, "--out", str(full))
    assert p.wait(timeout=300) == 0, p.stderr.read()

    out = tmp_path / "killed.json"
    journal = Path(str(out) + ".journal")
    p = _cli(*SWEEP, "--out", str(out))
    deadline = time.time() + 120
    while time.time() < deadline:  # wait until a few points are journaled, then kill
        if journal.exists() and len(journal.read_text().splitlines()) >= 5:
            break
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=30)
    assert p.returncode == -signal.SIGKILL
    assert not out.exists()  # the output is written only when complete...
    done_before = len(journal.read_text().splitlines()) - 1
    assert 4 <= done_before < 16  # ...but the finished points are in the journal

    p = _cli(*SWEEP, "--out", str(out))  # without --resume an unfinished journal is kept
    assert p.wait(timeout=60) == 2 and "--resume" in p.stderr.read()

    p = _cli(*SWEEP, "--out", str(out), "--resume")
    assert p.wait(timeout=300) == 0, p.stderr.read()
    a, b = json.loads(full.read_text()), json.loads(out.read_text())
    assert b["stats"]["resumed"] >= done_before
    for key in ("omega", "amplitude", "stretch_amplitude", "dominant_omega", "response"):
        assert a["points"][key] == b["points"][key], key  # bitwise: JSON floats round-trip
    assert not journal.exists()


def _dies_once(item):
    """Kill this worker process the first time a point is tried."""
    k, marker = item
    m = Path(marker) / f"tried{k}"
    if k % 3 == 0 and not m.exists():
        m.write_text("")
        os.kill(os.getpid(), signal.SIGKILL)
    return k * k


def test_killed_pool_worker_is_retried(tmp_path):
    items = [(k, str(tmp_path)) for k in range(9)]
    assert map_points(_dies_once, items, workers=2, progress=False) == [k * k for k in range(9)]
    assert len(list(tmp_path.glob("tried*"))) == 3  # three points lost a worker once


@pytest.mark.slow
def test_lost_dask_worker_does_not_lose_the_sweep(tmp_path):
    distributed = pytest.importorskip("distributed")
    items = [(k, str(tmp_path)) for k in range(9)]
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        with distributed.Client(cluster) as client:
            res = map_points(_dies_once, items, scheduler=client, progress=False)
    assert res == [k * k for k in range(9)]
    assert len(list(tmp_path.glob("tried*"))) == 3  # three tasks lost their worker once


def test_resume_refuses_a_journal_of_other_settings(tmp_path):
    from demembrane.analyses.sweep import sweep

    j = tmp_path / "s.json.journal"
    # 7 time units: at least one excitation period 2π at Ω = 1 (shorter runs are refused)
    sweep(DYNAMIC, 0.1, 0.1, 0.01, [1.0, 2.0], 7.0, workers=1, progress=False, journal=j)
    with pytest.raises(dm.InputError, match="other settings"):
        sweep(
            DYNAMIC,
            0.1,
            0.1,
            0.02,
            [1.0, 2.0],
            7.0,
            workers=1,
            progress=False,
            journal=j,
            resume=True,
        )
    # a torn last line (a kill while writing) is ignored: that point is computed again
    j.write_text(j.read_text() + '{"k": 1, "resu')
    s = sweep(
        DYNAMIC, 0.1, 0.1, 0.01, [1.0, 2.0], 7.0, workers=1, progress=False, journal=j, resume=True
    )
    assert s.stats["resumed"] == 2 and np.all(np.isfinite(s.amplitude))


def test_loss_of_tension_and_breakdown_are_flagged():
    m = dm.Membrane(1.0, elements=2, order=3)
    eq = build_equilibrium(m, m.flat_state(), 0.0, 0.1, stable=False)
    assert eq.tension_lost.all() and "loss of tension" in eq.flags()[0]
    ok = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    assert ok.flags() == [] and ok.flags(breakdown_field=10.0) == []
    assert "breakdown" in ok.flags(breakdown_field=0.5)[0]
    # during motion: φ(t) swings past the flat loss-of-tension voltage (0.68 at λ0 = 1.2)
    r = respond(dynamic_membrane(1.2), 0.0, 0.4, 0.4, 1.0, 10.0)
    assert any("loss of tension" in f for f in r.trajectory.flags())


def test_sweep_marks_flagged_points_instead_of_aborting():
    from demembrane.analyses.sweep import sweep

    s = sweep(
        DYNAMIC.with_prestretch(1.2), 0.0, 0.4, 0.4, [1.0, 2.0], 10.0, workers=1, progress=False
    )
    assert len(s.flags) == 2 and all(any("loss of tension" in f for f in fl) for fl in s.flags)
    assert np.all(np.isfinite(s.amplitude))
