"""The report of `analyze`: its blocks, from the summary (SI units)."""

from __future__ import annotations

from ..present import si
from ..reports import Bullets, Heading, Image, Paragraph, Table
from .resonances import tongue_lines

TITLE = "demembrane analysis"


def _first(sm, load: str) -> str:
    """What the critical state is (fold, bifurcation, loss of tension) and its note."""
    kind = sm.get(f"critical_{load}_kind", "fold")
    note = sm.get(f"critical_{load}_note", "")
    return f"first instability: {kind}" + (f"; {note}" if note else "")


def _critical_lines(sm) -> list[str]:
    out = []
    if "critical_pressure_pa" in sm:
        out.append(
            f"critical pressure at this voltage: {sm['critical_pressure_pa']:.4g} Pa "
            f"(margin {100 * sm['pressure_margin']:.1f}%; {_first(sm, 'pressure')})"
        )
    if "critical_voltage_v" in sm:
        out.append(
            f"critical voltage at this pressure: {sm['critical_voltage_v']:.4g} V "
            f"(margin {100 * sm['voltage_margin']:.1f}%; {_first(sm, 'voltage')})"
        )
    return out + [sm[k] for k in ("critical_pressure_error", "critical_voltage_error") if k in sm]


def _equilibrium_text(sm, scales) -> str:
    height, volume = (
        si(sm["apex_height_m"], "m", scales, "mm"),
        si(sm["volume_m3"], "m^3", scales, "ml"),
    )
    return (
        f"Pressure {sm['pressure_pa']:g} Pa, DC voltage {sm['voltage_v']:g} V: apex height "
        f"{height:.4g} mm, volume {volume:.4g} ml, apex "
        f"stretch {sm['apex_stretch']:.4g}, largest true field "
        f"{sm['max_true_field_v_per_m']:.3g} V/m ({'stable' if sm['stable'] else 'UNSTABLE'})."
    )


def modes_table(sm) -> Table:
    """The modes table: every mode of the summary's whole spectrum (`spectrum_step`)."""
    m = sm["modes"]
    header = ("n", "k", "kind", "multiplicity", "frequency (Hz)", "driven by", "band signals")
    rows = tuple(
        (str(n), str(k), kind, str(mult), f"{f:.2f}", drive, mark or "—")
        for n, k, kind, mult, f, drive, mark in zip(
            m["harmonic"],
            m["index"],
            m["kind"],
            m["multiplicity"],
            m["frequency_hz"],
            m["driven_by"],
            m["in_band"],
        )
    )
    return Table(header, rows)


def _modes_text(sm) -> str:
    m = sm["modes"]
    return (
        f"Every mode up to {sm['modes_listed_up_to_hz']:.4g} Hz, of every harmonic n "
        f"(n nodal diameters; each n ≥ 1 a degenerate pair) and the torsional modes: "
        f"{len(m['harmonic'])} frequencies, sorted; the computation lists every mode below "
        f"{sm['modes_complete_below_hz']:.4g} Hz, so none is missing. {sm['modes_note']} "
        "Band signals: a signal in the operating band excites the mode at its frequency "
        "(resonance) or at twice it (parametric); with no DC voltage the excitation is at "
        "twice the signal frequency (eq 25). The figure shows the r–z modes 1–4."
    )


def report_blocks(sm, scales) -> list:
    """The report of the summary `sm` (SI) as blocks (`demembrane.reports`); `scales` are
    the case's (for the display units)."""
    blocks = [Heading(f"demembrane analysis of case `{sm['case']}`", 1)]
    if sm["warnings"]:
        blocks += [Heading("Warnings"), Bullets(tuple(f"**{w}**" for w in sm["warnings"]))]
    blocks += [
        Heading("Equilibrium at the case's loads"),
        Paragraph(_equilibrium_text(sm, scales)),
        Image("equilibrium.png", "equilibrium"),
        Heading("Distance to the critical state"),
        Bullets(tuple(_critical_lines(sm))),
        Heading("Natural frequencies"),
        Paragraph(_modes_text(sm)),
        modes_table(sm),
        Image("modes.png", "modes"),
        Heading("Frequency response"),
        Paragraph(
            f"Undamped response to an AC amplitude of {sm['response_ac_v']:.4g} V over a band "
            "around the lowest r–z modes (out-of-plane modes solid, in-plane dashed)."
        ),
        Image("response.png", "response"),
        Heading("Parametric (subharmonic) resonance"),
        Paragraph(
            "Principal tongues of the lowest r–z modes: inside, the harmonic response to the AC "
            "voltage is unstable and a response at half the excitation frequency grows "
            "(traced by continuation of periodic orbits; dashed: the single-mode estimate)."
        ),
        Bullets(tuple(tongue_lines(sm.get("parametric_tongues", [])))),
        Image("parametric.png", "parametric"),
        Paragraph(
            "Data: `equilibrium.nc`, `modes.nc` (r–z modes), `spectrum.nc` (every mode of the "
            "table), `response.nc`, `parametric.nc`, `summary.json` "
            f"(computed in {sm['elapsed_s']:.1f} s)."
        ),
    ]
    return blocks
