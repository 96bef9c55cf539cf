"""`demembrane analyze CASE`: one report on a user's own membrane.

It gives the equilibrium shape and stretches at the case's loads, the distance
to the critical state, the natural frequencies and modes (in-plane and
out-of-plane marked), the frequency response over a band around the lowest
modes, the principal tongues of parametric (subharmonic) resonance of the
lowest modes in the (signal frequency, AC amplitude) plane, and — for a
loudspeaker-type use — warnings when ω1/2 or 2ω1 falls in the case's operating
band, or when the operating AC amplitude puts band frequencies inside a tongue,
since superharmonic and subharmonic responses distort the output (paper §6).
Everything is written as figures, datasets and report.md / report.html.
"""

from __future__ import annotations

import html
import sys
import time
from pathlib import Path

import numpy as np

from . import Membrane, material_by_name, natural_modes, solve_equilibrium
from .analyses.critical import critical_pressure, critical_voltage
from .analyses.sweep import sweep
from .errors import DemembraneError
from .io import write_result


def _membrane(case, **kw):
    n = case.normalised()
    return Membrane(n["prestretch"], material_by_name(n["material"]), n["electrode_mass"], **kw)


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


def analyze(
    case, out_dir="analysis", quick: bool = False, progress: bool = True, modes: int = 6
) -> dict:
    """Analyse a case; write figures, datasets and a report into the folder `out_dir`.

    The folder is written as a whole (`io.atomic_folder`): everything goes into a
    temporary sibling folder that replaces `out_dir` only when the report is
    complete, so an interrupted run leaves the previous analysis as it was.
    matplotlib and the folder are checked before any computing.
    """
    from .io import atomic_folder, check_out_dir
    from .plotting import require_matplotlib

    require_matplotlib("analyze")
    check_out_dir(out_dir, "out_dir")
    with atomic_folder(out_dir, "out_dir") as tmp:
        return _analyze(case, tmp, quick, progress, modes)


