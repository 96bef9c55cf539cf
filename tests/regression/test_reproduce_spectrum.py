"""`reproduce`'s beyond-the-paper table: every mode up to ω7 of the paper's §4 case (λ0 = 3,
P = 0.1, φ = 0.1), of every harmonic n and the torsional modes; complete, equal to
`mode_spectrum`, in the report (Markdown and HTML) and its dataset, and in the README."""

import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import demembrane as dm
from demembrane.reports.document import to_markdown
from demembrane.reproduce.comparisons import _spectrum
from demembrane.reproduce.whole_spectrum import TITLE, section4_spectrum, spectrum_blocks

README = Path(__file__).resolve().parents[2] / "README.md"
#: Two eigensolver runs on the same matrices (different Krylov spaces): round-off apart.
SAME_MATRICES = 1e-10


@pytest.fixture(scope="module")
def built():
    return section4_spectrum()


@pytest.fixture(scope="module")
def wide():
    """An independent, much wider computation of the same spectrum."""
    eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    return dm.mode_spectrum(eq, harmonics="0:20", count=25)


def _keys(spec, keep):
    return [
        (int(n), str(f), int(k), str(kind), int(m))
        for n, f, k, kind, m in zip(
            spec.harmonic[keep],
            spec.family[keep],
            spec.index[keep],
            spec.kind[keep],
            spec.multiplicity[keep],
        )
    ]


def test_table_is_every_mode_up_to_omega7(built, wide):
    full, table, omega7 = built
    assert full.complete_below > omega7  # the completeness the report states
    assert omega7 == pytest.approx(11.2322, abs=1e-4)
    keep = wide.omega <= table.omega[-1] * (1 + SAME_MATRICES)
    assert _keys(table, slice(None)) == _keys(wide, keep)
    np.testing.assert_allclose(table.omega, wide.omega[keep], rtol=SAME_MATRICES)
    np.testing.assert_allclose(table.surface_shares, wide.surface_shares[keep], atol=1e-8)
    # the last row is the paper's seventh mode, the fourth out-of-plane n = 0 one (the
    # paper's odd modes are out of plane); the n = 0 r–z rows are the §4 list
    last = (table.harmonic[-1], table.family[-1], table.kind[-1], table.index[-1])
    assert last == (0, "rz", "out-of-plane", 4)
    rz = table.omega[(table.harmonic == 0) & (table.family == "rz")]
    eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    np.testing.assert_allclose(rz, dm.natural_modes(eq, count=7).omega, rtol=SAME_MATRICES)
    # n ≥ 1 and torsional modes are there: more than the paper's seven
    assert len(table) > 40 and set(table.kind) >= {"out-of-plane", "radial", "torsional"}


def _numbers(built):
    from demembrane.reproduce.whole_spectrum import _rows

    full, table, omega7 = built
    return {
        "rows": _rows(table),
        "omega7": omega7,
        "complete_below": full.complete_below,
        "harmonics": list(full.harmonics),
        "count": full.count,
    }


def test_report_section_states_completeness_and_drive(built):
    sp = _numbers(built)
    md = to_markdown(spectrum_blocks(sp))
    assert TITLE in md
    assert f"complete below ω = {sp['complete_below']:.4f} > ω7" in md
    assert "drive only the n = 0" in md and "parametric (AC) excitation" in md
    rows = [line for line in md.splitlines() if re.match(r"\| \d+ \| \d+ \|", line)]
    assert len(rows) == len(sp["rows"])
    for line, r in zip(rows, sp["rows"]):
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[:5] == [
            str(r["n"]),
            str(r["k"]),
            r["kind"],
            str(r["multiplicity"]),
            f"{r['omega']:.4f}",
        ]
        assert cells[8] == (
            "loads (axisymmetric)" if r["family"] == "rz" else "imperfections or parametric only"
        )
    # a list that is not complete below ω7 says so (can fail: the sentence follows the number)
    short = {**sp, "complete_below": sp["omega7"] - 0.1}
    assert "may miss modes below ω7" in to_markdown(spectrum_blocks(short))


def test_comparison_rows(built):
    sp = _numbers(built)
    eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    numbers = {"spectrum": sp, "fig06": {"omega": dm.natural_modes(eq, count=7).omega.tolist()}}
    rows = list(_spectrum(numbers))
    assert len(rows) == 2 and all(r.ok for r in rows)
    bad = {**sp, "complete_below": sp["omega7"] * 0.99}
    assert not next(_spectrum({"spectrum": bad})).ok


def test_reproduce_writes_table_and_dataset(tmp_path, built):
    from demembrane.reproduce import reproduce

    full, table, omega7 = built
    out = tmp_path / "rep"
    reproduce(out, quick=True, progress=False, only=["spectrum"])
    md, html = (out / "report.md").read_text(), (out / "report.html").read_text()
    for text in (md, html):
        assert TITLE in text and "parametric (AC) excitation" in text
    assert html.count("<tr>") >= len(table) + 1
    assert "![spectrum](spectrum.png)" in md
    with xr.open_dataset(out / "spectrum.nc", engine="h5netcdf") as ds:
        np.testing.assert_array_equal(ds["harmonic"].values, table.harmonic)
        np.testing.assert_array_equal(ds["omega"].values, table.omega)
        assert ds.attrs["computed_complete_below"] > ds.attrs["omega7"] == omega7
        assert set(ds["driven_by"].values) == {
            "loads (axisymmetric)",
            "imperfections or parametric only",
        }


def _readme_rows():
    """The README's table of the §4 case's modes (section "Whole spectrum")."""
    text = README.read_text()
    part = text[text.index("## Whole spectrum") :]
    part = part[: part.index("\n## ", 1)]
    rows = []
    for line in part.splitlines():
        m = re.match(
            r"\|\s*(\d+)\s*\|\s*(\d+)\s*\|\s*([a-z-]+)\s*\|\s*(\d)\s*\|\s*([\d.]+)\s*\|", line
        )
        if m:
            rows.append((int(m[1]), int(m[2]), m[3], int(m[4]), float(m[5])))
    return rows, part


def test_readme_lists_the_modes_the_code_computes(built):
    full, table, omega7 = built
    rows, part = _readme_rows()
    assert rows, "the README's Whole spectrum section has no table"
    assert [r[:4] for r in rows] == [
        (int(n), int(k), str(kind), int(m))
        for n, k, kind, m in zip(table.harmonic, table.index, table.kind, table.multiplicity)
    ]
    # four decimals in the README
    np.testing.assert_allclose([r[4] for r in rows], table.omega, atol=5e-5 + 1e-12)
    assert f"ω7 = {omega7:.4f}" in part
    assert f"{len(table)} distinct frequencies ({int(table.multiplicity.sum())} modes" in part
    assert f"every mode below ω = {full.complete_below:.4f} > ω7" in part
