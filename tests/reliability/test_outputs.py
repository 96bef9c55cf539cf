"""Issue 13, class 5: no silent loss in outputs.  `tune --out` keeps every frequency, the
stability, the flags and the error of every point; `path --out` keeps the limit points;
record outputs keep nested tables; folder outputs (`analyze`, `reproduce`) are replaced
as a whole, so an interrupted run leaves the previous folder as it was."""

import functools
import json

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from click.testing import CliRunner

from demembrane.cli import main
from demembrane.io import atomic_folder

MESH = ["--elements", "4", "--order", "4"]  # small: these tests are about what is written


def run(*args):
    r = CliRunner().invoke(main, [str(a) for a in args])
    assert r.exit_code == 0, r.stderr
    return r.stdout


def read(path):
    path = str(path)
    if path.endswith(".json"):
        return json.loads(open(path).read())
    if path.endswith(".csv"):
        return pd.read_csv(path, keep_default_na=False)
    return xr.open_dataset(path, engine="h5netcdf").load()


# -- tune ------------------------------------------------------------------------------------


#: The tune points: P = 5 lies beyond the critical pressure (0.67 at λ0 = 3): a per-point
#: error; λ0 = 1, φ = 0.3 loses tension near the rim: a flag.
TUNE = ["tune", "--prestretch", "1,3", "--pressure", "0.05,5", "--voltage", "0.3", *MESH]


@pytest.fixture(scope="module")
def tune_json():
    """The `--json` output of TUNE by frequency count: one run per count, shared by the
    three output formats."""
    return functools.cache(lambda count: run(*TUNE, "--count", count, "--json"))


@pytest.mark.parametrize("ext", [".nc", ".csv", ".json"])
@pytest.mark.parametrize("count", [1, 3])
def test_tune_out_keeps_every_frequency_flag_and_error(tmp_path, tune_json, ext, count):
    out = tmp_path / f"tune{ext}"
    run(*TUNE, "--count", count, "--out", out)
    ref = json.loads(tune_json(count))["points"]
    d = read(out)
    if ext == ".json":
        assert d["points"] == ref
        return
    n = len(ref["prestretch"])

    def col(k):  # a CSV header carries its unit: "omega_1 [normalised: sqrt(mu/rho)/A]"
        if ext == ".nc":
            return d[k].values.tolist()
        return d[next(c for c in d.columns if c == k or c.startswith(f"{k} ["))].tolist()

    for i in range(count):
        got = np.array([np.nan if v == "" else v for v in col(f"omega_{i + 1}")], float)
        want = np.array([np.nan if w is None else w for w in ref[f"omega_{i + 1}"]])
        # written and read back as decimal text or binary doubles: exact to print precision
        np.testing.assert_allclose(got, want, rtol=1e-12)
    assert [s in (True, "True") for s in col("stable")] == ref["stable"]
    assert col("point_flags") == ["; ".join(f) for f in ref["point_flags"]]
    assert col("error") == ref["error"]
    assert len(col("error")) == n
    assert any("loss of tension" in f for f in col("point_flags"))
    assert any("critical" in e for e in col("error"))


# -- path ------------------------------------------------------------------------------------

#: Gent's snap-through: the maximum and the minimum of the pressure come at steps 28 and 31
#: of the default step size, so 40 steps hold both (the default 200 only go further).
GENT = ["path", "--material", "gent:jm=97.2", "--prestretch", "1.2", "--steps", "40", *MESH]


@pytest.fixture(scope="module")
def gent_path():
    return json.loads(run(*GENT, "--json"))


