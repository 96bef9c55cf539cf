"""Beyond the paper (issue 9): maps of parametric resonance (the Arnold tongues) of the
paper's case and of VHB 4905, with the excitations of Figs 10, 11 and 13 marked."""

from __future__ import annotations

from ..analyses.stability_chart import stability_chart
from ..cases import load_case
from ..membrane import MembraneSpec
from ..present import normalised, si
from ..reports import new_figure
from .paper import FIG13, PAPER_CASE
from .result import FigureResult


def chart_paper(quick=False):
    """The Arnold tongues of the paper's case, with the excitations of Figs 10 (the sweep at
    φac = 0.01) and 11 (a–d) marked."""
    c = PAPER_CASE
    m = MembraneSpec(c["prestretch"], mesh="dynamics").build()
    # quick: the tongues of modes 1-3 only
    ch = stability_chart(
        m, c["pressure"], c["voltage"], (0.5, 12.0), 0.05, modes=3 if quick else 7, progress=False
    )
    w = ch.natural_frequencies
    fig11 = {"a": w[0], "b": w[0] / 2, "c": w[2], "d": 2 * w[0]}
    fig, ax = new_figure((9, 4.2))
    ax.axhline(c["ac"], color="k", lw=0.6, ls="--")
    ax.annotate(
        "Fig. 10 sweep",
        (10.8, c["ac"]),
        textcoords="offset points",
        xytext=(0, 3),
        fontsize="x-small",
    )
    marks = [(om, c["ac"], f"11{tag}") for tag, om in fig11.items()]
    ch.plot(ax=ax, marks=marks)
    found = {
        tag: {"omega": float(om), "in_tongues": ch.regions_at(om, c["ac"])}
        for tag, om in fig11.items()
    }
    tongues = [
        {"mode": t.mode, "k": t.k, "tip": t.tip, "width_at_0.01": t.width_at(0.01)}
        for t in ch.tongues
    ]
    numbers = {"fig11": found, "tongues": tongues, "elapsed_s": ch.stats["elapsed_s"]}
    title = "Beyond the paper: parametric-resonance map of the paper's case"
    return FigureResult("chart_paper", title, fig, ch.to_xarray(), numbers)


def chart_vhb4905(quick=False):
    """The tongues of the VHB 4905 membrane (Φdc = 0) in Hz and kV, with the Fig. 13
    excitations (1.5 kV) marked."""
    vhb = load_case("vhb4905")
    setup, s = vhb.to_setup("dynamics"), vhb.scales
    loads = setup.loads
    lo, hi = (normalised(f, "sqrt(mu/rho)/A", s, "Hz") for f in (10.0, 80.0))
    ch = stability_chart(
        setup.membrane.build(),
        loads.pressure,
        0.0,
        (lo, hi),
        normalised(2000.0, "H*sqrt(mu/epsilon)", s),
        progress=False,
    )
    # SI per normalised unit, as the plot's scales: Hz per unit of Ω, kV per unit of φ
    hz, kv = si(1.0, "sqrt(mu/rho)/A", s, "Hz"), si(1.0, "H*sqrt(mu/epsilon)", s, "kV")
    excitations = {
        tag: (f, normalised(f, "sqrt(mu/rho)/A", s, "Hz")) for tag, (f, _) in FIG13.items()
    }
    fig, ax = new_figure((9, 4.2))
    marks = [(om, loads.ac, f"13{tag}") for tag, (_, om) in excitations.items()]
    ch.plot(
        ax=ax,
        marks=marks,
        omega_scale=hz,
        ac_scale=kv,
        units=("AC frequency (Hz)", "AC amplitude (kV)"),
    )
    found = {
        tag: {
            "ac_hz": f,
            "paper": FIG13[tag][1],
            "in_tongues": ch.regions_at(om, loads.ac),
        }
        for tag, (f, om) in excitations.items()
    }
    ds = ch.to_xarray()
    ds["frequency_hz"] = ds["omega"] * hz
    ds["ac_kv"] = ds["ac"] * kv
    numbers = {"fig13": found, "elapsed_s": ch.stats["elapsed_s"]}
    title = "Beyond the paper: parametric-resonance map of VHB 4905 (Hz, kV)"
    return FigureResult("chart_vhb4905", title, fig, ds, numbers)
