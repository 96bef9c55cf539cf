"""The explorer's downloads: the case as TOML, the figures as PNG, the data as netCDF.

Each returns bytes for the page's download buttons; nothing is written where the page
could choose the path (a netCDF file passes through a private temporary file).
"""

from __future__ import annotations

import os
import tempfile

from .controls import Explorer


def case_toml(explorer: Explorer) -> bytes:
    """The current state as a case file: ``demembrane modes --case FILE`` reproduces it."""
    return explorer.to_toml().encode("utf-8")


def figures_png(shot) -> bytes:
    """The shape z(r) (paper Fig. 2 style) and the frequency ladder of the spectrum, in
    normalised units as the library draws them, one PNG of two panels."""
    import io

    from matplotlib.figure import Figure  # no pyplot: no backend chosen for the process

    fig = Figure(figsize=(10, 4))
    left, right = fig.subplots(1, 2)
    shot.eq.plot(ax=left)
    shot.spectrum.plot(ax=right)
    left.set_title(f"case {shot.case.name}: f1 = {shot.f1_hz:.4f} Hz")
    fig.tight_layout()
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=110)
    return out.getvalue()


def datasets_nc(shot) -> bytes:
    """The equilibrium (group ``equilibrium``) and the spectrum without its mode shapes'
    full fields (group ``spectrum``) in SI, the normalised values beside them, and the
    case's scales as attributes (the layout the commands write)."""
    from ..present import with_normalised

    s = shot.case.scales
    eq = with_normalised(shot.eq.to_xarray(), s)
    sp = with_normalised(shot.spectrum.to_xarray(), s)
    fd, path = tempfile.mkstemp(suffix=".nc", prefix="demembrane-explore-")
    os.close(fd)
    try:
        eq.to_netcdf(path, group="equilibrium", engine="h5netcdf", mode="w")
        sp.to_netcdf(path, group="spectrum", engine="h5netcdf", mode="a")
        with open(path, "rb") as fh:
            return fh.read()
    finally:
        os.unlink(path)