@pytest.mark.parametrize("ext", [".nc", ".csv", ".json"])
def test_path_out_keeps_the_limit_points(tmp_path, gent_path, ext):
    out = tmp_path / f"path{ext}"
    run(*GENT, "--out", out)
    limits = gent_path["limit_points"]
    n = len(gent_path["points"]["pressure"])
    assert limits["kind"] == ["maximum", "minimum"]  # Gent snap-through
    d = read(out)
    if ext == ".json":
        assert d["limit_points"] == limits and d["points"] == gent_path["points"]
        return
    if ext == ".nc":
        assert d["kind"].values.tolist() == limits["kind"]
        got = d["limit_points_pressure"].values
        assert d.sizes["point"] == n and d.sizes["limit_point"] == 2
        assert d["omega_1"].shape == (n,)
    else:
        marked = pd.read_csv(out.with_name("path.limit_points.csv"), keep_default_na=False)
        assert marked["kind"].tolist() == limits["kind"]
        got = marked["pressure [normalised: mu*H/A]"].to_numpy(float)
        assert len(d) == n  # one row per path point; the limit points in their own file
        # each limit point lies between two neighbouring path points in volume
        vol = d["volume [normalised: A^3]"].to_numpy(float)
        for v in marked["volume [normalised: A^3]"].to_numpy(float):
            assert any(min(a, b) <= v <= max(a, b) for a, b in zip(vol[:-1], vol[1:]))
    # decimal text or binary doubles read back: exact to print precision
    np.testing.assert_allclose(got, limits["pressure"], rtol=1e-12)


@pytest.mark.parametrize("count", [1, 2, 3])
def test_path_out_keeps_every_frequency(tmp_path, count):
    out = tmp_path / "p.csv"
    args = ["path", "--prestretch", "2", "--steps", "8", "--count", count, *MESH]
    run(*args, "--out", out)
    ref = json.loads(run(*args, "--json"))
    d = read(out)
    for i in range(count):
        # decimal text read back: exact to print precision
        np.testing.assert_allclose(
            d[f"omega_{i + 1} [normalised: sqrt(mu/rho)/A]"].to_numpy(float),
            ref["points"][f"omega_{i + 1}"],
            rtol=1e-12,
        )
    assert f"omega_{count + 1} [normalised: sqrt(mu/rho)/A]" not in d.columns


# -- record outputs that used to lose nested tables --------------------------------------------


@pytest.mark.parametrize(
    "args,keys",
    [
        (["snap-through", *MESH], ["kind", "pressure", "volume", "volume_after"]),
        (["critical", "--prestretch", "2", *MESH], ["pressure", "volume", "flags"]),
        (["critical", "--prestretch", "3", "--pressure", "0.1", *MESH], ["voltage_dc", "control"]),
    ],
)
@pytest.mark.parametrize("ext", [".csv", ".nc"])
def test_record_outputs_keep_nested_tables(tmp_path, args, keys, ext):
    out = tmp_path / f"r{ext}"
    run(*args, "--out", out)
    d = read(out)
    names = list(d.columns) if ext == ".csv" else list(d.attrs) + list(d.variables)
    names = [n.split(" [")[0] for n in names]  # a CSV header carries its unit
    for k in keys:
        assert k in names, (k, names)


@pytest.mark.parametrize("ext", [".csv", ".nc"])
def test_critical_curve_out_keeps_every_curve(tmp_path, ext):
    out = tmp_path / f"cc{ext}"
    run("critical-curve", "--prestretch", "2,3", "--points", "4", *MESH, "--out", out)
    d = read(out)
    lam = d["prestretch"].to_numpy() if ext == ".csv" else d["prestretch"].values
    assert sorted(set(lam.tolist())) == [2.0, 3.0] and len(lam) == 8


# -- uncertainty: the Result's tables in every format (issue 18) ------------------------------

#: The preset's spreads (μ ± 4%, ρ uniform ± 5%), 2 × 16 samples: about what is written
UQ = ["uncertainty", "vhb4905", "--samples", "32", "--modes", "1", "--workers", "1", "--json"]


