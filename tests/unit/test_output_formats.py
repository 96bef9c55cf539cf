"""Issue 16: every command × every output format.  Each command runs once per format
(`--json` with `--out x.json`, `x.csv`, `x.nc`), normalised and with a case; each file
is non-empty, parses back, and holds the numbers of the --json of the same run, to
1e-12 relative: top-level values and table columns (not `stats`), by name — the CSV
header `name [unit]` (the main table holds the values, each further table its own
file `x.<table>.csv`), the .nc variable (a name used twice is prefixed by its table,
or `value_` for a value: `output.netcdf`).

The runs are cached in this module (`outcome`), so the schema test
(test_output_schema.py) reuses them when both run in one session.
"""

from __future__ import annotations

import atexit
import json
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest

from demembrane.output.fields import is_word
from demembrane.output.schema import TABLES

from ..reliability._cli import run

MESH = ["--elements", "3", "--order", "4"]  # coarse: these tests are about what is written
CASE = ["--case", "vhb4905"]
#: measured p–v points of vhb4910 (its model's pressure × 1.01: μ fits to 1.01 × 25.1 kPa)
FIT_DATA = "volume [ml],pressure [Pa],voltage [kV]\n10,163.99811,0\n38,571.60669,0\n"
FIT_DATA += "66,851.08744,0\n80,943.65824,0\n"

#: command → (normalised arguments, arguments with a case; None: no such run).  "{data}"
#: stands for fit's measured points.
COMMANDS = {
    "modes": ([*MESH, "--count", "2"], [*CASE, *MESH, "--count", "2"]),
    "equilibrium": ([*MESH, "--pressure", "0.1"], [*CASE, *MESH]),
    "path": (
        ["--parameter", "pressure", "--steps", "5", *MESH],
        [*CASE, "--parameter", "pressure", "--steps", "5", *MESH],
    ),
    "critical": (MESH, [*CASE, *MESH]),
    "critical-curve": (
        ["--prestretch", "3", "--points", "4", *MESH],
        [*CASE, "--prestretch", "3", "--points", "4", *MESH],
    ),
    "tune": (["--prestretch", "2,3", *MESH], [*CASE, "--prestretch", "2,3", *MESH]),
    "snap-through": (
        ["--material", "gent:jm=97.2", "--elements", "4", "--order", "4"],
        [
            *[*CASE, "--set", "material.model=gent", "--set", "material.jm=97.2"],
            *["--prestretch", "1.2", "--voltage", "0 kV", "--elements", "4", "--order", "4"],
        ],
    ),
    "respond": (
        ["--ac", "0.01", "--omega", "2", "--duration", "2", *MESH],
        [*CASE, "--ac", "0.1 kV", "--omega", "300 Hz", "--duration", "6 ms", *MESH],
    ),
    "sweep": (
        ["--ac", "0.01", "--omega", "2:3:2", "--duration", "2", *MESH, "--workers", "1"],
        [
            *CASE,
            *["--ac", "0.1 kV", "--frequency", "200 Hz:300 Hz:2", "--duration", "6 ms"],
            *MESH,
            *["--workers", "1"],
        ],
    ),
    "periodic": (
        ["--ac", "0.01", "--omega", "2", *MESH],
        [*CASE, "--ac", "0.1 kV", "--frequency", "300", *MESH],
    ),
    "stability-chart": (
        [
            *["--omega", "1.5:2.5", "--ac", "0:0.02", "--modes", "1", "--orders", "1"],
            *[*MESH, "--workers", "1"],
        ],
        [
            *CASE,
            *["--frequency", "50:70", "--ac", "0 kV:0.25 kV", "--modes", "1", "--orders", "1"],
            *MESH,
            *["--workers", "1"],
        ],
    ),
    "fit": (None, ["{data}", "--case", "vhb4910"]),
    "demo": ([], None),  # the paper's §4 table: normalised, no inputs
}
SYSTEMS = ("normalised", "si")
FORMATS = (".json", ".csv", ".nc")
RUNS = [
    (cmd, system)
    for cmd, args in COMMANDS.items()
    for system, a in zip(SYSTEMS, args)
    if a is not None
]
#: the keys of the JSON that are not result fields
HEADER = {"schema", "command", "version", "command_line", "units_system", "case", "scales"}
HEADER |= {"units", "normalised_by", "flags", "notes", "stats"}
RTOL = 1e-12

_FOLDER = Path(tempfile.mkdtemp(prefix="demembrane-outputs-"))
_CACHE: dict = {}


atexit.register(shutil.rmtree, _FOLDER, ignore_errors=True)  # other modules reuse the runs


