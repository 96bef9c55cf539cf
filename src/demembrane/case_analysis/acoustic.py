"""The acoustic report: SPL, THD and harmonics of a case (`demembrane acoustic`), and the
`analyze` section of a case with an operating band and a listening distance."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io import write_result
from ..present import present
from ..reports import Bullets, Heading, Image, Paragraph, Table, write_report
from ..reports.figures import new_figure, save_figure

TITLE = "demembrane acoustic output"


def dataset(res):
    """The result's dataset, in SI with the case's scales (units in attributes)."""
    return present(res.to_xarray(), res.scales)


def write_figure(res, folder, name: str = "acoustic", marks=(), fmt: str = "png") -> Path:
    """The SPL / THD / harmonics figure as ``folder/name.<fmt>``."""
    fig, axes = new_figure((13, 3.8), 1, 3)
    res.plot(axes=axes, marks=marks)
    return save_figure(fig, folder, name, (fmt,))[0]


def summary(res) -> dict:
    """The headline numbers (SI with scales): the range, the peak SPL, the largest THD in
    the band, the points inside a tongue and the unconverged ones."""
    hz = res.frequency_hz
    f = hz if hz is not None else res.omega
    ok = res.converged

    def to(w):
        return res.scales.to_hz(w) if res.scales is not None else w

    out = {
        "model": res.settings.model,
        "points": len(res.points),
        "converged": int(ok.sum()),
        "methods": sorted(set(m for m in res.methods if m)),
        "in_tongue": [float(x) for x in f[res.in_tongue]],
        "failed": [float(x) for x in f[~ok]],
        "unbounded": [float(x) for x, p in zip(f, res.points) if p.converged and p.message],
        "tongues": [
            (t["mode"], float(to(t["omega_low"])), float(to(t["omega_high"]))) for t in res.tongues
        ],
        "notes": list(res.notes),
    }
    spl = res.spl()
    if ok.any():
        levels = spl[:, 0] if spl is not None else np.abs(res.pressure[:, 0])
        k = int(np.nanargmax(np.where(ok, levels, -np.inf)))
        out |= {"peak_frequency": float(f[k]), "peak_level": float(levels[k])}
        thd = np.where(ok, res.thd, np.nan)
        sel = np.ones_like(ok) if res.band is None or hz is None else (
            (hz >= res.band[0]) & (hz <= res.band[1])
        )  # fmt: skip
        if np.any(sel & ok):
            j = int(np.nanargmax(np.where(sel & ok, thd, -np.inf)))
            out |= {"max_thd": float(thd[j]), "max_thd_frequency": float(f[j])}
    return out


def _lines(sm, unit: str, level: str) -> list[str]:
    out = list(sm["notes"])
    if "peak_level" in sm:
        out.append(f"peak of the fundamental: {sm['peak_level']:.4g} {level} at "
                   f"{sm['peak_frequency']:.4g} {unit}")  # fmt: skip
    if "max_thd" in sm:
        out.append(f"largest THD (in the band, if any): {100 * sm['max_thd']:.3g}% at "
                   f"{sm['max_thd_frequency']:.4g} {unit}")  # fmt: skip
    if sm["in_tongue"]:
        out.append(
            f"{len(sm['in_tongue'])} points inside a parametric tongue (a subharmonic "
            f"response): {', '.join(f'{x:.4g}' for x in sm['in_tongue'][:12])} {unit}"
        )
    for mode, lo, hi in sm["tongues"]:
        out.append(f"principal tongue of mode {mode} at this AC amplitude (single-mode "
                   f"estimate): {lo:.4g}–{hi:.4g} {unit}")  # fmt: skip
    if sm["unbounded"]:
        out.append(
            f"inside a tongue with no bounded subharmonic (it grows until the membrane would "
            f"snap; the harmonic orbit shown is unstable) at "
            f"{', '.join(f'{x:.4g}' for x in sm['unbounded'][:12])} {unit}"
        )
    if sm["failed"]:
        out.append(f"no steady state found at {len(sm['failed'])} points: "
                   f"{', '.join(f'{x:.4g}' for x in sm['failed'][:12])} {unit}")  # fmt: skip
    return out


def blocks(res, sm, figure: str = "acoustic.png", heading: int = 2) -> list:
    """The report's blocks for the result `res` and its `summary` `sm`."""
    unit = "Hz" if res.scales is not None else "(normalised Ω)"
    level = "dB SPL" if res.scales is not None else "μ (pressure amplitude)"
    d = res.settings.distance * (res.scales.length if res.scales is not None else 1.0)
    where = f"{d:.3g} m" if res.scales is not None else f"{d:.3g} A"
    text = (
        f"On-axis sound pressure at {where} ({res.settings.model.replace('_', ' ')} model; "
        f"the periodic steady state at each signal frequency by "
        f"{', '.join(sm['methods']) or 'nothing'}), harmonics k = 1…{res.settings.harmonics} "
        "of the excitation frequency. THD = √(Σ_{k≥2} p_k²)/p_1. Dotted: resonances; "
        "dash-dot: principal parametric tongues (single-mode estimate); red: points inside "
        "a tongue. No fluid loading on the membrane, no enclosure (docs/acoustic.md)."
    )
    rows = []
    hz = res.frequency_hz
    spl = res.spl()
    step = max(1, len(res.points) // 12)
    for i in range(0, len(res.points), step):
        p = res.points[i]
        f = hz[i] if hz is not None else p.omega
        lv = f"{spl[i, 0]:.1f}" if spl is not None and p.converged else "—"
        rows.append((f"{f:.4g}", lv, f"{100 * p.thd:.3g}" if p.converged else "—",
                     p.method or "failed", "yes" if p.in_tongue else ""))  # fmt: skip
    header = (f"frequency ({unit})", level, "THD (%)", "method", "tongue")
    return [
        Heading("Acoustic output", heading),
        Paragraph(text),
        Bullets(tuple(_lines(sm, unit, level))),
        Image(figure, "SPL, THD and harmonics"),
        Table(header, tuple(rows)),
    ]


def write_acoustic_report(res, folder, case_name: str, marks=()) -> dict:
    """Figure, dataset (``acoustic.nc``), ``summary.json`` and report.md/.html in `folder`."""
    folder = Path(folder)
    write_figure(res, folder, marks=marks)
    write_result(folder / "acoustic.nc", dataset(res))
    sm = summary(res) | {"case": case_name}
    write_result(folder / "summary.json", record=sm | {"result": res.to_dict()})
    head = [Heading(f"Acoustic output of case `{case_name}`", 1)]
    tail = [Paragraph("Data: `acoustic.nc` (units in attributes), `summary.json`.")]
    write_report(folder, head + blocks(res, sm) + tail, TITLE)
    return sm


#: Signal frequencies of the `analyze` acoustic section (log-spaced over the band).
ANALYZE_POINTS = 40


def acoustic_step(case, out) -> tuple[dict, list]:
    """`analyze`'s acoustic section when the case has an [operation] band and a listening
    distance: ({"acoustic": summary}, blocks), else ({}, [])."""
    if case.band is None or case.listening_distance is None:
        return {}, []
    from ..analyses.acoustic_response import acoustic_response

    f = np.geomspace(case.band[0], case.band[1], ANALYZE_POINTS)
    res = acoustic_response(case, f, case.listening_distance)
    write_figure(res, out)
    write_result(Path(out) / "acoustic.nc", dataset(res))
    sm = summary(res)
    return {"acoustic": sm}, blocks(res, sm)