def _analyze(case, out: Path, quick: bool, progress: bool, modes: int) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import plotting
    from .cases import state_flags

    s = case.scales
    n = case.normalised()
    t0 = time.perf_counter()
    steps = [
        "equilibrium",
        "critical state",
        "modes",
        "frequency response",
        "parametric resonance",
        "report",
    ]
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(steps), desc="analyze", file=sys.stderr, leave=False)

    def tick(name):
        if bar:
            bar.set_postfix_str(name)
            bar.update()

    m = _membrane(case)
    eq = solve_equilibrium(m, n["pressure"], n["voltage"])
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
    ax[0].plot(eq.r * s.length * 1e3, eq.z * s.length * 1e3)
    ax[0].set_xlabel("r (mm)")
    ax[0].set_ylabel("z (mm)")
    ax[0].set_title("equilibrium shape", fontsize="small")
    plotting.plot_stretches([eq], axes=ax[1:], vary=None)
    fig.savefig(out / "equilibrium.png", dpi=110)
    plt.close(fig)
    ds = eq.to_xarray()
    ds = ds.assign(
        r_m=("R", eq.r * s.length, {"units": "m"}),
        z_m=("R", eq.z * s.length, {"units": "m"}),
        sigma1_pa=("R", eq.sigma1 * s.stress, {"units": "Pa"}),
        sigma2_pa=("R", eq.sigma2 * s.stress, {"units": "Pa"}),
        true_field_v_per_m=("R", eq.true_field * s.field, {"units": "V/m"}),
    )
    write_result(out / "equilibrium.nc", ds)
    tick("equilibrium")

    crit = {}
    try:
        cp = critical_pressure(m, n["voltage"])
        crit["critical_pressure_pa"] = float(cp.pressure * s.pressure)
        crit["pressure_margin"] = 1 - case.pressure / crit["critical_pressure_pa"]
    except DemembraneError as exc:
        crit["critical_pressure_error"] = str(exc)
    try:
        cv = critical_voltage(m, n["pressure"])
        crit["critical_voltage_v"] = float(cv.voltage * s.voltage)
        crit["voltage_margin"] = 1 - case.voltage / crit["critical_voltage_v"]
    except DemembraneError as exc:
        crit["critical_voltage_error"] = str(exc)
    tick("critical state")

    md = natural_modes(eq, modes)
    f_hz = s.to_hz(md.omega)
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
    plotting.plot_modes(md, list(range(1, min(modes, 4) + 1)), axes=ax)
    fig.savefig(out / "modes.png", dpi=110)
    plt.close(fig)
    write_result(
        out / "modes.nc", md.to_xarray().assign(frequency_hz=("mode", f_hz, {"units": "Hz"}))
    )
    tick("modes")

    # response over a band of excitation frequencies around the lowest modes
    f1 = float(f_hz[0])
    top = float(f_hz[min(4, modes - 1)])
    exc_hz = np.linspace(0.3 * f1, 1.15 * top, 40 if quick else 150)
    dc = case.voltage != 0
    signal_hz = exc_hz if dc else exc_hz / 2  # Φdc = 0: excitation at twice the signal
    ac = n["ac"] if n["ac"] > 0 else 0.1 * max(n["voltage"], 0.05)
    periods = 60 if quick else 150
    duration = float(s.to_time(periods / f1))
    sw = sweep(
        n["prestretch"],
        n["pressure"],
        n["voltage"],
        ac,
        s.to_omega_from_hz(signal_hz),
        duration,
        material=n["material"],
        electrode_mass=n["electrode_mass"],
        progress=False,
    )
    fig, ax = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for a, y in zip(ax, (sw.amplitude * s.length * 1e3, sw.stretch_amplitude)):
        a.plot(signal_hz, y, "k.-", lw=0.8, ms=3)
        # log scale where there is something to scale: a flat membrane under voltage alone
        # has no apex motion (all zeros; a log axis warned "no positive values" on stderr)
        if np.any(np.asarray(y, float) > 0):
            a.set_yscale("log")
    for a in ax:
        for w, kind in zip(f_hz, md.kind):
            fs = w if dc else w / 2
            if signal_hz[0] <= fs <= signal_hz[-1]:
                a.axvline(
                    fs,
                    color="tab:red" if kind == "out-of-plane" else "tab:blue",
                    ls="-" if kind == "out-of-plane" else "--",
                    lw=0.7,
                )
        if case.band is not None:
            a.axvspan(*case.band, color="tab:orange", alpha=0.15, label="operating band")
        a.set_xlabel("signal frequency (Hz)")
    ax[0].set_ylabel("apex amplitude (mm)")
    ax[1].set_ylabel("apex stretch amplitude")
    fig.savefig(out / "response.png", dpi=110)
    plt.close(fig)
    write_result(
        out / "response.nc",
        sw.to_xarray().assign_coords(signal_hz=("omega", signal_hz, {"units": "Hz"})),
    )
    tick("frequency response")

    tongues, tongue_warnings = _parametric(case, n, ac, signal_hz, out)
    tick("parametric resonance")

    warnings = state_flags(eq, case) + distortion_warnings(f1, case.band, case.voltage)
    warnings += tongue_warnings
    summary = {
        "case": case.name,
        "prestretch": case.prestretch,
        "pressure_pa": case.pressure,
        "voltage_v": case.voltage,
        "apex_height_m": eq.apex_height * s.length,
        "volume_m3": eq.volume * s.volume,
        "apex_stretch": eq.apex_stretch,
        "max_true_field_v_per_m": float(np.max(eq.true_field) * s.field),
        "stable": eq.stable,
        **crit,
        "frequencies_hz": f_hz.tolist(),
        "kinds": md.kind,
        "warnings": warnings,
        "response_ac_v": float(s.from_voltage(ac)),
        "parametric_tongues": tongues,
        "elapsed_s": time.perf_counter() - t0,
    }
    (out / "report.md").write_text(_markdown(summary))
    (out / "report.html").write_text(_html(summary))
    write_result(out / "summary.json", record=summary)
    tick("report")
    if bar:
        bar.close()
    return summary


