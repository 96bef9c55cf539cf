"""Beyond the paper: every mode of the §4 case (λ0 = 3, P = 0.1, φ = 0.1) up to its ω7, of
every harmonic n (n nodal diameters) and the torsional modes, not only the paper's n = 0
r–z modes; a table in the report, its dataset and a frequency ladder.

The list is provably complete: `case_analysis.spectrum.complete_spectrum` computes enough
harmonics and modes per family that `ModeSpectrum.complete_below` exceeds ω7, and the
report states both numbers.
"""

from __future__ import annotations

from .. import Membrane, natural_modes, solve_equilibrium
from ..analyses.mode_spectrum import SURFACE_SHARES
from ..case_analysis.spectrum import DRIVE_NOTE, complete_spectrum, drive_labels, subset
from ..membrane.harmonics import RZ
from ..reports import Heading, Paragraph, Table, new_figure
from .paper import PAPER_CASE
from .result import FigureResult

TITLE = "Beyond the paper: every mode up to ω7 of the §4 case"


def section4_spectrum():
    """The §4 case's spectrum as computed (complete below its `complete_below` > ω7), the
    modes with ω ≤ ω7 (ω7: the paper's seventh mode, n = 0, k = 7), and ω7."""
    eq = solve_equilibrium(Membrane(3.0), PAPER_CASE["pressure"], PAPER_CASE["voltage"])
    omega7 = float(natural_modes(eq, count=7).omega[6])
    full = complete_spectrum(eq, omega7)
    # cut at the spectrum's own n = 0, k = 7 (equal to natural_modes' ω7 to round-off),
    # so that the paper's seventh mode is the table's last row
    table = subset(full, full.omega <= full.omega[full.family == RZ][6])
    return full, table, omega7


def _rows(table) -> list[dict]:
    drive = drive_labels(table)
    return [
        {
            "n": int(table.harmonic[i]),
            "k": int(table.index[i]),
            "family": str(table.family[i]),
            "kind": str(table.kind[i]),
            "multiplicity": int(table.multiplicity[i]),
            "omega": float(table.omega[i]),
            **{s: float(table.surface_shares[i, j]) for j, s in enumerate(SURFACE_SHARES)},
            "driven_by": drive[i],
        }
        for i in range(len(table))
    ]


def spectrum(quick=False):
    """The frequency ladder of every mode up to ω7 of the §4 case, and its table (the
    same with `quick`: the spectrum takes a fraction of a second)."""
    full, table, omega7 = section4_spectrum()
    fig, ax = new_figure((8, 4.5))
    table.plot(ax=ax)
    ax.axhline(omega7, color="0.4", lw=0.8, ls=":", label=f"§4 ω7 = {omega7:.4g}")
    ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ds = table.to_xarray()
    ds["driven_by"] = ("mode", drive_labels(table))
    ds.attrs.update(
        omega7=omega7,
        computed_harmonics=list(full.harmonics),
        computed_count_per_family=full.count,
        computed_complete_below=full.complete_below,
        complete_below_omega7=str(full.complete_below > omega7),
        note=DRIVE_NOTE,
    )
    numbers = {
        "rows": _rows(table),
        "omega7": omega7,
        "complete_below": full.complete_below,
        "harmonics": list(full.harmonics),
        "count": full.count,
    }
    return FigureResult("spectrum", TITLE, fig, ds, numbers)


def spectrum_blocks(sp) -> list:
    """The report's section on the whole spectrum, from `spectrum`'s numbers `sp`."""
    ns = sp["harmonics"]
    distinct = len(sp["rows"])
    modes = sum(r["multiplicity"] for r in sp["rows"])
    text = (
        f"Every mode with ω ≤ ω7 = {sp['omega7']:.4f} (the paper's seventh mode, the last "
        f"row): {distinct} distinct frequencies, {modes} modes counting the degenerate "
        "pairs (cos nθ and sin nθ) of each n ≥ 1. Computed with harmonics "
        f"n = {ns[0]}…{ns[-1]} and {sp['count']} modes per family, the list is complete "
        f"below ω = {sp['complete_below']:.4f} "
        + (
            "> ω7, so no mode below ω7 is missing. "
            if sp["complete_below"] > sp["omega7"]
            else "≤ ω7: **it may miss modes below ω7**. "
        )
        + DRIVE_NOTE
        + " k counts the modes within each (n, kind): out-of-plane, in-plane, torsional;"
        " kind from the kinetic-energy shares along the deformed surface's normal,"
        " meridional and circumferential directions."
    )
    header = (
        "n",
        "k",
        "kind",
        "multiplicity",
        "ω",
        "normal",
        "meridional",
        "circumferential",
        "driven by",
    )
    rows = tuple(
        (
            str(r["n"]),
            str(r["k"]),
            r["kind"],
            str(r["multiplicity"]),
            f"{r['omega']:.4f}",
            *(f"{r[s]:.3f}" for s in SURFACE_SHARES),
            r["driven_by"],
        )
        for r in sp["rows"]
    )
    return [Heading(TITLE), Paragraph(text), Table(header, rows)]
