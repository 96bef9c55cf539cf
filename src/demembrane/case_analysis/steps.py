"""The steps of `analyze` that need no resonance theory: the equilibrium at the case's
loads, the distance to the critical state, the natural modes and the frequency response.

Each step computes, draws its figure, writes its dataset into the report folder and
returns what the summary says of it.  Values are computed normalised (docs/model.md) and
shown in SI through `demembrane.present`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import natural_modes, plotting, solve_equilibrium
from ..analyses.critical import critical_pressure, critical_voltage
from ..analyses.sweep import sweep
from ..errors import DemembraneError
from ..present import normalised, si
from ..reports import new_figure, save_figure
from .files import write_dataset


def equilibrium_step(case, setup, membrane, out: Path):
    """The equilibrium at the case's pressure and DC voltage: figure, dataset (normalised
    and SI) and the state."""
    s = case.scales
    eq = solve_equilibrium(membrane, setup.loads.pressure, setup.loads.voltage)
    fig, ax = new_figure((13, 3.8), 1, 3)
    ax[0].plot(si(eq.r, "A", s, "mm"), si(eq.z, "A", s, "mm"))
    ax[0].set_xlabel("r (mm)")
    ax[0].set_ylabel("z (mm)")
    ax[0].set_title("equilibrium shape", fontsize="small")
    plotting.plot_stretches([eq], axes=ax[1:], vary=None)
    save_figure(fig, out, "equilibrium")
    write_dataset(out / "equilibrium.nc", eq.to_xarray(), case)
    return eq


def equilibrium_summary(case, eq) -> dict:
    """The summary's lines on the equilibrium, in SI."""
    s = case.scales
    return {
        "apex_height_m": si(eq.apex_height, "A", s),
        "volume_m3": si(eq.volume, "A^3", s),
        "apex_stretch": eq.apex_stretch,
        "max_true_field_v_per_m": si(np.max(eq.true_field), "sqrt(mu/epsilon)", s),
        "stable": eq.stable,
    }


def critical_step(case, setup, membrane) -> dict:
    """The critical pressure at the case's voltage and the critical voltage at its pressure
    (Pa, V), and the margins of the case's loads to them; or why one was not found."""
    s, loads = case.scales, setup.loads
    crit = {}
    try:
        cp = critical_pressure(membrane, loads.voltage)
        crit["critical_pressure_pa"] = si(cp.pressure, "mu*H/A", s)
        crit["pressure_margin"] = 1 - case.pressure / crit["critical_pressure_pa"]
        crit["critical_pressure_kind"], crit["critical_pressure_note"] = cp.kind, cp.note
    except DemembraneError as exc:
        crit["critical_pressure_error"] = str(exc)
    try:
        cv = critical_voltage(membrane, loads.pressure)
        crit["critical_voltage_v"] = si(cv.voltage, "H*sqrt(mu/epsilon)", s)
        crit["voltage_margin"] = 1 - case.voltage / crit["critical_voltage_v"]
        crit["critical_voltage_kind"], crit["critical_voltage_note"] = cv.kind, cv.note
    except DemembraneError as exc:
        crit["critical_voltage_error"] = str(exc)
    return crit


def modes_step(case, eq, count: int, out: Path):
    """The `count` lowest natural modes about `eq`: figure, dataset, and their
    frequencies in Hz."""
    md = natural_modes(eq, count=count)
    f_hz = si(md.omega, "sqrt(mu/rho)/A", case.scales, "Hz")
    fig, ax = new_figure((13, 3.8), 1, 3)
    plotting.plot_modes(md, list(range(1, min(count, 4) + 1)), axes=ax)
    save_figure(fig, out, "modes")
    ds = md.to_xarray().assign(frequency_hz=("mode", f_hz, {"units": "Hz"}))
    write_dataset(out / "modes.nc", ds, case)
    return md, f_hz


@dataclass(frozen=True)
class Band:
    """The frequency response's band: signal frequencies (Hz) and the operating AC
    amplitude φac (normalised) at which it is computed."""

    signal_hz: np.ndarray
    ac: float
    dc: bool  # a DC voltage: the excitation is at the signal frequency, else at twice it


def response_band(case, setup, f_hz, count: int, quick: bool) -> Band:
    """Signal frequencies from 0.3 f1 to 1.15× the fifth mode's frequency (or the highest
    computed), and the AC amplitude: the case's, or 10% of its DC voltage (at least 0.05)."""
    f1 = float(f_hz[0])
    top = float(f_hz[min(4, count - 1)])
    exc_hz = np.linspace(0.3 * f1, 1.15 * top, 40 if quick else 150)
    dc = case.voltage != 0
    signal_hz = exc_hz if dc else exc_hz / 2  # Φdc = 0: excitation at twice the signal
    loads = setup.loads
    ac = loads.ac if loads.ac > 0 else 0.1 * max(loads.voltage, 0.05)
    return Band(signal_hz, ac, dc)


def response_step(case, setup, md, f_hz, band: Band, quick: bool, out: Path):
    """The undamped frequency response over the band: figure and dataset."""
    s, loads = case.scales, setup.loads
    periods = 60 if quick else 150
    duration = normalised(periods / float(f_hz[0]), "A*sqrt(rho/mu)", s)
    sw = sweep(
        setup.membrane.on("dynamics"),
        loads.pressure,
        loads.voltage,
        band.ac,
        normalised(band.signal_hz, "sqrt(mu/rho)/A", s, "Hz"),
        duration,
        progress=False,
    )
    fig = _response_figure(case, sw, md, f_hz, band)
    save_figure(fig, out, "response")
    ds = sw.to_xarray().assign_coords(signal_hz=("omega", band.signal_hz, {"units": "Hz"}))
    write_dataset(out / "response.nc", ds, case)


def _response_figure(case, sw, md, f_hz, band: Band):
    """Apex amplitude (mm) and stretch amplitude against the signal frequency, the modes'
    frequencies marked (out-of-plane solid, in-plane dashed) and the operating band shaded."""
    signal_hz = band.signal_hz
    fig, ax = new_figure((11, 4), 1, 2)
    for a, y in zip(ax, (si(sw.amplitude, "A", case.scales, "mm"), sw.stretch_amplitude)):
        a.plot(signal_hz, y, "k.-", lw=0.8, ms=3)
        # log scale where there is something to scale: a flat membrane under voltage alone
        # has no apex motion (all zeros; a log axis warned "no positive values" on stderr)
        if np.any(np.asarray(y, float) > 0):
            a.set_yscale("log")
    for a in ax:
        for w, kind in zip(f_hz, md.kind):
            fs = w if band.dc else w / 2
            if signal_hz[0] <= fs <= signal_hz[-1]:
                out_of_plane = kind == "out-of-plane"
                color, ls = ("tab:red", "-") if out_of_plane else ("tab:blue", "--")
                a.axvline(fs, color=color, ls=ls, lw=0.7)
        if case.band is not None:
            a.axvspan(*case.band, color="tab:orange", alpha=0.15, label="operating band")
        a.set_xlabel("signal frequency (Hz)")
    ax[0].set_ylabel("apex amplitude (mm)")
    ax[1].set_ylabel("apex stretch amplitude")
    return fig
