"""The paper's comparisons with experiments (§7), in SI units: the p–v curves of VHB 4910
(Fig. 12), the responses of VHB 4905 (Fig. 13), the voltage tuning of flat Sylgard
membranes (Fig. 14), and beyond the paper Fig. 13 again with a viscoelastic VHB (issue 8)."""

from __future__ import annotations

import numpy as np

from .. import natural_modes, solve_equilibrium
from ..analyses.critical import critical_pressure, critical_voltage
from ..analyses.response import respond
from ..analyses.volume import volume_path
from ..cases import load_case
from ..errors import NumericalError
from ..present import normalised, si
from ..reports import new_figure
from .paper import FIG13, VISCO_SOURCE
from .result import FigureResult, dataset


def fig12(quick=False):
    case = load_case("vhb4910")
    s = case.scales
    m = case.to_setup().membrane.build()
    fig, ax = new_figure((5.5, 4))
    vars_, peaks = {}, {}
    points = 16 if quick else 40
    for kv in (0.0, 2.0, 4.0):
        phi = normalised(kv, "H*sqrt(mu/epsilon)", s, "kV")
        cp = critical_pressure(m, phi)
        vols = np.sort(np.append(np.linspace(0.05 * cp.volume, 1.5 * cp.volume, points), cp.volume))
        p = volume_path(m, vols, phi, stop_on_failure=True)
        v_ml, p_pa = si(p.volume, "A^3", s, "ml"), si(p.pressure, "mu*H/A", s)
        (line,) = ax.plot(v_ml, np.where(p.stable, p_pa, np.nan), label=f"{kv:g} kV")
        ax.plot(v_ml, np.where(~p.stable, p_pa, np.nan), ":", color=line.get_color())
        key = f"{kv:g}kV"
        vars_[f"volume_{key}"] = (f"point_{key}", v_ml, {"units": "ml"})
        vars_[f"pressure_{key}"] = (f"point_{key}", p_pa, {"units": "Pa"})
        peaks[kv] = si(cp.pressure, "mu*H/A", s)
    ax.set_xlabel("volume (ml)")
    ax.set_ylabel("pressure (Pa)")
    ax.set_title("VHB 4910, μ = 25.1 kPa, εr = 4.55 (dotted: unstable)", fontsize="small")
    ax.legend()
    ds = dataset(vars_, {}, case="vhb4910", voltages_kV="0, 2, 4 (assumed: not given in the paper)")
    title = "Pressure–volume curves of VHB 4910"
    return FigureResult("fig12", title, fig, ds, {"peak_pressure_pa": peaks})


def fig13(quick=False):
    vhb = load_case("vhb4905")
    setup, s = vhb.to_setup("dynamics"), vhb.scales
    m = setup.membrane.build()
    duration = normalised(0.5 if quick else 1.0, "A*sqrt(rho/mu)", s)
    fig, axes = new_figure((8, 9), 4, 1)
    found, series = {}, {}
    for ax, (tag, (hz, _)) in zip(axes, FIG13.items()):
        om = normalised(hz, "sqrt(mu/rho)/A", s, "Hz")
        r = respond(m, setup.loads.pressure, 0.0, setup.loads.ac, om, duration)
        t = si(r.trajectory.t, "A*sqrt(rho/mu)", s)
        z = si(r.trajectory.apex_height, "A", s, "mm")
        sel = t >= t[-1] - 0.25
        ax.plot(t[sel], z[sel], lw=0.8)
        dom = si(r.dominant_omega, "sqrt(mu/rho)/A", s, "Hz")
        found[tag] = {
            "ac_hz": hz,
            "excitation_hz": 2 * hz,
            "response_hz": dom,
            "response": r.response,
            "amplitude_mm": si(r.amplitude, "A", s, "mm"),
        }
        series[tag] = (t, z)
        ax.set_title(
            f"({tag}) AC {hz:g} Hz (excitation {2 * hz:g} Hz): response at "
            f"{dom:.1f} Hz, {r.response}",
            loc="left",
            fontsize="small",
        )
        ax.set_ylabel("apex height (mm)")
    axes[-1].set_xlabel("time (s)")
    t0 = series["a"][0]
    ds = dataset(
        {
            f"apex_height_{k}": ("time", np.interp(t0, t, z), {"units": "mm"})
            for k, (t, z) in series.items()
        },
        {"time": ("time", t0, {"units": "s"})},
        case="vhb4905",
        dc_voltage="0 V",
        ac_voltage="1.5 kV",
    )
    return FigureResult("fig13", "Responses of VHB 4905 (Φdc = 0, Φac = 1.5 kV)", fig, ds, found)