def arguments(cmd: str, system: str) -> list[str]:
    """The command line of `cmd` in `system` ("normalised" or "si")."""
    args = COMMANDS[cmd][SYSTEMS.index(system)]
    data = _FOLDER / "pv.csv"
    if not data.exists():
        data.write_text(FIT_DATA)
    return [cmd, *[a.replace("{data}", str(data)) for a in args]]


def outcome(cmd: str, system: str, ext: str):
    """(exit code, JSON text on stdout, stderr, the --out path) of one run, cached."""
    key = (cmd, system, ext)
    if key not in _CACHE:
        folder = _FOLDER / f"{cmd}-{system}"
        folder.mkdir(exist_ok=True)
        out = folder / f"x{ext}"
        code, stdout, stderr = run(*arguments(cmd, system), "--json", "--out", str(out))
        _CACHE[key] = (code, stdout, stderr, out)
    return _CACHE[key]


def json_of(cmd: str, system: str, ext: str = ".json") -> dict:
    code, stdout, stderr, _ = outcome(cmd, system, ext)
    assert "internal error" not in stderr, stderr
    assert code == 0, stderr
    return json.loads(stdout)


# -- the numeric fields of a JSON object ----------------------------------------------------


def tables(obj: dict) -> list[str]:
    """The JSON's tables, in order (the first is the main CSV table)."""
    return [k for k, v in obj.items() if k in TABLES and isinstance(v, dict)]


def numbers(obj: dict):
    """[(table or None, name, values)] of every numeric field (values: a float array)."""
    out = []
    for key, value in obj.items():
        if key in HEADER or key in TABLES or is_word(key) or isinstance(value, bool):
            continue
        out.append((None, key, _floats(value)))
    for t in tables(obj):
        for key, value in obj[t].items():
            if not is_word(key) and not any(isinstance(v, bool) for v in value):
                out.append((t, key, _floats(value)))
    return out


def _floats(value):
    if isinstance(value, list):
        return np.array([np.nan if v is None else v for v in value], dtype=float)
    return np.array(np.nan if value is None else value, dtype=float)


def same(got, want, where):
    got = np.asarray(got, dtype=float)
    np.testing.assert_allclose(got, np.broadcast_to(want, got.shape), rtol=RTOL, err_msg=where)


# -- the tests --------------------------------------------------------------------------------


@pytest.mark.parametrize("ext", FORMATS)
@pytest.mark.parametrize(("cmd", "system"), RUNS)
def test_every_format_holds_the_numbers_of_the_json(cmd, system, ext):
    obj = json_of(cmd, system, ext)
    out = outcome(cmd, system, ext)[3]
    assert out.stat().st_size > 0
    assert obj["units_system"] == ("SI" if system == "si" else "normalised")
    assert numbers(obj), f"{cmd}: no numeric field in its JSON"
    {".json": _check_json, ".csv": _check_csv, ".nc": _check_nc}[ext](obj, out)


def _check_json(obj, out):
    assert json.loads(out.read_text()) == obj


def _csv_columns(df) -> dict:
    """{name: (unit or "1", column)} from headers ``name [unit]``."""
    out = {}
    for header in df.columns:
        name, _, unit = str(header).partition(" [")
        out[name] = (unit.rstrip("]") or "1", df[header])
    return out


def _check_csv(obj, out):
    import pandas as pd

    names = tables(obj)
    files = {t: out if i == 0 else out.with_name(f"x.{t}.csv") for i, t in enumerate(names)}
    frames = {t: _csv_columns(pd.read_csv(p)) for t, p in files.items()}
    main = frames[names[0]] if names else _csv_columns(pd.read_csv(out))
    normalised = obj["units_system"] == "normalised"
    for table, name, values in numbers(obj):
        columns = main if table is None else frames[table]
        assert name in columns, f"{name!r} ({table or 'value'}) not in the CSV {list(columns)}"
        unit, column = columns[name]
        want = obj["units"][name]  # "1", or an SI unit for a field SI in every run
        if normalised and name in obj["normalised_by"]:
            want = f"normalised: {obj['normalised_by'][name]}"  # never "[A]" (ampere)
        assert unit == want, (name, unit, want)
        same(column.to_numpy(dtype=float), values, f"CSV {table or 'value'} {name}")


def _check_nc(obj, out):
    import xarray as xr

    with xr.open_dataset(out, engine="h5netcdf") as ds:
        ds.load()
    for table, name, values in numbers(obj):
        prefixed = f"{table}_{name}" if table else f"value_{name}"
        var = prefixed if prefixed in ds.variables else name
        assert var in ds.variables, f"{name!r} ({table or 'value'}) not in the .nc"
        assert ds[var].attrs.get("units") == obj["units"][name] or var in ds.coords, var
        assert ds[var].attrs.get("long_name"), var
        same(ds[var].values, values, f".nc {var}")
