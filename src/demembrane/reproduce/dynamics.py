"""The paper's forced response of its case (§6): the amplitudes against Ω (Fig. 10) and the
harmonic, superharmonic and subharmonic responses (Fig. 11)."""

from __future__ import annotations

import numpy as np

from .. import plotting
from ..analyses.response import respond
from ..analyses.sweep import sweep
from ..membrane import MembraneSpec
from ..reports import new_figure
from .frequencies import section4_modes
from .paper import PAPER_CASE
from .result import FigureResult, dataset


def _paper_sweep(quick):
    c = PAPER_CASE
    return sweep(
        MembraneSpec(c["prestretch"], mesh="dynamics"),
        c["pressure"],
        c["voltage"],
        c["ac"],
        np.linspace(0.5, 12.0, 48 if quick else 200),
        150.0 if quick else 300.0,
        progress=False,
    )


def fig10(quick=False):
    s = _paper_sweep(quick)
    fig, ax = new_figure((11, 4), 1, 2)
    plotting.plot_sweep(s, axes=ax)
    peaks = {}
    for n, key in ((1, "amplitude"), (3, "amplitude"), (5, "amplitude"), (2, "stretch_amplitude")):
        w = s.natural_frequencies[n - 1]
        near = np.abs(s.omega - w) < 0.1 * w
        amp = getattr(s, key)
        peaks[f"{key}_near_omega{n}"] = float(s.omega[near][np.argmax(amp[near])])
    numbers = {"peaks": peaks, "natural_frequencies": s.natural_frequencies.tolist()}
    title = "Amplitudes of displacement and stretch against Ω"
    return FigureResult("fig10", title, fig, s.to_xarray(), numbers)


def fig11(quick=False):
    c = PAPER_CASE
    w = section4_modes().omega
    m = MembraneSpec(c["prestretch"], mesh="dynamics").build()
    cases = {"a": w[0], "b": w[0] / 2, "c": w[2], "d": 2 * w[0]}
    duration = 150.0 if quick else 300.0
    fig, ax = new_figure((11, 10), 4, 2)
    found, series = {}, {}
    for row, (tag, om) in enumerate(cases.items()):
        r = respond(m, c["pressure"], c["voltage"], c["ac"], om, duration)
        plotting.plot_response(r, axes=ax[row], window=60.0)
        ax[row, 0].set_title(
            f"({tag}) " + ax[row, 0].get_title(loc="left"), loc="left", fontsize="small"
        )
        found[tag] = {
            "omega": float(om),
            "response": r.response,
            "dominant_omega": r.dominant_omega,
        }
        series[tag] = r.trajectory
    t = series["a"].t
    ds = dataset(
        {
            f"apex_height_{k}": ("t", np.interp(t, v.t, v.apex_height), {"units": "A"})
            for k, v in series.items()
        },
        {"t": ("t", t, {"units": "A*sqrt(rho/mu)"})},
        **{f"omega_{k}": v["omega"] for k, v in found.items()},
        **{f"response_{k}": v["response"] for k, v in found.items()},
    )
    title = "Harmonic, superharmonic and subharmonic responses"
    return FigureResult("fig11", title, fig, ds, found)
