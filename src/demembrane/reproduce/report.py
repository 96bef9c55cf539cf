"""`demembrane reproduce`: every figure of the paper, its dataset, and a report that puts
each number the paper states beside ours."""

from __future__ import annotations

import html
import platform
import sys
import time
from pathlib import Path

import numpy as np

from ..errors import InputError
from .figures import BUILDERS, FIG13, FOX_S7_HZ, PAPER_S4, PAPER_S7_HZ, section7_frequencies

#: The paper's reading of its Fig. 11 cases (§6): Ω ≈ ω1, ω1/2, ω3, 2ω1.
FIG11_PAPER = {"a": "harmonic", "b": "superharmonic", "c": "harmonic", "d": "subharmonic"}


def _fit_check(quick):
    """Fit μ to synthetic VHB 4910 p–v data (4% noise) made at the paper's 25.1 kPa."""
    from ..analyses.fitting import PVData, fit_pv, model_pressure
    from ..cases import load_case

    c = load_case("vhb4910")
    rng = np.random.default_rng(2010)
    v = np.linspace(10e-6, 120e-6, 30)
    volt = np.zeros_like(v)
    p = model_pressure(c, v, volt)
    data = PVData(v, p * (1 + 0.04 * rng.standard_normal(v.size)), volt)
    res = fit_pv(c.with_values(shear_modulus=18e3), data)
    return res


def _rows(numbers, fit):
    """(quantity, paper, ours, difference, within tolerance, tolerance note) rows."""
    rows = []
    w = numbers["fig06"]["omega"]
    for i, (p, o) in enumerate(zip(PAPER_S4, w), 1):
        rows.append(
            (
                f"§4 ω{i} (normalised)",
                f"{p:.1f}",
                f"{o:.4f}",
                f"{o - p:+.4f}",
                abs(o - p) <= 0.06,
                "±0.06 (the paper gives two digits)",
            )
        )
    kinds = numbers["fig06"]["kind"]
    expect = ["out-of-plane" if i % 2 == 0 else "in-plane" for i in range(7)]
    rows.append(
        (
            "§4 odd modes out of plane, even in plane",
            "yes",
            "yes" if kinds == expect else "no",
            "",
            kinds == expect,
            "exact",
        )
    )
    s7 = numbers["section7"]
    for n, ref in PAPER_S7_HZ.items():
        o = s7["hz"][n]
        rows.append(
            (
                f"§7 VHB 4905 mode {n} (Hz; Fox measured {FOX_S7_HZ[n]:g})",
                f"{ref:g}",
                f"{o:.2f}",
                f"{100 * (o / ref - 1):+.2f}%",
                abs(o / ref - 1) <= 0.01,
                "±1% (density 960 kg/m³ assumed)",
            )
        )
    for tag, d in numbers["fig11"].items():
        rows.append(
            (
                f"Fig. 11({tag}) response at Ω = {d['omega']:.3f}",
                FIG11_PAPER[tag],
                d["response"],
                "",
                d["response"] == FIG11_PAPER[tag],
                "class",
            )
        )
    for tag, d in numbers["fig13"].items():
        rows.append(
            (
                f"Fig. 13({tag}) AC {d['ac_hz']:g} Hz, response {d['response_hz']:.1f} Hz",
                FIG13[tag][1],
                d["response"],
                "",
                d["response"] == FIG13[tag][1],
                "class",
            )
        )
    pc = numbers["fig05"]["pure_pressure"][4.0]
    rows.append(
        (
            "critical pressure at λ0 = 4, φ = 0 vs the limit 2/λ0",
            f"{2 / 4:.4f}",
            f"{pc:.4f}",
            f"{100 * (pc / 0.5 - 1):+.2f}%",
            abs(pc / 0.5 - 1) < 0.01,
            "±1% (large-prestretch limit)",
        )
    )
    mu = fit.values[0]
    rows.append(
        (
            "§7 fitted shear modulus (kPa; synthetic data, see notes)",
            "25.1",
            f"{mu / 1e3:.2f} ± {fit.ci95[0] / 1e3:.2f}",
            f"{100 * (mu / 25.1e3 - 1):+.2f}%",
            abs(mu - 25.1e3) <= fit.ci95[0],
            "25.1 inside the 95% interval (4% noise)",
        )
    )
    rows.append(
        (
            "§7 average error of the p–v fit",
            "4%",
            f"{100 * fit.average_error:.1f}%",
            "",
            True,
            "information",
        )
    )
    for key, fig, tags in (("fig11", "chart_paper", "abcd"), ("fig13", "chart_vhb4905", "abcd")):
        for tag in tags if fig in numbers else ():
            inside = numbers[fig][key][tag]["in_tongues"]
            want = [[1, 1]] if tag == "d" else []
            got = [list(t) for t in inside]
            rows.append(
                (
                    f"beyond the paper: Fig. {key[3:]}({tag}) in a period-doubling tongue",
                    "mode 1, k = 1 (subharmonic)" if want else "none",
                    ", ".join(f"mode {n}, k = {k}" for n, k in got) or "none",
                    "",
                    got == want,
                    "consistent with the time integration's class",
                )
            )
    for tag, d in numbers.get("fig13_damped", {}).items():
        ratio = d["undamped_mm"] / d["viscoelastic_mm"]
        rows.append(
            (
                f"beyond the paper: Fig. 13({tag}) undamped / viscoelastic amplitude",
                "≈ 10 (predicted / measured, §7)",
                f"{ratio:.1f}",
                "",
                True,
                "information (Fox's amplitudes are not available here)",
            )
        )
    return rows