def _respond_or_none(setup, omega, duration, settle):
    """A Φdc = 0 response of `setup` (its viscoelastic branches included), or None if the
    motion runs away (an undamped resonance)."""
    loads = setup.loads
    try:
        return respond(
            setup.membrane.build(),
            loads.pressure,
            0.0,
            loads.ac,
            omega,
            duration,
            settle=settle,
            **setup.dissipation(),
        )
    except NumericalError:
        return None


def _damped_figure(rows):
    fig, ax = new_figure((6.5, 4))
    x = np.arange(len(rows))
    ax.bar(x - 0.2, [r["undamped_mm"] for r in rows.values()], 0.4, label="undamped (paper)")
    ax.bar(
        x + 0.2,
        [r["viscoelastic_mm"] for r in rows.values()],
        0.4,
        label="viscoelastic VHB (Wang et al. 2016)",
    )
    ax.set_xticks(x, [f"({t}) {r['ac_hz']:g} Hz" for t, r in rows.items()])
    ax.set_yscale("log")
    ax.set_ylabel("apex amplitude, max − min (mm)")
    ax.set_title(
        "Fig. 13 cases, VHB 4905, Φac = 1.5 kV: amplitudes after the transient", fontsize="small"
    )
    ax.legend(fontsize="small")
    return fig


def fig13_damped(quick=False):
    """Beyond the paper: Fig. 13 again with the viscoelastic VHB set (issue 8)."""
    elastic = load_case("vhb4905").to_setup("dynamics")
    vhb = load_case("vhb4905", ["viscoelastic.preset=vhb-wang2016"])
    visco, s = vhb.to_setup("dynamics"), vhb.scales
    # the same record as Fig. 13: undamped, the subharmonic case grows without bound
    duration = normalised(0.6 if quick else 1.0, "A*sqrt(rho/mu)", s)
    settle = 0.5 * duration
    rows = {}
    for tag, (hz, _) in FIG13.items():
        om = normalised(hz, "sqrt(mu/rho)/A", s, "Hz")
        r0 = _respond_or_none(elastic, om, duration, settle)
        r1 = _respond_or_none(visco, om, duration, settle)
        if r0 is None or r1 is None:  # a run-away undamped resonance: left out, not fatal
            continue
        rows[tag] = {
            "ac_hz": hz,
            "undamped_mm": si(r0.amplitude, "A", s, "mm"),
            "viscoelastic_mm": si(r1.amplitude, "A", s, "mm"),
            "viscoelastic_response": r1.response,
            "viscoelastic_hz": si(r1.dominant_omega, "sqrt(mu/rho)/A", s, "Hz"),
        }
    ds = dataset(
        {
            "undamped_mm": ("case", [r["undamped_mm"] for r in rows.values()], {"units": "mm"}),
            "viscoelastic_mm": (
                "case",
                [r["viscoelastic_mm"] for r in rows.values()],
                {"units": "mm"},
            ),
        },
        {
            "case": list(rows),
            "ac_hz": ("case", [r["ac_hz"] for r in rows.values()], {"units": "Hz"}),
        },
        viscoelastic_source=VISCO_SOURCE,
        settle_s=si(settle, "A*sqrt(rho/mu)", s),
    )
    title = "Beyond the paper: Fig. 13 with viscoelastic VHB"
    return FigureResult("fig13_damped", title, _damped_figure(rows), ds, rows)


def fig14(quick=False):
    fig, ax = new_figure((5.5, 4))
    out, vars_ = {}, {}
    for name in ("sylgard184", "sylgard186"):
        c = load_case(name)
        s = c.scales
        mem = c.to_setup().membrane.build()
        phic = critical_voltage(mem, 0.0).voltage
        phis = phic * np.sqrt(np.linspace(0.0, 1.0, 12 if quick else 30))[:-1]
        w = np.array(
            [natural_modes(solve_equilibrium(mem, 0.0, ph), count=1).omega[0] for ph in phis]
        )
        kv = si(np.append(phis, phic), "H*sqrt(mu/epsilon)", s, "kV")
        ratio = np.append(w / w[0], 0.0)
        f0 = si(w[0], "sqrt(mu/rho)/A", s, "Hz")
        ax.plot(kv, ratio, label=f"{name}: f(0) = {f0:.0f} Hz")
        out[name] = {"f0_hz": f0, "loss_of_tension_kv": float(kv[-1])}
        vars_[f"voltage_{name}"] = (f"point_{name}", kv, {"units": "kV"})
        vars_[f"ratio_{name}"] = (f"point_{name}", ratio, {"units": "1"})
    ax.set_xlabel("DC voltage (kV)")
    ax.set_ylabel("f(Φ)/f(0)")
    ax.set_title("flat membranes (assumed parameters: see the presets)", fontsize="small")
    ax.legend(fontsize="small")
    ds = dataset(vars_, {}, description="f(V)/f(0) of flat membranes")
    return FigureResult("fig14", "Voltage tuning of flat Sylgard membranes", fig, ds, out)
