"""The paper's figures of the static membrane (§§3–4): deformed shapes (Fig. 2), stretches
(Fig. 3), pressure–volume curves with ω1 (Fig. 4) and critical curves (Fig. 5)."""

from __future__ import annotations

import numpy as np

from .. import Membrane, plotting, solve_equilibrium
from ..analyses.critical import critical_pressure
from ..analyses.critical_curve import critical_curve
from ..analyses.volume import volume_path
from ..reports import new_figure
from .result import FigureResult, dataset, padded


def fig02(quick=False):
    mem = Membrane(3.0)
    vsq = [0.0, 0.02, 0.04, 0.06]
    ps = [0.05, 0.1, 0.15, 0.2]
    a = [solve_equilibrium(mem, 0.1, v**0.5) for v in vsq]
    b = [solve_equilibrium(mem, p, 0.1) for p in ps]
    fig, ax = new_figure((10, 3.8), 1, 2)
    plotting.plot_shape(a, ax=ax[0], vary="voltage")
    ax[0].set_title(r"(a) $pA/\mu H$ = 0.1", loc="left")
    plotting.plot_shape(b, ax=ax[1], vary="pressure")
    ax[1].set_title(r"(b) $\varepsilon\Phi^2/\mu H^2$ = 0.01", loc="left")
    ds = dataset(
        {
            "r_a": (("voltage_sq", "R"), [e.r for e in a], {"units": "A"}),
            "z_a": (("voltage_sq", "R"), [e.z for e in a], {"units": "A"}),
            "r_b": (("pressure", "R"), [e.r for e in b], {"units": "A"}),
            "z_b": (("pressure", "R"), [e.z for e in b], {"units": "A"}),
        },
        {
            "R": ("R", a[0].R, {"units": "A"}),
            "voltage_sq": ("voltage_sq", vsq, {"units": "1"}),
            "pressure": ("pressure", ps, {"units": "mu*H/A"}),
        },
        prestretch=3.0,
        description="deformed shapes (Fig. 2)",
    )
    numbers = {
        "apex_height_by_voltage": [e.apex_height for e in a],
        "apex_height_by_pressure": [e.apex_height for e in b],
    }
    return FigureResult("fig02", "Deformed shapes", fig, ds, numbers)


def fig03(quick=False):
    mem = Membrane(3.0)
    vsq = [0.0, 0.02, 0.04, 0.06]
    eqs = [solve_equilibrium(mem, 0.1, v**0.5) for v in vsq]
    fig, ax = new_figure((10, 3.8), 1, 2)
    plotting.plot_stretches(eqs, axes=ax, vary="voltage")
    fig.suptitle(r"$\lambda_0$ = 3, $pA/\mu H$ = 0.1")
    ds = dataset(
        {
            "stretch1": (("voltage_sq", "R"), [e.stretch1 for e in eqs], {"units": "1"}),
            "stretch2": (("voltage_sq", "R"), [e.stretch2 for e in eqs], {"units": "1"}),
        },
        {"R": ("R", eqs[0].R, {"units": "A"}), "voltage_sq": ("voltage_sq", vsq)},
        prestretch=3.0,
        pressure=0.1,
        description="stretch distributions (Fig. 3)",
    )
    numbers = {
        "rim_stretch2": float(eqs[0].stretch2[-1]),
        "apex_stretch": [e.apex_stretch for e in eqs],
    }
    return FigureResult("fig03", "Stretch distributions", fig, ds, numbers)


def fig04(quick=False):
    mem = Membrane(3.0)
    points = 16 if quick else 40
    paths, crit = [], []
    for phi in (0.0, 0.1, 0.15):
        c = critical_pressure(mem, phi)
        crit.append(c)
        vols = np.sort(np.append(np.linspace(0.2, 1.4 * c.volume, points), c.volume))
        paths.append(volume_path(mem, vols, phi, stop_on_failure=True))
    fig, ax = new_figure((5.5, 4))
    plotting.plot_path(paths, ax=ax)
    ax.set_title(r"$\lambda_0$ = 3", loc="left", fontsize="small")
    over = ("voltage", "point")
    ds = dataset(
        {
            "volume": (over, padded([p.volume for p in paths]), {"units": "A^3"}),
            "pressure": (over, padded([p.pressure for p in paths]), {"units": "mu*H/A"}),
            "omega1": (
                over,
                padded([p.omega[:, 0] for p in paths]),
                {"units": "sqrt(mu/rho)/A", "note": "negative: unstable"},
            ),
            "critical_pressure": ("voltage", [c.pressure for c in crit], {"units": "mu*H/A"}),
            "critical_volume": ("voltage", [c.volume for c in crit], {"units": "A^3"}),
        },
        {"voltage": ("voltage", [0.0, 0.1, 0.15], {"units": "H*sqrt(mu/epsilon)"})},
        prestretch=3.0,
        description="p-v curves and omega1 (Fig. 4)",
    )
    numbers = {
        "critical_pressure": [c.pressure for c in crit],
        "path_peak_pressure": [float(np.max(p.pressure)) for p in paths],
    }
    title = "Pressure and fundamental frequency against volume"
    return FigureResult("fig04", title, fig, ds, numbers)


def fig05(quick=False):
    lams = [1.5, 2.0, 3.0, 4.0]
    points = 12 if quick else 40
    curves = [critical_curve(Membrane(lam), points=points) for lam in lams]
    fig, ax = new_figure((5.5, 4))
    plotting.plot_critical_curves(curves, ax=ax)
    over = ("prestretch", "point")
    ds = dataset(
        {
            "pressure": (over, padded([c.pressure for c in curves]), {"units": "mu*H/A"}),
            "voltage": (
                over,
                padded([c.voltage for c in curves]),
                {"units": "H*sqrt(mu/epsilon)"},
            ),
        },
        {"prestretch": lams},
        description="critical curves (Fig. 5)",
    )
    numbers = {
        "pure_pressure": {c.prestretch: float(c.pressure[0]) for c in curves},
        "pure_voltage": {c.prestretch: float(c.voltage[-1]) for c in curves},
    }
    return FigureResult("fig05", "Critical curves in the (p, Φ) plane", fig, ds, numbers)