def _parametric(case, n, ac, signal_hz, out):
    """The principal tongues of modes 1–3 over the signal band, up to 1.5× the operating
    AC amplitude `ac` (normalised); a figure, a dataset, and warnings for band frequencies
    inside a tongue at `ac`.  Viscous damping from the case is included; a viscoelastic
    case gets the undamped tongues (shooting carries no internal state) and a note."""
    import matplotlib.pyplot as plt

    from .analyses.response import dynamic_membrane
    from .analyses.stability_chart import stability_chart
    from .membrane.dissipation import Damping

    s = case.scales
    damping = Damping(**n["damping"]) if n.get("damping") else None
    m = dynamic_membrane(n["prestretch"], material_by_name(n["material"]), n["electrode_mass"])
    lo, hi = (float(w) for w in s.to_omega_from_hz(np.array([signal_hz[0], signal_hz[-1]])))
    try:
        ch = stability_chart(
            m,
            n["pressure"],
            n["voltage"],
            (lo, hi),
            1.5 * ac,
            damping=damping,
            modes=3,
            orders=(1,),
            progress=False,
        )
    except DemembraneError as exc:
        return [{"error": str(exc)}], []
    hz, kv = float(s.to_hz(1.0)), float(s.from_voltage(1.0)) / 1e3
    ax = ch.plot(omega_scale=hz, ac_scale=kv, units=("signal frequency (Hz)", "AC amplitude (kV)"))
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
    ax.figure.savefig(out / "parametric.png", dpi=110)
    plt.close(ax.figure)
    ds = ch.to_xarray()
    ds["frequency_hz"] = ds["omega"] * hz
    ds["ac_kv"] = ds["ac"] * kv
    write_result(out / "parametric.nc", ds)
    rows, warnings = [], []
    for t in ch.tongues:
        w = t.width_at(ac)
        span = [w[0] * hz, w[1] * hz] if w else None
        # a cut through a boundary segment the tracer could not resolve is not a number to trust
        uncertain = any(u for _, u in t.cuts_at(ac))
        rows.append(
            {
                "mode": t.mode,
                "tip_hz": t.tip * hz,
                "threshold_v": None if t.threshold is None else t.threshold * kv * 1e3,
                "unstable_hz_at_operating_ac": span,
                "uncertain_at_operating_ac": uncertain,
            }
        )
        if uncertain:
            warnings.append(
                f"the boundary of mode {t.mode}'s principal tongue at the operating AC amplitude "
                f"{ac * kv * 1e3:.4g} V is not resolved (another mode's multipliers cross it); "
                "its width there is uncertain"
            )
        if span and case.band is not None and span[0] <= case.band[1] and span[1] >= case.band[0]:
            warnings.append(
                f"subharmonic (parametric) resonance: at the operating AC amplitude "
                f"{ac * kv * 1e3:.4g} V, signals at {span[0]:.4g}–{span[1]:.4g} Hz (in the band) "
                f"lie in the principal tongue of mode {t.mode}, where the harmonic response is "
                "unstable and a response at half the excitation frequency grows"
            )
    if n.get("viscoelastic"):
        rows.append({"note": "viscoelastic branches are not included in the tongues"})
    return rows, warnings


