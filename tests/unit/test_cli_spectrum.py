"""`demembrane modes`: the whole spectrum on the command line (issue 15)."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

import demembrane as dm
from demembrane.cli import main
from demembrane.materials.point import vectorised_kernels

PAPER = ["--prestretch", "3", "--pressure", "0.1", "--voltage", "0.1"]
#: A small mesh, for the runs that only check what is written (not the numbers).
SMALL = ["--elements", "4", "--order", "4"]


def run(*args):
    r = CliRunner().invoke(main, list(args))
    return r.exit_code, r.stdout, r.stderr


@pytest.fixture(scope="module")
def paper_eq():
    return dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)


def test_json_arrays_one_length_and_as_mode_spectrum(paper_eq):
    code, out, err = run("modes", *PAPER, "--harmonics", "0:4", "--count", "4", "--json")
    assert code == 0, err
    top = json.loads(out)
    d = top["modes"]  # the table of modes: columns of arrays (schema demembrane/1)
    keys = ("harmonic", "index", "family", "kind", "multiplicity", "omega")
    assert len({len(d[k]) for k in keys}) == 1
    with vectorised_kernels():  # what the command runs (no compilation)
        eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
        sp = dm.mode_spectrum(eq, harmonics="0:4", count=4)
    assert len(d["omega"]) == len(sp) == 5 * 4 + 4  # 4 per family, two families at n = 0
    # the same equilibrium and eigensolve: equal to rounding in the JSON's 17 digits
    assert np.allclose(d["omega"], sp.omega, rtol=1e-14, atol=0)
    # the compiled loops and Lanczos: the same to round-off
    compiled = dm.mode_spectrum(paper_eq, harmonics="0:4", count=4)
    assert np.allclose(d["omega"], compiled.omega, rtol=1e-11, atol=0)
    assert d["harmonic"] == sp.harmonic.tolist() and d["index"] == sp.index.tolist()
    assert d["kind"] == sp.kind.tolist() and d["multiplicity"] == sp.multiplicity.tolist()
    assert d["omega"] == sorted(d["omega"])
    assert top["complete_below"] == pytest.approx(sp.complete_below, rel=1e-14)
    # normalised: CF units "1" and the scale named beside it
    assert top["units"]["omega"] == "1" and top["normalised_by"]["omega"] == "sqrt(mu/rho)/A"
    assert top["harmonics"] == [0, 1, 2, 3, 4]
    assert set(d["multiplicity"]) == {1, 2} and "torsional" in d["kind"]
    assert len(d["share_normal"]) == len(d["omega"])


def test_harmonics_0_is_todays_axisymmetric_list(paper_eq):
    code, out, err = run("modes", *PAPER, "--harmonics", "0", "--json")
    assert code == 0, err
    top = json.loads(out)
    d = top["modes"]
    today = dm.natural_modes(paper_eq, count=7)
    # the r–z problem of mode_spectrum is the paper's (eq 23): the same ω to 1e-12
    assert np.allclose(d["omega"], today.omega, rtol=1e-12, atol=0)
    assert d["family"] == ["rz"] * 7 and d["harmonic"] == [0] * 7 and top["torsion_left_out"]
    # the torsional modes left out, the list is complete only below the lowest n = 1
    # mode (2.346 < the lowest torsional 3.82 on this case)
    with vectorised_kernels():  # what the command runs; the compiled Lanczos to 1e-13
        n1 = dm.mode_spectrum(paper_eq, harmonics=1, count=1).omega[0]
    assert top["complete_below"] == pytest.approx(n1, rel=1e-14)
    n1 = dm.mode_spectrum(paper_eq, harmonics=1, count=1).omega[0]
    assert top["complete_below"] == pytest.approx(n1, rel=1e-12)
    code, table, _ = run("modes", *PAPER, "--harmonics", "0")
    rows = [line.split() for line in table.splitlines() if line.split()[:1] == ["0"]]
    assert [float(r[4]) for r in rows] == pytest.approx(today.omega, abs=1e-7)
    assert "paper's axisymmetric" in table and "complete only below omega = 2.34592" in table


def test_table_states_complete_below_and_sorts(paper_eq):
    code, out, err = run("modes", *PAPER, "--harmonics", "0:3", "--count", "3")
    assert code == 0, err
    sp = dm.mode_spectrum(paper_eq, harmonics="0:3", count=3)
    assert f"complete below omega = {sp.complete_below:.6g}" in out
    lines = out.splitlines()
    cut = next(i for i, line in enumerate(lines) if line.strip().startswith("---"))
    rows = [line.split() for line in lines if line[:3].strip().isdigit()]
    omegas = [float(r[4]) for r in rows]
    assert omegas == sorted(omegas) and len(rows) == len(sp)
    below = sum(1 for w in sp.omega if w < sp.complete_below)
    assert lines[cut - 1].split()[4] == f"{sp.omega[below - 1]:.7f}"


def test_case_gives_hz_everywhere(tmp_path):
    args = ["modes", "--case", "vhb4905", "--harmonics", "0:1", "--count", "2", *SMALL]
    code, out, err = run(*args, "--json")
    assert code == 0, err
    d = json.loads(out)
    m = d["modes"]
    assert len(m["frequency_hz"]) == len(m["omega"]) == 6
    assert d["units"]["omega"] == "rad/s" and d["units"]["frequency_hz"] == "Hz"
    # rad/s and Hz of the same numbers: ω = 2π f
    assert np.allclose(m["omega"], 2 * np.pi * np.array(m["frequency_hz"]), rtol=1e-12)
    assert d["complete_below"] == pytest.approx(2 * np.pi * d["complete_below_hz"], rel=1e-12)
    assert d["units"]["complete_below_hz"] == "Hz"
    code, table, _ = run(*args)
    assert "f (Hz)" in table and f"({d['complete_below_hz']:.6g} Hz)" in table


def test_out_files_state_complete_below(tmp_path):
    xr = pytest.importorskip("xarray")
    meshio = pytest.importorskip("meshio")
    args = ["modes", *PAPER, "--harmonics", "0:2", "--count", "2", *SMALL]
    for ext in ("nc", "csv", "json", "vtu"):
        code, _, err = run(*args, "--out", str(tmp_path / f"s.{ext}"))
        assert code == 0, err
    record = json.loads((tmp_path / "s.json").read_text())
    cb = record["complete_below"]
    n = len(record["modes"]["omega"])
    with xr.open_dataset(tmp_path / "s.nc") as ds:
        assert float(ds["complete_below"]) == cb and ds.sizes["mode"] == n
    import csv

    with open(tmp_path / "s.csv", newline="") as f:
        rows = list(csv.reader(f))  # list-valued cells are quoted JSON
    header = rows[0]
    assert len(rows) == 1 + n and "harmonic" in header
    col = header.index("complete_below [normalised: sqrt(mu/rho)/A]")
    assert {float(r[col]) for r in rows[1:]} == {cb}
    m = meshio.read(tmp_path / "s.vtu")
    assert m.field_data["complete_below"][0] == cb
    assert len([k for k in m.point_data if k.startswith("mode_")]) == n


@pytest.mark.slow
def test_animate_gif(tmp_path):
    from PIL import Image

    gif = tmp_path / "m.gif"
    code, out, err = run(
        "modes", *PAPER, *SMALL, "--harmonics", "0:2", "--count", "2", "--animate", str(gif),
        "--mode", "2,1", "--json",
    )  # fmt: skip
    assert code == 0, err
    with Image.open(gif) as im:
        assert im.n_frames > 1
    assert json.loads(out)["modes"]["harmonic"]  # the JSON is still printed


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--harmonics", "-1"], "--harmonics"),
        (["--harmonics", "1.5"], "--harmonics"),
        (["--harmonics", "0:201"], "--harmonics"),
        (["--harmonics", "201"], "--harmonics"),
        (["--harmonics", "4:2"], "--harmonics"),
        # refused before any work: the load beyond the critical state is never reached
        (["--pressure", "9", "--animate", "m.avi", "--mode", "1,1"], ".gif or .mp4"),
        (["--pressure", "9", "--animate", "m.gif", "--mode", "9,1"], "not in --harmonics"),
        (["--pressure", "9", "--animate", "m.gif", "--mode", "1,11"], "--count"),
        (["--pressure", "9", "--animate", "m.gif", "--mode", "1"], "--mode"),
        (["--pressure", "9", "--animate", "m.gif", "--mode", "1,1,torsion"], "--mode"),
        (["--pressure", "9", "--animate", "m.gif"], "--mode"),
        (["--pressure", "9", "--mode", "1,1"], "--animate"),
        (["--pressure", "9", "--out", "s.vtk"], ".vtu"),
        (["--pressure", "9", "--harmonics", "0", "--animate", "m.gif", "--mode", "0,1,torsion"],
         "--harmonics 0 alone"),
    ],
)  # fmt: skip
def test_bad_input_one_line_exit_2(args, needle, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run("modes", *args)
    assert code == 2, (out, err)
    assert len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # nothing written
