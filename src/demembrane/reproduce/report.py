"""`demembrane reproduce`: every figure of the paper, its dataset, and a report that puts
each number the paper states beside ours."""

from __future__ import annotations

import platform
import time
from pathlib import Path

from ..errors import InputError
from ..reports import (
    Bullets,
    Heading,
    Image,
    Paragraph,
    Progress,
    Table,
    write_report,
)
from .comparisons import comparisons, fit_check
from .figures import BUILDERS, LONGEST_FIRST, POOLED, write_figure
from .frequencies import section7_frequencies
from .whole_spectrum import spectrum_blocks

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

TITLE = "demembrane: reproduction of Zhu, Cai & Suo (2010)"


def reproduce(out_dir="reproduce", quick: bool = False, progress: bool = True, only=None) -> dict:
    """Run every analysis of the paper; write figures (PNG + PDF), datasets (netCDF) and
    report.md / report.html into the folder `out_dir`.  Returns the report's rows
    (`Comparison`s) and timings.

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
        raise InputError(
            f"only: unknown figure {unknown[0]!r}; figures: {', '.join(BUILDERS)}",
            parameter="only",
        )
    with atomic_folder(out_dir, "out_dir") as tmp:
        res = _reproduce(tmp, quick, progress, only, names)
    res["out"] = str(out_dir)
    return res


def _figures(out: Path, names, quick: bool, bar: Progress):
    """Build and write every named figure (PNG + PDF + netCDF): their numbers, titles and
    times (s).  The builders that use the local pool themselves (`figures.POOLED`) run one
    after another; the others side by side on the local pool, longest first.  Every
    figure is the same as when built alone."""
    from ..parallel import map_points

    done = {}

    def finish(name, result):
        done[name] = result
        bar.step(name)

    alone = [n for n in names if n not in POOLED]
    alone.sort(key=lambda n: LONGEST_FIRST.index(n) if n in LONGEST_FIRST else len(names))
    tasks = [(n, out, quick) for n in alone]
    map_points(write_figure, tasks, progress=False, on_result=lambda k, r: finish(alone[k], r))
    for name in names:
        if name in POOLED:
            finish(name, write_figure((name, out, quick)))
    numbers = {n: done[n][0] for n in names}
    titles = {n: done[n][1] for n in names}
    return numbers, titles, {n: done[n][2] for n in names}


def _reproduce(out: Path, quick: bool, progress: bool, only, names) -> dict:
    bar = Progress(len(names) + 2, "reproduce", progress)
    t_all = time.perf_counter()
    numbers, titles, timing = _figures(out, names, quick, bar)
    numbers["section7"] = section7_frequencies()
    bar.step()
    fit = fit_check(quick)
    bar.step()
    bar.close()
    rows = comparisons(numbers, fit) if only is None else []
    elapsed = time.perf_counter() - t_all
    blocks = _report(rows, titles, numbers, _settings(quick, elapsed), names)
    write_report(out, blocks, TITLE)
    return {
        "rows": rows,
        "numbers": numbers,
        "timing": timing,
        "elapsed_s": elapsed,
        "all_within_tolerance": all(r.ok for r in rows),
        "out": str(out),
    }


def _settings(quick, elapsed):
    from .. import __version__
    from ..membrane import DEFAULT_ELEMENTS, DEFAULT_ORDER
    from ..membrane.spec import DYNAMIC_ELEMENTS, DYNAMIC_ORDER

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


def _report(rows, titles, numbers, settings, names) -> list:
    """The report's blocks: the comparisons, the electrode-mass table, the whole spectrum
    of the §4 case (when its figure was built), the figures, the notes and the settings."""
    header = ("quantity", "paper", "demembrane", "difference", "within tolerance", "tolerance")
    table = [(q, p, o, d, "yes" if ok else "**no**", tol) for q, p, o, d, ok, tol in rows]
    mass = [
        (f"{me:g}", *(f"{f:.1f}" for f in fs))
        for me, fs in numbers["section7"]["mass_effect"].items()
    ]
    blocks = [
        Heading(TITLE, 1),
        Heading("The paper's numbers beside ours"),
        Table(header, tuple(table)),
        Heading("Electrode mass and the §7 frequencies (VHB 4905, 80 Pa)"),
        Table(
            ("electrode mass / membrane mass", "mode 1 (Hz)", "mode 3 (Hz)", "mode 5 (Hz)"),
            tuple(mass),
        ),
        *(spectrum_blocks(numbers["spectrum"]) if "spectrum" in numbers else ()),
        Heading("Figures"),
    ]
    for n in names:
        blocks += [
            Heading(f"{n}: {titles[n]}", 3),
            Image(f"{n}.png", n),
            Paragraph(f"Data: `{n}.nc`; vector figure: `{n}.pdf`."),
        ]
    blocks += [Heading("Notes"), Bullets(tuple(NOTES)), Heading("Settings")]
    blocks.append(Bullets(tuple(f"{k}: {v}" for k, v in settings.items())))
    return blocks