@pytest.mark.parametrize("ext", [".json", ".csv", ".nc"])
def test_uncertainty_out_keeps_the_statistics_indices_and_samples(tmp_path, ext):
    out = tmp_path / f"u{ext}"
    ref = json.loads(run(*UQ, "--out", out))
    stats, sob = ref["statistics"], ref["sobol_indices"]
    d = read(out)
    if ext == ".json":
        assert d == ref
        return
    if ext == ".nc":
        assert d.attrs["schema"] == "demembrane/1" and d.attrs["command"] == "uncertainty"
        got = {k: d[k].values for k in ("q05", "q50", "q95", "mean", "sd", "sobol_total")}
        assert d["statistics_quantity"].values.tolist() == stats["quantity"]
        # every sample too, NaN where one failed, each quantity in its SI unit
        assert d.sizes["sample"] == ref["solves"] and d["sample_f1"].attrs["units"] == "Hz"
        assert np.isfinite(d["sample_f1"].values).sum() == ref["solves"] - ref["failed"]
    else:
        assert d["quantity"].tolist() == stats["quantity"]
        assert d["quantity_unit"].tolist() == stats["quantity_unit"]
        got = {
            k: d[f"{k} [per row: quantity_unit]"].to_numpy(float)
            for k in ("q05", "q50", "q95", "mean", "sd")
        }
        beside = pd.read_csv(out.with_name("u.sobol_indices.csv"))
        assert beside["parameter"].tolist() == sob["parameter"]
        got["sobol_total"] = beside["sobol_total"].to_numpy(float)
    for k, v in got.items():
        want = sob[k] if k.startswith("sobol") else stats[k]
        # decimal text or binary doubles read back: exact to print precision
        np.testing.assert_allclose(v, want, rtol=1e-12, err_msg=k)


# -- folder outputs: replaced as a whole -------------------------------------------------------


def _write(folder, files):
    for name, text in files.items():
        (folder / name).write_text(text)


@pytest.mark.parametrize("existing", [False, True])
def test_atomic_folder_replaces_the_folder_when_complete(tmp_path, existing):
    target = tmp_path / "out"
    if existing:
        target.mkdir()
        _write(target, {"report.md": "old", "equilibrium.nc": "old", "mine.txt": "user's"})
    with atomic_folder(target) as tmp:
        assert tmp.parent == target.parent and tmp != target
        _write(tmp, {"report.md": "new", "equilibrium.nc": "new"})
        if existing:  # the previous folder stays as it was until the block completes
            assert (target / "report.md").read_text() == "old"
    assert (target / "report.md").read_text() == "new"
    assert (target / "equilibrium.nc").read_text() == "new"
    if existing:  # a file the run does not write is carried over
        assert (target / "mine.txt").read_text() == "user's"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # nothing left behind


@pytest.mark.parametrize("error", [RuntimeError, KeyboardInterrupt, SystemExit])
def test_atomic_folder_keeps_the_previous_folder_on_failure(tmp_path, error):
    target = tmp_path / "out"
    target.mkdir()
    _write(target, {"report.md": "old", "equilibrium.nc": "old"})
    with pytest.raises(error):
        with atomic_folder(target) as tmp:
            _write(tmp, {"equilibrium.nc": "new"})
            raise error()
    assert (target / "report.md").read_text() == "old"
    assert (target / "equilibrium.nc").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.fixture
def stub_reproduce(monkeypatch):
    """`reproduce` with two tiny figures (the second may fail) and no §7 computations."""
    import demembrane.reproduce.report as report
    from demembrane.reproduce.result import FigureResult

    state = {"fail": False}

    def builder(tag):
        def build(quick):
            from demembrane.reports import new_figure

            if tag == "b" and state["fail"]:
                raise KeyboardInterrupt  # as a Ctrl-C between two figures would
            fig, ax = new_figure((4, 3))
            ax.plot([0, 1], [0, 1])
            ds = xr.Dataset({"y": ("x", np.arange(3.0) + (10 if state["fail"] else 0))})
            return FigureResult(tag, f"stub {tag}", fig, ds, {})

        return build

    stubs = {"a": builder("a"), "b": builder("b")}
    monkeypatch.setattr(report, "BUILDERS", stubs)
    # the figures are written on the local pool (forked workers inherit the stubs)
    monkeypatch.setattr("demembrane.reproduce.figures.BUILDERS", stubs)
    monkeypatch.setattr(report, "section7_frequencies", lambda: {"mass_effect": {}})
    monkeypatch.setattr(report, "fit_check", lambda quick: None)
    return state


def test_interrupted_reproduce_leaves_the_previous_folder(tmp_path, stub_reproduce):
    from demembrane.reproduce import reproduce

    out = tmp_path / "rep"
    reproduce(out, quick=True, progress=False, only=["a", "b"])
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert {"a.nc", "b.nc", "a.png", "report.md"} <= set(before)
    stub_reproduce["fail"] = True
    with pytest.raises(KeyboardInterrupt):
        reproduce(out, quick=True, progress=False, only=["a", "b"])
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before  # a.nc not replaced
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]
