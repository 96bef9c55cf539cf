"""The paper's natural frequencies: the modes of §4 (Figs 6–7), ω1 tuned by prestretch and
pressure (Figs 8–9), and the §7 frequencies of VHB 4905."""

from __future__ import annotations

import numpy as np

from .. import Membrane, natural_modes, plotting, solve_equilibrium
from ..analyses.tuning import tune
from ..cases import load_case
from ..membrane import MembraneSpec
from ..present import si
from ..reports import new_figure
from .paper import PAPER_CASE
from .result import FigureResult


def section4_modes():
    """The seven lowest modes of the paper's case (§4)."""
    eq = solve_equilibrium(Membrane(3.0), PAPER_CASE["pressure"], PAPER_CASE["voltage"])
    return natural_modes(eq, count=7)


def _modes_figure(name, sel, title):
    md = section4_modes()
    fig, ax = new_figure((13, 3.8), 1, 3)
    plotting.plot_modes(md, sel, axes=ax)
    numbers = {
        "omega": md.omega.tolist(),
        "kind": md.kind,
        "out_of_plane_share": md.out_of_plane_share.tolist(),
    }
    return FigureResult(name, title, fig, md.to_xarray().sel(mode=sel), numbers)


def fig06(quick=False):
    return _modes_figure("fig06", [1, 3, 5, 7], "Modes 1, 3, 5 and 7 (out of plane)")


def fig07(quick=False):
    return _modes_figure("fig07", [2, 4, 6], "Modes 2, 4 and 6 (in plane)")


def fig08(quick=False):
    lams = np.linspace(1.0, 6.0, 10 if quick else 30)
    a = tune(MembraneSpec(lams[0]), [0.05], [0.0, 0.1, 0.15], prestretches=lams)
    b = tune(MembraneSpec(lams[0]), [0.02, 0.05, 0.1], [0.1], prestretches=lams)
    fig, ax = new_figure((10, 4), 1, 2)
    plotting.plot_tuning(a, "prestretch", ax=ax[0])
    plotting.plot_tuning(b, "prestretch", ax=ax[1])
    ax[0].set_title("(a)", loc="left")
    ax[1].set_title("(b)", loc="left")
    ds = (
        a.to_xarray()
        .rename({"omega": "omega_a"})
        .merge(b.to_xarray().rename({"omega": "omega_b"}), compat="no_conflicts", join="outer")
    )
    wa = a.grid()[3][:, 0, 1, 0]
    numbers = {"omega1_at_phi_0.1": wa.tolist(), "prestretch": lams.tolist()}
    return FigureResult("fig08", "Fundamental frequency against prestretch", fig, ds, numbers)


def fig09(quick=False):
    n = 10 if quick else 30
    a = tune(MembraneSpec(1.1), np.linspace(0.0, 1.2, n), [0.0, 0.1, 0.2])
    b = tune(MembraneSpec(3.0), np.linspace(0.0, 0.66, n), [0.0, 0.1, 0.15])
    fig, ax = new_figure((10, 4), 1, 2)
    plotting.plot_tuning(a, "pressure", ax=ax[0])
    plotting.plot_tuning(b, "pressure", ax=ax[1])
    ax[0].set_title(r"(a) $\lambda_0$ = 1.1", loc="left")
    ax[1].set_title(r"(b) $\lambda_0$ = 3", loc="left")
    ds = (
        a.to_xarray()
        .rename({"omega": "omega_a", "pressure": "pressure_a"})
        .merge(
            b.to_xarray().rename({"omega": "omega_b", "pressure": "pressure_b"}),
            compat="no_conflicts",
            join="outer",
        )
    )
    numbers = {
        "omega1_lam1.1_phi0": a.grid()[3][0, :, 0, 0].tolist(),
        "omega1_lam3_phi0": b.grid()[3][0, :, 0, 0].tolist(),
    }
    return FigureResult("fig09", "Fundamental frequency against pressure", fig, ds, numbers)


def section7_frequencies():
    """Modes 1, 3, 5 of VHB 4905 (Hz), and their dependence on the electrode mass."""
    vhb = load_case("vhb4905")

    def freqs(case):
        setup = case.to_setup()
        eq = solve_equilibrium(setup.membrane.build(), setup.loads.pressure, setup.loads.voltage)
        md = natural_modes(eq, count=5)
        return si(md.omega, "sqrt(mu/rho)/A", case.scales, "Hz"), md.kind

    f, kinds = freqs(vhb)
    mass = {
        me: freqs(vhb.with_values(electrode_mass_ratio=me))[0][[0, 2, 4]].tolist()
        for me in (0.0, 1.0, 2.0, 4.0, 8.0)
    }
    return {"hz": {n: float(f[n - 1]) for n in (1, 3, 5)}, "kinds": kinds, "mass_effect": mass}
