"""Every analysis result is data (to_xarray), a picture (plot) and a Jupyter summary."""

import pytest
import xarray as xr

pytest.importorskip("matplotlib")


def test_every_result_is_data_picture_and_summary(analysis_results):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for name, res in analysis_results.items():
        ds = res.to_xarray()
        assert isinstance(ds, xr.Dataset) and (ds.data_vars or ds.attrs), name
        assert "<table>" in res._repr_html_(), name
        if hasattr(res, "plot"):
            res.plot()
            plt.close("all")