def _lines(summary):
    sm = summary
    yield f"# demembrane analysis of case `{sm['case']}`"
    yield ""
    if sm["warnings"]:
        yield "## Warnings"
        yield ""
        for w in sm["warnings"]:
            yield f"- **{w}**"
        yield ""
    yield "## Equilibrium at the case's loads"
    yield ""
    yield (
        f"Pressure {sm['pressure_pa']:g} Pa, DC voltage {sm['voltage_v']:g} V: apex height "
        f"{sm['apex_height_m'] * 1e3:.4g} mm, volume {sm['volume_m3'] * 1e6:.4g} ml, apex "
        f"stretch {sm['apex_stretch']:.4g}, largest true field "
        f"{sm['max_true_field_v_per_m']:.3g} V/m ({'stable' if sm['stable'] else 'UNSTABLE'})."
    )
    yield ""
    yield "![equilibrium](equilibrium.png)"
    yield ""
    yield "## Distance to the critical state"
    yield ""
    if "critical_pressure_pa" in sm:
        yield (
            f"- critical pressure at this voltage: {sm['critical_pressure_pa']:.4g} Pa "
            f"(margin {100 * sm['pressure_margin']:.1f}%)"
        )
    if "critical_voltage_v" in sm:
        yield (
            f"- critical voltage at this pressure: {sm['critical_voltage_v']:.4g} V "
            f"(margin {100 * sm['voltage_margin']:.1f}%)"
        )
    for k in ("critical_pressure_error", "critical_voltage_error"):
        if k in sm:
            yield f"- {sm[k]}"
    yield ""
    yield "## Natural frequencies"
    yield ""
    yield "| mode | frequency (Hz) | kind |"
    yield "| --- | --- | --- |"
    for i, (f, k) in enumerate(zip(sm["frequencies_hz"], sm["kinds"]), 1):
        yield f"| {i} | {f:.2f} | {k} |"
    yield ""
    yield "![modes](modes.png)"
    yield ""
    yield "## Frequency response"
    yield ""
    yield (
        f"Undamped response to an AC amplitude of {sm['response_ac_v']:.4g} V over a band "
        "around the lowest modes (out-of-plane modes solid, in-plane dashed)."
    )
    yield ""
    yield "![response](response.png)"
    yield ""
    yield "## Parametric (subharmonic) resonance"
    yield ""
    yield (
        "Principal tongues of the lowest modes: inside, the harmonic response to the AC "
        "voltage is unstable and a response at half the excitation frequency grows "
        "(traced by continuation of periodic orbits; dashed: the single-mode estimate)."
    )
    yield ""
    for t in sm.get("parametric_tongues", []):
        if "mode" in t:
            span = t["unstable_hz_at_operating_ac"]
            where = f"{span[0]:.4g}–{span[1]:.4g} Hz" if span else "none"
            if span and t.get("uncertain_at_operating_ac"):
                where += " (boundary not resolved there: uncertain)"
            if t["threshold_v"] is None:
                thr = "no instability found up to 1.5× the operating amplitude"
            elif t["threshold_v"] == 0:
                thr = "0 (no damping)"
            else:
                thr = f"{t['threshold_v']:.4g} V"
            yield (
                f"- mode {t['mode']}: tip {t['tip_hz']:.4g} Hz, threshold {thr}, unstable "
                f"signal frequencies at the operating amplitude: {where}"
            )
        else:
            yield f"- {t.get('note') or t.get('error')}"
    yield ""
    yield "![parametric](parametric.png)"
    yield ""
    yield (
        "Data: `equilibrium.nc`, `modes.nc`, `response.nc`, `parametric.nc`, `summary.json` "
        f"(computed in {sm['elapsed_s']:.1f} s)."
    )


def _markdown(summary):
    return "\n".join(_lines(summary)) + "\n"


def _html(summary):
    """A plain HTML rendering of the same report."""
    body, in_table, in_list = [], False, False
    for line in _lines(summary):
        if line.startswith("| ---"):
            continue
        if line.startswith("|"):
            cells = [html.escape(c.strip()) for c in line.strip("|").split("|")]
            if not in_table:
                body.append("<table>")
                in_table = True
            body.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
            continue
        if in_table:
            body.append("</table>")
            in_table = False
        if line.startswith("- "):
            if not in_list:
                body.append("<ul>")
                in_list = True
            body.append(f"<li>{html.escape(line[2:].replace('**', ''))}</li>")
            continue
        if in_list:
            body.append("</ul>")
            in_list = False
        if line.startswith("# "):
            body.append(f"<h1>{html.escape(line[2:])}</h1>")
        elif line.startswith("## "):
            body.append(f"<h2>{html.escape(line[3:])}</h2>")
        elif line.startswith("!["):
            src = line[line.index("(") + 1 : -1]
            body.append(f"<img src='{html.escape(src)}' style='max-width:100%'>")
        elif line:
            body.append(f"<p>{html.escape(line)}</p>")
    if in_table:
        body.append("</table>")
    if in_list:
        body.append("</ul>")
    return (
        "<!doctype html><html><head><meta charset='utf-8'><title>demembrane analysis"
        "</title></head><body>" + "\n".join(body) + "</body></html>\n"
    )
