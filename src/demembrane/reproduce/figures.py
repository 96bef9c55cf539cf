"""The paper's figures (Figs 2–14): each builder runs its analysis and returns the
matplotlib figure, the dataset behind it (xarray, units in attributes) and its key numbers.

`quick=True` uses coarser sweeps (fewer points, shorter runs) with the same figures.
matplotlib is imported inside the builders only.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import Membrane, material_by_name, natural_modes, plotting, solve_equilibrium
from ..analyses.critical import critical_curve, critical_pressure, critical_voltage
from ..analyses.path import volume_path
from ..analyses.response import dynamic_membrane, respond
from ..analyses.sweep import sweep
from ..analyses.tuning import tune
from ..cases import load_case

#: The paper's §4 values (λ0 = 3, pA/(μH) = 0.1, εΦ²/(μH²) = 0.01).
PAPER_S4 = [2.3, 3.7, 5.2, 6.7, 8.2, 9.7, 11.2]
#: §7: computed by the paper and measured by Fox (2007), VHB 4905 at 80 Pa.
PAPER_S7_HZ = {1: 58.7, 3: 135.1, 5: 211.9}
FOX_S7_HZ = {1: 70.0, 3: 130.0, 5: 205.0}
#: Fig. 13: AC frequencies (Hz) and the paper's reading of each response.
FIG13 = {
    "a": (29.0, "harmonic"),
    "b": (14.0, "superharmonic"),
    "c": (66.0, "harmonic"),
    "d": (56.0, "subharmonic"),
}
PAPER_CASE = dict(prestretch=3.0, pressure=0.1, voltage=0.1, ac=0.01)


@dataclass
class FigureResult:
    name: str
    title: str
    figure: object
    dataset: object
    numbers: dict = field(default_factory=dict)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _ds(variables: dict, coords: dict, **attrs):
    import xarray as xr

    return xr.Dataset(variables, coords=coords, attrs=attrs)


def fig02(quick=False):
    plt = _plt()
    mem = Membrane(3.0)
    vsq = [0.0, 0.02, 0.04, 0.06]
    ps = [0.05, 0.1, 0.15, 0.2]
    a = [solve_equilibrium(mem, 0.1, v**0.5) for v in vsq]
    b = [solve_equilibrium(mem, p, 0.1) for p in ps]
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    plotting.plot_shape(a, ax=ax[0], vary="voltage")
    ax[0].set_title(r"(a) $pA/\mu H$ = 0.1", loc="left")
    plotting.plot_shape(b, ax=ax[1], vary="pressure")
    ax[1].set_title(r"(b) $\varepsilon\Phi^2/\mu H^2$ = 0.01", loc="left")
    R = a[0].R
    ds = _ds(
        {
            "r_a": (("voltage_sq", "R"), [e.r for e in a], {"units": "A"}),
            "z_a": (("voltage_sq", "R"), [e.z for e in a], {"units": "A"}),
            "r_b": (("pressure", "R"), [e.r for e in b], {"units": "A"}),
            "z_b": (("pressure", "R"), [e.z for e in b], {"units": "A"}),
        },
        {
            "R": ("R", R, {"units": "A"}),
            "voltage_sq": ("voltage_sq", vsq, {"units": "1"}),
            "pressure": ("pressure", ps, {"units": "mu*H/A"}),
        },
        prestretch=3.0,
        description="deformed shapes (Fig. 2)",
    )
    return FigureResult(
        "fig02",
        "Deformed shapes",
        fig,
        ds,
        {
            "apex_height_by_voltage": [e.apex_height for e in a],
            "apex_height_by_pressure": [e.apex_height for e in b],
        },
    )


def fig03(quick=False):
    plt = _plt()
    mem = Membrane(3.0)
    vsq = [0.0, 0.02, 0.04, 0.06]
    eqs = [solve_equilibrium(mem, 0.1, v**0.5) for v in vsq]
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    plotting.plot_stretches(eqs, axes=ax, vary="voltage")
    fig.suptitle(r"$\lambda_0$ = 3, $pA/\mu H$ = 0.1")
    ds = _ds(
        {
            "stretch1": (("voltage_sq", "R"), [e.stretch1 for e in eqs], {"units": "1"}),
            "stretch2": (("voltage_sq", "R"), [e.stretch2 for e in eqs], {"units": "1"}),
        },
        {"R": ("R", eqs[0].R, {"units": "A"}), "voltage_sq": ("voltage_sq", vsq)},
        prestretch=3.0,
        pressure=0.1,
        description="stretch distributions (Fig. 3)",
    )
    return FigureResult(
        "fig03",
        "Stretch distributions",
        fig,
        ds,
        {"rim_stretch2": float(eqs[0].stretch2[-1]), "apex_stretch": [e.apex_stretch for e in eqs]},
    )


def fig04(quick=False):
    plt = _plt()
    mem = Membrane(3.0)
    points = 16 if quick else 40
    paths, crit = [], []
    for phi in (0.0, 0.1, 0.15):
        c = critical_pressure(mem, phi)
        crit.append(c)
        vols = np.sort(np.append(np.linspace(0.2, 1.4 * c.volume, points), c.volume))
        paths.append(volume_path(mem, vols, phi, stop_on_failure=True))
    fig, ax = plt.subplots(figsize=(5.5, 4), constrained_layout=True)
    plotting.plot_path(paths, ax=ax)
    ax.set_title(r"$\lambda_0$ = 3", loc="left", fontsize="small")
    n = max(len(p.volume) for p in paths)

    def pad(a):
        return np.pad(np.asarray(a, float), (0, n - len(a)), constant_values=np.nan)

    ds = _ds(
        {
            "volume": (("voltage", "point"), [pad(p.volume) for p in paths], {"units": "A^3"}),
            "pressure": (
                ("voltage", "point"),
                [pad(p.pressure) for p in paths],
                {"units": "mu*H/A"},
            ),
            "omega1": (
                ("voltage", "point"),
                [pad(p.omega[:, 0]) for p in paths],
                {"units": "sqrt(mu/rho)/A", "note": "negative: unstable"},
            ),
            "critical_pressure": ("voltage", [c.pressure for c in crit], {"units": "mu*H/A"}),
            "critical_volume": ("voltage", [c.volume for c in crit], {"units": "A^3"}),
        },
        {"voltage": ("voltage", [0.0, 0.1, 0.15], {"units": "H*sqrt(mu/epsilon)"})},
        prestretch=3.0,
        description="p-v curves and omega1 (Fig. 4)",
    )
    return FigureResult(
        "fig04",
        "Pressure and fundamental frequency against volume",
        fig,
        ds,
        {
            "critical_pressure": [c.pressure for c in crit],
            "path_peak_pressure": [float(np.max(p.pressure)) for p in paths],
        },
    )


def fig05(quick=False):
    plt = _plt()
    lams = [1.5, 2.0, 3.0, 4.0]
    points = 12 if quick else 40
    curves = [critical_curve(Membrane(lam), points) for lam in lams]
    fig, ax = plt.subplots(figsize=(5.5, 4), constrained_layout=True)
    plotting.plot_critical_curves(curves, ax=ax)
    n = max(len(c.pressure) for c in curves)

    def pad(a):
        return np.pad(np.asarray(a, float), (0, n - len(a)), constant_values=np.nan)

    ds = _ds(
        {
            "pressure": (
                ("prestretch", "point"),
                [pad(c.pressure) for c in curves],
                {"units": "mu*H/A"},
            ),
            "voltage": (
                ("prestretch", "point"),
                [pad(c.voltage) for c in curves],
                {"units": "H*sqrt(mu/epsilon)"},
            ),
        },
        {"prestretch": lams},
        description="critical curves (Fig. 5)",
    )
    return FigureResult(
        "fig05",
        "Critical curves in the (p, Φ) plane",
        fig,
        ds,
        {
            "pure_pressure": {c.prestretch: float(c.pressure[0]) for c in curves},
            "pure_voltage": {c.prestretch: float(c.voltage[-1]) for c in curves},
        },
    )


def _section4():
    eq = solve_equilibrium(Membrane(3.0), PAPER_CASE["pressure"], PAPER_CASE["voltage"])
    return natural_modes(eq, 7)


def _modes_figure(name, sel, title):
    plt = _plt()
    md = _section4()
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
    plotting.plot_modes(md, sel, axes=ax)
    ds = md.to_xarray().sel(mode=sel)
    return FigureResult(
        name,
        title,
        fig,
        ds,
        {
            "omega": md.omega.tolist(),
            "kind": md.kind,
            "out_of_plane_share": md.out_of_plane_share.tolist(),
        },
    )


def fig06(quick=False):
    return _modes_figure("fig06", [1, 3, 5, 7], "Modes 1, 3, 5 and 7 (out of plane)")


def fig07(quick=False):
    return _modes_figure("fig07", [2, 4, 6], "Modes 2, 4 and 6 (in plane)")


def fig08(quick=False):
    plt = _plt()
    lams = np.linspace(1.0, 6.0, 10 if quick else 30)
    a = tune(lams, [0.05], [0.0, 0.1, 0.15])
    b = tune(lams, [0.02, 0.05, 0.1], [0.1])
    fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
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
    return FigureResult(
        "fig08",
        "Fundamental frequency against prestretch",
        fig,
        ds,
        {"omega1_at_phi_0.1": wa.tolist(), "prestretch": lams.tolist()},
    )


def fig09(quick=False):
    plt = _plt()
    n = 10 if quick else 30
    a = tune([1.1], np.linspace(0.0, 1.2, n), [0.0, 0.1, 0.2])
    b = tune([3.0], np.linspace(0.0, 0.66, n), [0.0, 0.1, 0.15])
    fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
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
    return FigureResult(
        "fig09",
        "Fundamental frequency against pressure",
        fig,
        ds,
        {
            "omega1_lam1.1_phi0": a.grid()[3][0, :, 0, 0].tolist(),
            "omega1_lam3_phi0": b.grid()[3][0, :, 0, 0].tolist(),
        },
    )


def _paper_sweep(quick):
    c = PAPER_CASE
    return sweep(
        c["prestretch"],
        c["pressure"],
        c["voltage"],
        c["ac"],
        np.linspace(0.5, 12.0, 48 if quick else 200),
        150.0 if quick else 300.0,
        progress=False,
    )


def fig10(quick=False):
    plt = _plt()
    s = _paper_sweep(quick)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    plotting.plot_sweep(s, axes=ax)
    peaks = {}
    for n, key in ((1, "amplitude"), (3, "amplitude"), (5, "amplitude"), (2, "stretch_amplitude")):
        w = s.natural_frequencies[n - 1]
        near = np.abs(s.omega - w) < 0.1 * w
        amp = getattr(s, key)
        peaks[f"{key}_near_omega{n}"] = float(s.omega[near][np.argmax(amp[near])])
    return FigureResult(
        "fig10",
        "Amplitudes of displacement and stretch against Ω",
        fig,
        s.to_xarray(),
        {"peaks": peaks, "natural_frequencies": s.natural_frequencies.tolist()},
    )


def fig11(quick=False):
    plt = _plt()
    c = PAPER_CASE
    w = _section4().omega
    m = dynamic_membrane(c["prestretch"])
    cases = {"a": w[0], "b": w[0] / 2, "c": w[2], "d": 2 * w[0]}
    duration = 150.0 if quick else 300.0
    fig, ax = plt.subplots(4, 2, figsize=(11, 10), constrained_layout=True)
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
    ds = _ds(
        {
            f"apex_height_{k}": ("t", np.interp(t, v.t, v.apex_height), {"units": "A"})
            for k, v in series.items()
        },
        {"t": ("t", t, {"units": "A*sqrt(rho/mu)"})},
        **{f"omega_{k}": v["omega"] for k, v in found.items()},
        **{f"response_{k}": v["response"] for k, v in found.items()},
    )
    return FigureResult(
        "fig11", "Harmonic, superharmonic and subharmonic responses", fig, ds, found
    )


def _membrane_of(case, **kw):
    n = case.normalised()
    return Membrane(n["prestretch"], material_by_name(n["material"]), n["electrode_mass"], **kw)


def fig12(quick=False):
    plt = _plt()
    case = load_case("vhb4910")
    s = case.scales
    m = _membrane_of(case)
    fig, ax = plt.subplots(figsize=(5.5, 4), constrained_layout=True)
    vars_, peaks = {}, {}
    points = 16 if quick else 40
    for kv in (0.0, 2.0, 4.0):
        phi = float(s.to_voltage(kv * 1e3))
        cp = critical_pressure(m, phi)
        vols = np.sort(np.append(np.linspace(0.05 * cp.volume, 1.5 * cp.volume, points), cp.volume))
        p = volume_path(m, vols, phi, stop_on_failure=True)
        v_ml, p_pa = p.volume * s.volume * 1e6, p.pressure * s.pressure
        (line,) = ax.plot(v_ml, np.where(p.stable, p_pa, np.nan), label=f"{kv:g} kV")
        ax.plot(v_ml, np.where(~p.stable, p_pa, np.nan), ":", color=line.get_color())
        key = f"{kv:g}kV"
        vars_[f"volume_{key}"] = (f"point_{key}", v_ml, {"units": "ml"})
        vars_[f"pressure_{key}"] = (f"point_{key}", p_pa, {"units": "Pa"})
        peaks[kv] = float(cp.pressure * s.pressure)
    ax.set_xlabel("volume (ml)")
    ax.set_ylabel("pressure (Pa)")
    ax.set_title("VHB 4910, μ = 25.1 kPa, εr = 4.55 (dotted: unstable)", fontsize="small")
    ax.legend()
    ds = _ds(vars_, {}, case="vhb4910", voltages_kV="0, 2, 4 (assumed: not given in the paper)")
    return FigureResult(
        "fig12", "Pressure–volume curves of VHB 4910", fig, ds, {"peak_pressure_pa": peaks}
    )


def section7_frequencies():
    """Modes 1, 3, 5 of VHB 4905 (Hz), and their dependence on the electrode mass."""
    vhb = load_case("vhb4905")

    def freqs(case):
        n = case.normalised()
        eq = solve_equilibrium(_membrane_of(case), n["pressure"], n["voltage"])
        md = natural_modes(eq, 5)
        return case.scales.to_hz(md.omega), md.kind

    f, kinds = freqs(vhb)
    mass = {
        me: freqs(vhb.with_values(electrode_mass_ratio=me))[0][[0, 2, 4]].tolist()
        for me in (0.0, 1.0, 2.0, 4.0, 8.0)
    }
    return {"hz": {n: float(f[n - 1]) for n in (1, 3, 5)}, "kinds": kinds, "mass_effect": mass}


def fig13(quick=False):
    plt = _plt()
    vhb = load_case("vhb4905")
    n = vhb.normalised()
    m = dynamic_membrane(3.0, electrode_mass=vhb.electrode_mass_ratio)
    duration = float(vhb.scales.to_time(0.5 if quick else 1.0))
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), constrained_layout=True)
    found, series = {}, {}
    for ax, (tag, (hz, _)) in zip(axes, FIG13.items()):
        om = float(vhb.scales.to_omega_from_hz(hz))
        r = respond(m, n["pressure"], 0.0, n["ac"], om, duration)
        t = vhb.scales.from_time(r.trajectory.t)
        z = r.trajectory.apex_height * vhb.scales.length * 1e3
        sel = t >= t[-1] - 0.25
        ax.plot(t[sel], z[sel], lw=0.8)
        dom = float(vhb.scales.to_hz(r.dominant_omega))
        found[tag] = {
            "ac_hz": hz,
            "excitation_hz": 2 * hz,
            "response_hz": dom,
            "response": r.response,
            "amplitude_mm": r.amplitude * vhb.scales.length * 1e3,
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
    ds = _ds(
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


def fig14(quick=False):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 4), constrained_layout=True)
    out, vars_ = {}, {}
    for name in ("sylgard184", "sylgard186"):
        c = load_case(name)
        mem = _membrane_of(c)
        phic = critical_voltage(mem, 0.0).voltage
        phis = phic * np.sqrt(np.linspace(0.0, 1.0, 12 if quick else 30))[:-1]
        w = np.array([natural_modes(solve_equilibrium(mem, 0.0, ph), 1).omega[0] for ph in phis])
        kv = np.append(c.scales.from_voltage(phis), c.scales.from_voltage(phic)) / 1e3
        ratio = np.append(w / w[0], 0.0)
        ax.plot(kv, ratio, label=f"{name}: f(0) = {float(c.scales.to_hz(w[0])):.0f} Hz")
        out[name] = {"f0_hz": float(c.scales.to_hz(w[0])), "loss_of_tension_kv": float(kv[-1])}
        vars_[f"voltage_{name}"] = (f"point_{name}", kv, {"units": "kV"})
        vars_[f"ratio_{name}"] = (f"point_{name}", ratio, {"units": "1"})
    ax.set_xlabel("DC voltage (kV)")
    ax.set_ylabel("f(Φ)/f(0)")
    ax.set_title("flat membranes (assumed parameters: see the presets)", fontsize="small")
    ax.legend(fontsize="small")
    return FigureResult(
        "fig14",
        "Voltage tuning of flat Sylgard membranes",
        fig,
        _ds(vars_, {}, description="f(V)/f(0) of flat membranes"),
        out,
    )


BUILDERS = {
    f.__name__: f
    for f in (
        fig02,
        fig03,
        fig04,
        fig05,
        fig06,
        fig07,
        fig08,
        fig09,
        fig10,
        fig11,
        fig12,
        fig13,
        fig14,
    )
}


def build_and_save(names, out_dir=".", quick=False, dpi=110) -> dict:
    """Build the named figures, save each as PNG in `out_dir`; return their numbers."""
    from pathlib import Path

    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    numbers = {}
    for name in names:
        res = BUILDERS[name](quick)
        res.figure.savefig(out / f"{name}.png", dpi=dpi)
        plt.close(res.figure)
        numbers[name] = res.numbers
    return numbers


def fig13_damped(quick=False):
    """Beyond the paper: Fig. 13 again with the viscoelastic VHB set (issue 8)."""
    plt = _plt()
    from ..membrane.dissipation import Viscoelastic

    vhb = load_case("vhb4905", ["viscoelastic.preset=vhb-wang2016"])
    n = vhb.normalised()
    ve = n["viscoelastic"]
    visco = Viscoelastic(ve["equilibrium_factor"], tuple(ve["moduli"]), tuple(ve["times"]))
    m_el = dynamic_membrane(3.0, electrode_mass=vhb.electrode_mass_ratio)
    m_ve = dynamic_membrane(
        3.0, material_by_name(n["material"]), electrode_mass=vhb.electrode_mass_ratio
    )
    # the same record as Fig. 13: undamped, the subharmonic case grows without bound
    duration = float(vhb.scales.to_time(0.6 if quick else 1.0))
    settle = 0.5 * duration
    rows = {}
    for tag, (hz, _) in FIG13.items():
        om = float(vhb.scales.to_omega_from_hz(hz))
        r0 = _respond_or_none(m_el, n["pressure"], n["ac"], om, duration, settle)
        r1 = _respond_or_none(
            m_ve, n["pressure"], n["ac"], om, duration, settle, viscoelastic=visco
        )
        if r0 is None or r1 is None:  # a run-away undamped resonance: left out, not fatal
            continue
        rows[tag] = {
            "ac_hz": hz,
            "undamped_mm": r0.amplitude * vhb.scales.length * 1e3,
            "viscoelastic_mm": r1.amplitude * vhb.scales.length * 1e3,
            "viscoelastic_response": r1.response,
            "viscoelastic_hz": float(vhb.scales.to_hz(r1.dominant_omega)),
        }
    fig, ax = plt.subplots(figsize=(6.5, 4), constrained_layout=True)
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
    ds = _ds(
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
        settle_s=float(vhb.scales.from_time(settle)),
    )
    return FigureResult(
        "fig13_damped", "Beyond the paper: Fig. 13 with viscoelastic VHB", fig, ds, rows
    )


VISCO_SOURCE = "Wang et al. (2016) three-branch VHB set, as quoted in issue 8"


def _respond_or_none(m, pressure, ac, omega, duration, settle, **kw):
    """A Φdc = 0 response, or None if the motion runs away (an undamped resonance)."""
    from ..errors import NumericalError

    try:
        return respond(m, pressure, 0.0, ac, omega, duration, settle=settle, **kw)
    except NumericalError:
        return None


BUILDERS["fig13_damped"] = fig13_damped


def chart_paper(quick=False):
    """Beyond the paper (issue 9): the Arnold tongues of the paper's case, with the
    excitations of Figs 10 (the sweep at φac = 0.01) and 11 (a–d) marked."""
    plt = _plt()
    from ..analyses.stability_chart import stability_chart

    c = PAPER_CASE
    m = dynamic_membrane(c["prestretch"])
    # quick: the tongues of modes 1-3 only
    ch = stability_chart(
        m, c["pressure"], c["voltage"], (0.5, 12.0), 0.05, modes=3 if quick else 7, progress=False
    )
    w = ch.natural_frequencies
    fig11 = {"a": w[0], "b": w[0] / 2, "c": w[2], "d": 2 * w[0]}
    fig, ax = plt.subplots(figsize=(9, 4.2), constrained_layout=True)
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
    return FigureResult(
        "chart_paper",
        "Beyond the paper: parametric-resonance map of the paper's case",
        fig,
        ch.to_xarray(),
        {
            "fig11": found,
            "tongues": [
                {"mode": t.mode, "k": t.k, "tip": t.tip, "width_at_0.01": t.width_at(0.01)}
                for t in ch.tongues
            ],
            "elapsed_s": ch.stats["elapsed_s"],
        },
    )


def chart_vhb4905(quick=False):
    """Beyond the paper (issue 9): the tongues of the VHB 4905 membrane (Φdc = 0) in Hz and
    kV, with the Fig. 13 excitations (1.5 kV) marked."""
    plt = _plt()
    from ..analyses.stability_chart import stability_chart

    vhb = load_case("vhb4905")
    n, s = vhb.normalised(), vhb.scales
    m = dynamic_membrane(n["prestretch"], electrode_mass=n["electrode_mass"])
    lo, hi = (float(s.to_omega_from_hz(f)) for f in (10.0, 80.0))
    ch = stability_chart(
        m, n["pressure"], 0.0, (lo, hi), float(s.to_voltage(2000.0)), progress=False
    )
    hz, kv = float(s.to_hz(1.0)), float(s.from_voltage(1.0)) / 1e3
    fig, ax = plt.subplots(figsize=(9, 4.2), constrained_layout=True)
    marks = [(float(s.to_omega_from_hz(f)), n["ac"], f"13{tag}") for tag, (f, _) in FIG13.items()]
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
            "paper": what,
            "in_tongues": ch.regions_at(float(s.to_omega_from_hz(f)), n["ac"]),
        }
        for tag, (f, what) in FIG13.items()
    }
    ds = ch.to_xarray()
    ds["frequency_hz"] = ds["omega"] * hz
    ds["ac_kv"] = ds["ac"] * kv
    return FigureResult(
        "chart_vhb4905",
        "Beyond the paper: parametric-resonance map of VHB 4905 (Hz, kV)",
        fig,
        ds,
        {"fig13": found, "elapsed_s": ch.stats["elapsed_s"]},
    )


BUILDERS["chart_paper"] = chart_paper
BUILDERS["chart_vhb4905"] = chart_vhb4905
