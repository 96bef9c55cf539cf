"""`reproduce --quick` writes every figure, dataset and a report matching the paper;
`analyze` writes a full report for a case."""

import json

import pytest
import xarray as xr
from click.testing import CliRunner

from demembrane.cli import main

FIGS = [f"fig{n:02d}" for n in range(2, 15)] + [
    "fig13_damped",
    "chart_paper",
    "chart_vhb4905",
    "spectrum",
    "acoustic_vhb4905",
]


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    r = CliRunner().invoke(main, ["reproduce", "--quick", "--out", str(out), "--quiet"])
    assert r.exit_code == 0, r.stderr
    return out, r.stdout


@pytest.mark.slow
def test_every_figure_and_dataset_exists(reproduced):
    out, _ = reproduced
    for f in FIGS:
        assert (out / f"{f}.png").stat().st_size > 10_000, f
        assert (out / f"{f}.pdf").stat().st_size > 5_000, f
        with xr.open_dataset(out / f"{f}.nc", engine="h5netcdf") as ds:
            assert len(ds.data_vars) >= 1, f
    assert (out / "report.html").read_text().count("<img") == len(FIGS)


@pytest.mark.slow
def test_report_matches_the_paper(reproduced):
    out, stdout = reproduced
    md = (out / "report.md").read_text()
    table = [
        line
        for line in md.splitlines()
        if line.startswith("| §") or line.startswith("| Fig.") or line.startswith("| critical")
    ]
    assert len(table) >= 20
    assert all("| yes |" in line for line in table), [t for t in table if "| yes |" not in t]
    import re

    done, total = map(int, re.search(r"(\d+) of (\d+) comparisons", stdout).groups())
    assert done == total >= 22
    for f in FIGS:
        assert f"![{f}]({f}.png)" in md


@pytest.mark.slow
def test_analyze_writes_a_report(tmp_path):
    r = CliRunner().invoke(
        main,
        [
            "analyze",
            "vhb4905",
            "--set",
            "band_low=20 Hz",
            "--set",
            "band_high=200 Hz",
            "--out",
            str(tmp_path),
            "--quick",
            "--quiet",
        ],
    )
    assert r.exit_code == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["frequencies_hz"][0] == pytest.approx(58.8, rel=0.01)
    assert s["critical_pressure_pa"] > 80 and 0 < s["pressure_margin"] < 1
    assert any("subharmonic" in w for w in s["warnings"])  # 2·f1 excitation = 58.8 Hz signal
    # 58.8 Hz signals excite Φ² at 117.6 Hz ≈ 2f1: inside mode 1's principal tongue
    (t1,) = [t for t in s["parametric_tongues"] if t.get("mode") == 1]
    lo, hi = t1["unstable_hz_at_operating_ac"]
    assert lo < 56.0 < hi  # the paper's Fig. 13d excitation
    assert t1["uncertain_at_operating_ac"] in (True, False)  # stated, whichever it is
    assert any("parametric" in w for w in s["warnings"])
    for f in ("equilibrium", "modes", "response", "parametric"):
        assert (tmp_path / f"{f}.png").stat().st_size > 10_000
        assert (tmp_path / f"{f}.nc").exists()
    assert "Natural frequencies" in (tmp_path / "report.md").read_text()
    assert "<table>" in (tmp_path / "report.html").read_text()


def test_distortion_warnings():
    from demembrane.case_analysis import distortion_warnings

    assert distortion_warnings(100.0, (40.0, 60.0), 1000.0)[0].startswith("superharmonic")
    assert distortion_warnings(100.0, (150.0, 250.0), 1000.0)[0].startswith("subharmonic")
    assert distortion_warnings(100.0, (60.0, 150.0), 1000.0) == []
    assert distortion_warnings(100.0, None, 0.0) == []


def test_beyond_the_paper_figure_in_full_mode():
    """The full (not --quick) run of the viscoelastic Fig. 13 completes: undamped resonances
    that run away are left out instead of stopping `reproduce`."""
    from demembrane.reproduce.experiments import fig13_damped

    res = fig13_damped(quick=False)
    assert len(res.numbers) >= 3
    for d in res.numbers.values():
        assert d["viscoelastic_mm"] > 0 and d["undamped_mm"] > 0
