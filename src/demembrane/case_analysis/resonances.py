"""The resonances that distort a loudspeaker-type membrane's output (paper §6): the
super- and subharmonic resonances of the fundamental mode inside the operating band, and
the principal tongues of parametric (subharmonic) resonance of the lowest modes."""

from __future__ import annotations

from pathlib import Path

from ..analyses.stability_chart import stability_chart
from ..errors import DemembraneError
from ..present import normalised, si
from ..reports import new_figure, save_figure
from .files import write_dataset


def distortion_warnings(f1_hz: float, band, dc_voltage: float) -> list[str]:
    """Warnings when the input-signal band holds a frequency that drives the fundamental
    mode super- or subharmonically (paper §6).  With Φdc = 0 the excitation is at twice
    the signal frequency (eq 25), so the critical signal frequencies halve."""
    if band is None:
        return []
    lo, hi = band
    k = 1.0 if dc_voltage != 0 else 0.5  # signal frequency per excitation frequency
    out = []
    for name, f_exc in (("superharmonic", f1_hz / 2), ("subharmonic", 2 * f1_hz)):
        f_sig = k * f_exc
        if lo <= f_sig <= hi:
            out.append(
                f"{name} resonance: a signal at {f_sig:.4g} Hz (inside the operating band "
                f"{lo:g}–{hi:g} Hz) excites the fundamental mode ({f1_hz:.4g} Hz) at "
                f"{'twice' if name == 'superharmonic' else 'half'} the excitation "
                "frequency, which distorts the output (paper §6); tune ω1 away from it"
            )
    return out


def parametric_step(case, setup, ac: float, signal_hz, out: Path):
    """The principal tongues of modes 1–3 over the signal band, up to 1.5× the operating
    AC amplitude `ac` (normalised): a figure, a dataset, the summary's rows and warnings
    for band frequencies inside a tongue at `ac`.  Viscous damping from the case is
    included; a viscoelastic case gets the undamped tongues (shooting carries no internal
    state) and a note."""
    s = case.scales
    lo, hi = (float(w) for w in normalised(signal_hz[[0, -1]], "sqrt(mu/rho)/A", s, "Hz"))
    try:
        ch = stability_chart(
            setup.membrane.on("dynamics").build(),
            setup.loads.pressure,
            setup.loads.voltage,
            (lo, hi),
            1.5 * ac,
            damping=setup.damping,
            modes=3,
            orders=(1,),
            progress=False,
        )
    except DemembraneError as exc:
        return [{"error": str(exc)}], []
    # SI per normalised unit, as the plot's scales: Hz per unit of Ω, kV per unit of φ
    hz, kv = si(1.0, "sqrt(mu/rho)/A", s, "Hz"), si(1.0, "H*sqrt(mu/epsilon)", s, "kV")
    save_figure(_chart_figure(case, ch, ac, signal_hz, hz, kv), out, "parametric")
    ds = ch.to_xarray()
    ds["frequency_hz"] = (ds["omega"] * hz).assign_attrs(units="Hz", long_name="AC frequency")
    write_dataset(out / "parametric.nc", ds, case)
    rows, warnings = [], []
    for t in ch.tongues:
        row = _tongue_row(t, ac, hz, kv)
        rows.append(row)
        warnings += _tongue_warnings(case, row, ac * kv * 1e3)
    if setup.viscoelastic is not None:
        rows.append({"note": "viscoelastic branches are not included in the tongues"})
    return rows, warnings


def _chart_figure(case, ch, ac, signal_hz, hz, kv):
    """The chart in Hz and kV, the operating AC amplitude dashed, the band shaded."""
    fig, ax = new_figure((8, 4))
    ch.plot(
        ax=ax, omega_scale=hz, ac_scale=kv, units=("signal frequency (Hz)", "AC amplitude (kV)")
    )
    ax.axhline(ac * kv, color="k", lw=0.7, ls="--")
    ax.annotate(
        "operating AC amplitude",
        (signal_hz[0], ac * kv),
        textcoords="offset points",
        xytext=(2, 3),
        fontsize="x-small",
    )
    if case.band is not None:
        ax.axvspan(*case.band, color="tab:orange", alpha=0.12)
    return fig


def _tongue_row(t, ac, hz, kv) -> dict:
    """A tongue in the summary: its tip (Hz), threshold (V) and the unstable signal
    frequencies (Hz) at the operating amplitude `ac`, and whether they are uncertain."""
    w = t.width_at(ac)
    return {
        "mode": t.mode,
        "tip_hz": t.tip * hz,
        "threshold_v": None if t.threshold is None else t.threshold * kv * 1e3,
        "unstable_hz_at_operating_ac": [w[0] * hz, w[1] * hz] if w else None,
        # a cut through a boundary segment the tracer could not resolve is not a number to trust
        "uncertain_at_operating_ac": any(u for _, u in t.cuts_at(ac)) or not t.resolved_at(ac),
        # the AC amplitudes (V) where the tongue could not be traced (`Tongue.unresolved`)
        "unresolved_v": None if t.unresolved is None else [v * kv * 1e3 for v in t.unresolved],
    }


def _tongue_warnings(case, row, ac_v) -> list[str]:
    """Warnings of a tongue `row` at the operating AC amplitude `ac_v` (V): an unresolved
    boundary, and unstable signal frequencies inside the operating band."""
    out = []
    mode, span = row["mode"], row["unstable_hz_at_operating_ac"]
    if row["uncertain_at_operating_ac"]:
        out.append(
            f"the boundary of mode {mode}'s principal tongue at the operating AC amplitude "
            f"{ac_v:.4g} V is not resolved (another mode's multipliers cross it, another "
            "harmonic orbit than the one from rest may be followed, or the tongue could not "
            "be traced there: see the notes); its width there is uncertain"
        )
    if span and case.band is not None and span[0] <= case.band[1] and span[1] >= case.band[0]:
        out.append(
            f"subharmonic (parametric) resonance: at the operating AC amplitude "
            f"{ac_v:.4g} V, signals at {span[0]:.4g}–{span[1]:.4g} Hz (in the band) "
            f"lie in the principal tongue of mode {mode}, where the harmonic response is "
            "unstable and a response at half the excitation frequency grows"
        )
    return out


def tongue_lines(tongues) -> list[str]:
    """The report's line for each row of `parametric_step` (a tongue, a note or an error)."""
    out = []
    for t in tongues:
        if "mode" not in t:
            out.append(t.get("note") or t.get("error"))
            continue
        span = t["unstable_hz_at_operating_ac"]
        where = f"{span[0]:.4g}–{span[1]:.4g} Hz" if span else "none"
        if t.get("uncertain_at_operating_ac"):
            where += " (boundary not resolved there: uncertain)"
        band = t.get("unresolved_v")
        if t["threshold_v"] is None and band:
            thr = f"not known (not traced at {band[0]:.4g}–{band[1]:.4g} V: uncertain)"
        elif t["threshold_v"] is None:
            thr = "no instability found up to 1.5× the operating amplitude"
        elif t["threshold_v"] == 0:
            thr = "0 (no damping)"
        else:
            thr = f"{t['threshold_v']:.4g} V"
        out.append(
            f"mode {t['mode']}: tip {t['tip_hz']:.4g} Hz, threshold {thr}, unstable "
            f"signal frequencies at the operating amplitude: {where}"
        )
    return out
