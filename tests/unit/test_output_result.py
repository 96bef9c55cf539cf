"""`output.Result`: one layout in JSON, CF netCDF and tidy CSV (issue 16)."""

import json
import math

import numpy as np
import pytest

from demembrane.cases import load_case
from demembrane.errors import InputError
from demembrane.output import Result, Table, field, write

S = load_case("vhb4905").scales


def _result(scales=S):
    r = Result("modes", scales, "vhb4905" if scales else None)
    r.values = {"prestretch": 3.0, "pressure": 0.1, "material": "gent:jm=97.2", "stable": True}
    r.tables["modes"] = Table(
        "mode", {"mode": [1, 2], "omega": [1.5, 2.5], "kind": ["out-of-plane", "radial"]}
    )
    r.tables["natural_modes"] = Table("mode_n", {"omega": [1.0, 2.0, 3.0]})
    r.flags = ["tension lost at R = 0.9"]
    return r


def test_json_is_si_with_units_and_hz_beside_omega():
    d = _result().to_json()
    assert d["schema"] == "demembrane/1" and d["units_system"] == "SI"
    assert d["pressure"] == pytest.approx(0.1 * S.pressure, rel=1e-15)
    assert d["modes"]["omega"] == pytest.approx([1.5 * S.omega, 2.5 * S.omega], rel=1e-15)
    hz = np.array(d["modes"]["omega"]) / (2 * math.pi)
    np.testing.assert_allclose(d["modes"]["frequency_hz"], hz, rtol=1e-15)
    assert d["units"] == {
        "prestretch": "1", "pressure": "Pa", "mode": "1", "omega": "rad/s",
        "frequency_hz": "Hz",
    }  # fmt: skip
    assert d["modes"]["mode"] == [1, 2]  # integers stay integers
    assert d["scales"]["radius"] == S.radius and d["scales"]["units"]["density"] == "kg/m^3"


def test_normalised_json_names_each_scale():
    d = _result(None).to_json()
    assert d["units_system"] == "normalised" and d["scales"] is None
    assert d["pressure"] == 0.1 and d["units"]["pressure"] == "1"
    assert d["normalised_by"] == {"pressure": "mu*H/A", "omega": "sqrt(mu/rho)/A"}
    assert "frequency_hz" not in d["modes"]  # no Hz without scales


def test_netcdf_is_cf_with_si_and_normalised_beside(tmp_path):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("pint_xarray")
    write(_result(), tmp_path / "r.nc")
    with xr.open_dataset(tmp_path / "r.nc", engine="h5netcdf") as ds:
        # a column name two tables share is prefixed by its table
        assert "modes_omega" in ds and "natural_modes_omega" in ds and "omega" not in ds
        assert ds["modes_omega"].attrs["units"] == "rad/s"
        assert ds["modes_omega_normalised"].attrs == {
            "units": "1",
            "long_name": "angular frequency ω (normalised)",
            "normalised_by": "sqrt(mu/rho)/A",
        }
        assert ds["modes_frequency_hz"].attrs["units"] == "Hz"
        for name, var in ds.variables.items():
            assert "long_name" in var.attrs, name
        assert ds.attrs["scale_density"] == 960.0 and ds.attrs["schema"] == "demembrane/1"
        assert ds.attrs["flags"] == "tension lost at R = 0.9" and ds.attrs["stable"] == "true"
        q = ds[["pressure"]].pint.quantify()  # pint reads every unit written
        assert float(q["pressure"].pint.to("kPa").pint.magnitude) == pytest.approx(
            0.1 * S.pressure / 1e3, rel=1e-15
        )


def test_csv_one_tidy_table_per_file(tmp_path):
    import pandas as pd

    files = write(_result(), tmp_path / "r.csv")
    assert [f.name for f in files] == ["r.csv", "r.natural_modes.csv"]
    main = pd.read_csv(files[0])
    assert list(main.columns[:4]) == ["mode", "omega [rad/s]", "frequency_hz [Hz]", "kind"]
    # the scalars and the flags on every row of the main table, so the file stands alone
    assert list(main["pressure [Pa]"]) == [0.1 * S.pressure] * 2
    assert set(main["flags"]) == {"tension lost at R = 0.9"}
    other = pd.read_csv(files[1])
    assert len(other) == 3 and "pressure [Pa]" not in other
    normalised = write(_result(None), tmp_path / "n.csv")
    assert "omega [normalised: sqrt(mu/rho)/A]" in pd.read_csv(normalised[0]).columns


def test_values_only_is_one_row_and_nothing_is_an_error(tmp_path):
    import pandas as pd

    r = Result("critical", None, values={"pressure": 0.5, "kind": "fold"})
    (path,) = write(r, tmp_path / "c.csv")
    assert len(pd.read_csv(path)) == 1
    with pytest.raises(InputError, match="no table"):
        write(Result("x"), tmp_path / "e.csv")


def test_json_file_equals_the_printed_object(tmp_path):
    r = _result()
    write(r, tmp_path / "r.json")
    assert json.loads((tmp_path / "r.json").read_text()) == r.to_json()


def test_unknown_field_names_are_refused():
    with pytest.raises(KeyError, match="not a field"):
        Result("x", None, values={"dc": 0.1}).to_json()
    assert field("omega_3") == field("omega")  # a list's k-th entry is the same field


def test_unequal_columns_are_refused():
    with pytest.raises(ValueError, match="unequal length"):
        Table("point", {"omega": [1.0], "amplitude": [1.0, 2.0]})


def test_a_text_run_of_modes_does_not_load_xarray():
    """The mode shapes go to .nc only and are made only then: a plain run never imports
    xarray (about 1 s of start-up, issue 17)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from demembrane.cli import main\n"
        "sys.argv = ['demembrane', 'modes', '--harmonics', '0:1', '--count', '1',"
        " '--elements', '3', '--order', '4']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('xarray' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip().splitlines()[-1] == "False", out.stderr