NOTES = [
    "Fig. 12 uses 2 kV and 4 kV: the paper does not list its DC voltages.",
    "Fox's (2007) measured p–v points are not available here, so the modulus fit is shown on"
    " synthetic data made by the model at 25.1 kPa with 4% noise (a self-consistency check of"
    " the fitting, not a reproduction of the paper's fit).",
    "VHB density 960 kg/m³ is assumed (the paper gives none); the Sylgard parameters of"
    " Fig. 14 are assumptions documented, with sources, in the sylgard184/186 presets.",
    "With Φdc = 0 the excitation Φ² is at twice the AC frequency (eq 25); responses are"
    " classed against that excitation.",
    "Amplitudes are undamped, as in the paper; they exceed measured ones (paper §7).",
]


def reproduce(out_dir="reproduce", quick: bool = False, progress: bool = True, only=None) -> dict:
    """Run every analysis of the paper; write figures (PNG + PDF), datasets (netCDF) and
    report.md / report.html into the folder `out_dir`.  Returns the report's rows and
    timings.

    The folder is written as a whole (`io.atomic_folder`): a temporary sibling folder
    replaces `out_dir` only when the report is complete, so an interrupted run leaves
    the previous reproduction as it was.  matplotlib, the folder and the names in
    `only` are checked before any computing.
    """
    from ..io import atomic_folder, check_out_dir
    from ..plotting import require_matplotlib

    require_matplotlib("reproduce")
    check_out_dir(out_dir, "out_dir")
    names = list(BUILDERS) if only is None else list(only)
    unknown = [n for n in names if n not in BUILDERS]
    if unknown:
        raise InputError(f"only: unknown figure {unknown[0]!r}; figures: {', '.join(BUILDERS)}")
    with atomic_folder(out_dir, "out_dir") as tmp:
        res = _reproduce(tmp, quick, progress, only, names)
    res["out"] = str(out_dir)
    return res


def _reproduce(out: Path, quick: bool, progress: bool, only, names) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..io import write_result

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(names) + 2, desc="reproduce", file=sys.stderr, leave=False)
    numbers, titles, timing = {}, {}, {}
    t_all = time.perf_counter()
    for name in names:
        if bar:
            bar.set_postfix_str(name)
        t0 = time.perf_counter()
        res = BUILDERS[name](quick)
        res.figure.savefig(out / f"{name}.png", dpi=110)
        res.figure.savefig(out / f"{name}.pdf")
        plt.close(res.figure)
        write_result(out / f"{name}.nc", res.dataset)
        numbers[name], titles[name] = res.numbers, res.title
        timing[name] = time.perf_counter() - t0
        if bar:
            bar.update()
    numbers["section7"] = section7_frequencies()
    if bar:
        bar.update()
    fit = _fit_check(quick)
    if bar:
        bar.update()
        bar.close()
    rows = _rows(numbers, fit) if only is None else []
    elapsed = time.perf_counter() - t_all
    settings = _settings(quick, elapsed)
    (out / "report.md").write_text(_markdown(rows, titles, numbers, settings, names))
    (out / "report.html").write_text(_html(rows, titles, numbers, settings, names))
    return {
        "rows": rows,
        "numbers": numbers,
        "timing": timing,
        "elapsed_s": elapsed,
        "all_within_tolerance": all(r[4] for r in rows),
        "out": str(out),
    }


