"""`analyze`'s whole spectrum: every mode of every harmonic up to its limit (complete), marked
as driven by the case's axisymmetric loads or only by imperfections / parametric
excitation, its band check, and the same numbers in summary.json, spectrum.nc and the
report's Markdown and HTML."""

import json

import numpy as np
import pytest
import xarray as xr

import demembrane as dm
from demembrane.case_analysis.report import modes_table
from demembrane.case_analysis.spectrum import (
    DIRECT,
    INDIRECT,
    band_marks,
    complete_spectrum,
    driven_directly,
    spectrum_step,
    subset,
)
from demembrane.present import si
from demembrane.reports.document import to_html, to_markdown

#: Two eigensolver runs on the same matrices (different Krylov spaces): round-off apart.
SAME_MATRICES = 1e-10


def test_band_marks_follow_the_excitation_frequency():
    band = (100.0, 200.0)
    # with DC: resonance at a signal f, parametric (excitation 2f) at a signal 2f
    assert band_marks([60.0, 150.0, 250.0], band, dc=True) == ["parametric", "resonance", ""]
    # without DC the excitation Φ² is at twice the signal: resonance at f/2, parametric at f
    assert band_marks([150.0, 300.0, 500.0], band, dc=False) == [
        "parametric",
        "resonance",
        "",
    ]
    assert band_marks([90.0], (80.0, 200.0), dc=True) == ["resonance, parametric"]
    assert band_marks([150.0], None, dc=True) == [""]


@pytest.fixture(scope="module")
def eq():
    return dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)


def test_complete_spectrum_grows_until_complete(eq):
    limit = 16.0  # beyond what the first try (n ≤ 8, 10 per family) holds
    first = dm.mode_spectrum(eq, harmonics="0:8", count=10)
    assert first.complete_below < limit
    spec = complete_spectrum(eq, limit)
    assert spec.complete_below > limit
    wide = dm.mode_spectrum(eq, harmonics="0:40", count=40)
    a, b = spec.omega <= limit, wide.omega <= limit
    assert a.sum() == b.sum() > 90
    np.testing.assert_allclose(spec.omega[a], wide.omega[b], rtol=SAME_MATRICES)
    np.testing.assert_array_equal(spec.harmonic[a], wide.harmonic[b])


def test_subset_keeps_its_promise(eq):
    spec = dm.mode_spectrum(eq, harmonics="0:3", count=5)
    part = subset(spec, spec.omega <= 4.0)
    assert len(part) == (spec.omega <= 4.0).sum() and part.omega.max() <= 4.0
    # every mode below complete_below is still listed: the first one left out bounds it
    assert part.complete_below == spec.omega[spec.omega > 4.0].min()
    assert np.array_equal(driven_directly(part), (part.harmonic == 0) & (part.family == "rz"))


@pytest.fixture(scope="module")
def stepped(tmp_path_factory):
    case = dm.load_case("vhb4905").with_values(band=(20.0, 200.0))
    setup = case.to_setup()
    eq = dm.solve_equilibrium(setup.membrane.build(), setup.loads.pressure, setup.loads.voltage)
    md = dm.natural_modes(eq, count=6)
    out = tmp_path_factory.mktemp("analysis")
    summary, warnings = spectrum_step(case, eq, float(md.omega[-1]), out)
    return case, eq, md, out, summary, warnings


def test_spectrum_step_lists_every_mode_it_must(stepped):
    case, eq, md, out, sm, warnings = stepped
    m = sm["modes"]
    n = len(m["harmonic"])
    assert all(len(v) == n for v in m.values())
    # Φdc = 0: a 200 Hz signal excites at 400 Hz, so the list reaches 400 Hz (under the cap)
    assert sm["modes_listed_up_to_hz"] == pytest.approx(400.0, rel=1e-9)
    assert sm["modes_complete_below_hz"] > sm["modes_listed_up_to_hz"]
    assert max(m["frequency_hz"]) <= 400.0
    wide = dm.mode_spectrum(eq, harmonics="0:30", count=30)
    f_wide = si(wide.omega, "sqrt(mu/rho)/A", case.scales, "Hz")
    keep = f_wide <= 400.0
    np.testing.assert_allclose(m["frequency_hz"], f_wide[keep], rtol=SAME_MATRICES)
    assert m["harmonic"] == wide.harmonic[keep].tolist()
    # the r–z rows are the modes analyze computes (and draws) by natural_modes
    rz = [f for f, fam, n_ in zip(m["frequency_hz"], m["family"], m["harmonic"]) if fam == "rz"]
    f_rz = si(md.omega, "sqrt(mu/rho)/A", case.scales, "Hz")
    np.testing.assert_allclose(rz[: len(f_rz)], f_rz, rtol=SAME_MATRICES)
    for n_, fam, drive in zip(m["harmonic"], m["family"], m["driven_by"]):
        assert drive == (DIRECT if (n_ == 0 and fam == "rz") else INDIRECT)
    assert set(m["kind"]) >= {"out-of-plane", "torsional", "mixed"}
    json.dumps(sm)  # the summary is written as JSON


def test_band_check_warns_of_modes_the_loads_do_not_drive(stepped, tmp_path):
    case, eq, md, out, sm, warnings = stepped
    m = sm["modes"]
    hit = [d == INDIRECT and bool(mark) for d, mark in zip(m["driven_by"], m["in_band"])]
    assert sum(hit) > 10
    (w,) = [w for w in warnings if "nodal diameters or torsional" in w]
    assert w.startswith(f"{sum(hit)} modes")
    assert not any("not listed" in w for w in warnings)  # 400 Hz is under the cap
    # a band reaching past twice the highest r–z mode: the outputs say where the check stops
    far = case.with_values(band=(20.0, 2000.0))
    sm2, w2 = spectrum_step(far, eq, float(md.omega[-1]), tmp_path)
    top = 2 * si(md.omega[-1], "sqrt(mu/rho)/A", case.scales, "Hz")
    assert sm2["modes_listed_up_to_hz"] == pytest.approx(top, rel=1e-9)
    assert any("not listed" in w and "4000 Hz" in w for w in w2)
    # no band: no band check
    _, w3 = spectrum_step(dm.load_case("vhb4905"), eq, float(md.omega[-1]), tmp_path)
    assert w3 == []


def test_outputs_agree(stepped):
    case, eq, md, out, sm, warnings = stepped
    m = sm["modes"]
    with xr.open_dataset(out / "spectrum.nc", engine="h5netcdf") as ds:
        np.testing.assert_array_equal(ds["frequency_hz"].values, m["frequency_hz"])
        assert ds["driven_by"].values.tolist() == m["driven_by"]
        assert ds["in_band"].values.tolist() == m["in_band"]
        assert ds["harmonic"].values.tolist() == m["harmonic"]
        assert ds.attrs["complete_below_hz"] == sm["modes_complete_below_hz"]
    table = modes_table(sm)
    md_text, html = to_markdown([table]), to_html([table], "t")
    assert len(table.rows) == len(m["harmonic"])
    for row, n_, k, f, drive in zip(
        table.rows, m["harmonic"], m["index"], m["frequency_hz"], m["driven_by"]
    ):
        assert row[:2] == (str(n_), str(k)) and row[4] == f"{f:.2f}" and row[5] == drive
        assert "| " + " | ".join(row) + " |" in md_text
    assert html.count("<tr>") == len(m["harmonic"]) + 1
