import os

# one BLAS thread per test process (before NumPy loads it): the suite runs one xdist worker
# per core, and threaded OpenBLAS in each oversubscribes them (the CLI does the same)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import pytest
from hypothesis import settings

import demembrane as dm

# CI replays a fixed set of generated examples, so a run is reproducible; locally hypothesis
# explores new ones (and remembers failures in .hypothesis/)
settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Under pytest-xdist's `--dist loadgroup` (the suite's default, see pyproject.toml) the
    tests that share a fixture built once per module or session run in one worker, so the
    fixture is built once: the tests of a session fixture (of this file) form the group named
    after it, the other users of a module fixture their module's group.  A test that shares
    nothing is scheduled on its own."""
    for item in items:
        info = getattr(item, "_fixtureinfo", None)
        if info is None or item.get_closest_marker("xdist_group"):
            continue
        shared = {
            name: defs[-1].scope
            for name, defs in info.name2fixturedefs.items()
            if defs
            and defs[-1].scope in ("module", "session")
            and defs[-1].func.__module__.startswith("tests.")
        }
        if shared:
            session = sorted(n for n, scope in shared.items() if scope == "session")
            group = session[0] if session else item.module.__name__
            item.add_marker(pytest.mark.xdist_group(group))


@pytest.fixture(scope="session")
def paper_case():
    """The paper's §4 case: λ0 = 3, P = 0.1, φ² = 0.01, default mesh."""
    eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    return eq, dm.natural_modes(eq, count=7)


@pytest.fixture(scope="session")
def paper_reference():
    """The same case on a much finer mesh (48 elements of order 8): ω converged to ~1e-13."""
    eq = dm.solve_equilibrium(dm.Membrane(3.0, elements=48, order=8), 0.1, 0.1)
    return eq, dm.natural_modes(eq, count=7)


def fitted_order(h, err):
    """Slope of log(err) against log(h) by least squares."""
    return float(np.polyfit(np.log(h), np.log(err), 1)[0])


@pytest.fixture(scope="session")
def analysis_results():
    """One result of every analysis, on small meshes (tests/unit/test_results.py and
    test_present.py)."""
    from demembrane.analyses.critical import critical_pressure
    from demembrane.analyses.critical_curve import critical_curve
    from demembrane.analyses.fitting import PVData, fit_pv, model_pressure
    from demembrane.analyses.path import trace_path
    from demembrane.analyses.response import dynamic_membrane, respond
    from demembrane.analyses.snap import snap_through
    from demembrane.analyses.sweep import sweep
    from demembrane.analyses.tuning import tune
    from demembrane.analyses.volume import volume_path
    from demembrane.cases import load_case

    m = dm.Membrane(3.0, elements=4)
    eq = dm.solve_equilibrium(m, 0.1, 0.1)
    c = load_case("vhb4910")
    v = np.linspace(10e-6, 40e-6, 4)
    fit = fit_pv(c, PVData(v, model_pressure(c, v, np.zeros(4)), np.zeros(4)))
    r = respond(dynamic_membrane(3.0), 0.1, 0.1, 0.01, 2.0, 20.0)
    return {
        "equilibrium": eq,
        "modes": dm.natural_modes(eq, count=3),
        "critical": critical_pressure(m, 0.1),
        "curve": critical_curve(m, points=4),
        "path": trace_path(m, 0.0, 0.1, max_steps=5),
        "volume_path": volume_path(m, [1.0, 2.0], 0.1),
        "tuning": tune(m, [0.0, 0.1], [0.1]),
        "snap": snap_through(dm.Membrane(1.2, dm.gent(97.2), elements=6), 0.0),
        "response": r,
        "trajectory": r.trajectory,
        "sweep": sweep(
            dynamic_membrane(3.0), 0.1, 0.1, 0.01, [1.0, 2.0], 10.0, workers=1, progress=False
        ),
        "fit": fit,
    }