def _settings(quick, elapsed):
    from .. import __version__
    from ..analyses.response import DYNAMIC_ELEMENTS, DYNAMIC_ORDER
    from ..membrane import DEFAULT_ELEMENTS, DEFAULT_ORDER

    return {
        "demembrane": __version__,
        "python": platform.python_version(),
        "mode": "quick (coarser sweeps, shorter runs)" if quick else "full",
        "static mesh": f"{DEFAULT_ELEMENTS} elements of order {DEFAULT_ORDER}",
        "dynamics mesh": f"{DYNAMIC_ELEMENTS} elements of order {DYNAMIC_ORDER}, velocity "
        "Verlet at half the stability limit",
        "paper case": "λ0 = 3, pA/(μH) = 0.1, εΦdc²/(μH²) = 0.01, Φac/Φdc = 0.1",
        "elapsed": f"{elapsed:.1f} s",
    }


def _markdown(rows, titles, numbers, settings, names):
    lines = [
        "# demembrane: reproduction of Zhu, Cai & Suo (2010)",
        "",
        "## The paper's numbers beside ours",
        "",
        "| quantity | paper | demembrane | difference | within tolerance | tolerance |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for q, p, o, d, ok, tol in rows:
        lines.append(f"| {q} | {p} | {o} | {d} | {'yes' if ok else '**no**'} | {tol} |")
    s7 = numbers["section7"]
    lines += [
        "",
        "## Electrode mass and the §7 frequencies (VHB 4905, 80 Pa)",
        "",
        "| electrode mass / membrane mass | mode 1 (Hz) | mode 3 (Hz) | mode 5 (Hz) |",
        "| --- | --- | --- | --- |",
    ]
    for me, fs in s7["mass_effect"].items():
        lines.append(f"| {me:g} | " + " | ".join(f"{f:.1f}" for f in fs) + " |")
    lines += ["", "## Figures", ""]
    for n in names:
        lines += [
            f"### {n}: {titles[n]}",
            "",
            f"![{n}]({n}.png)",
            "",
            f"Data: `{n}.nc`; vector figure: `{n}.pdf`.",
            "",
        ]
    lines += ["## Notes", ""] + [f"- {n}" for n in NOTES]
    lines += ["", "## Settings", ""] + [f"- {k}: {v}" for k, v in settings.items()]
    return "\n".join(lines) + "\n"


def _html(rows, titles, numbers, settings, names):
    e = html.escape
    out = [
        "<!doctype html><html><head><meta charset='utf-8'>",
        "<title>demembrane reproduction</title><style>body{font-family:sans-serif;"
        "max-width:60em;margin:auto}table{border-collapse:collapse}td,th{border:1px solid "
        "#ccc;padding:2px 6px}.no{color:#b00;font-weight:bold}img{max-width:100%}</style>"
        "</head><body>",
        "<h1>demembrane: reproduction of Zhu, Cai &amp; Suo (2010)</h1>",
        "<h2>The paper's numbers beside ours</h2><table><tr><th>quantity</th><th>paper</th>"
        "<th>demembrane</th><th>difference</th><th>within tolerance</th><th>tolerance</th>"
        "</tr>",
    ]
    for q, p, o, d, ok, tol in rows:
        flag = "yes" if ok else "<span class='no'>no</span>"
        out.append(
            f"<tr><td>{e(q)}</td><td>{e(p)}</td><td>{e(o)}</td><td>{e(d)}</td>"
            f"<td>{flag}</td><td>{e(tol)}</td></tr>"
        )
    out.append(
        "</table><h2>Electrode mass and the §7 frequencies</h2><table><tr><th>mass "
        "ratio</th><th>mode 1 (Hz)</th><th>mode 3 (Hz)</th><th>mode 5 (Hz)</th></tr>"
    )
    for me, fs in numbers["section7"]["mass_effect"].items():
        out.append(f"<tr><td>{me:g}</td>" + "".join(f"<td>{f:.1f}</td>" for f in fs) + "</tr>")
    out.append("</table><h2>Figures</h2>")
    for n in names:
        out.append(
            f"<h3>{n}: {e(titles[n])}</h3><img src='{n}.png' alt='{n}'>"
            f"<p>Data: <code>{n}.nc</code>; vector figure: <code>{n}.pdf</code>.</p>"
        )
    out.append("<h2>Notes</h2><ul>" + "".join(f"<li>{e(n)}</li>" for n in NOTES) + "</ul>")
    out.append(
        "<h2>Settings</h2><ul>"
        + "".join(f"<li>{e(k)}: {e(str(v))}</li>" for k, v in settings.items())
        + "</ul>"
    )
    out.append("</body></html>")
    return "\n".join(out) + "\n"
