"""Every analysis result is data (to_xarray), a picture (plot) and a Jupyter summary."""

import numpy as np
import pytest
import xarray as xr

import demembrane as dm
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

pytest.importorskip("matplotlib")


def _results():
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


@pytest.fixture(scope="module")
def results():
    return _results()


def test_every_result_is_data_picture_and_summary(results):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for name, res in results.items():
        ds = res.to_xarray()
        assert isinstance(ds, xr.Dataset) and (ds.data_vars or ds.attrs), name
        assert "<table>" in res._repr_html_(), name
        if hasattr(res, "plot"):
            res.plot()
            plt.close("all")
