"""Issue 13, class 6: every static command that produces states flags the same conditions
(loss of tension; with a case, a true field above its breakdown field) in every output
format: the text, --json and --out .json/.csv/.nc."""

import json

import pandas as pd
import pytest
import xarray as xr
from click.testing import CliRunner

import demembrane as dm
from demembrane.cases import load_case, state_flags
from demembrane.cli import main
from demembrane.membrane import MeshSpec

MESH = ["--elements", "4", "--order", "4"]  # small meshes: the flags, not the accuracy
# a breakdown field far below the field at 1 kV (≈ 2e6 V/m on a 0.5 mm membrane)
BREAKDOWN = ["--case", "vhb4905", "--set", "breakdown_field=1 V/m", "--set", "voltage=1 kV"]


def run(*args):
    r = CliRunner().invoke(main, [str(a) for a in args])
    assert r.exit_code == 0, r.stderr
    return r.stdout


def _all_flags(d):
    """Every flag sentence in a JSON record (at any depth)."""
    if isinstance(d, dict):
        return [f for k, v in d.items() for f in (v if k == "flags" else _all_flags(v))]
    if isinstance(d, list):
        return [f for v in d for f in _all_flags(v)]
    return []


def _flat(x):
    return [y for v in x for y in (_flat(v) if isinstance(v, list) else [v])]


def _file_text(path):
    path = str(path)
    if path.endswith(".nc"):
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            texts = [str(v) for v in ds.attrs.values()]
            for v in ds.variables.values():
                if v.dtype.kind in "OUS":
                    texts += [str(x) for x in v.values.ravel()]
            return " ".join(texts)
    if path.endswith(".csv"):
        return pd.read_csv(path, keep_default_na=False).to_string()
    return open(path).read()


BREAKDOWN_COMMANDS = [
    ["equilibrium"],
    ["modes", "--count", "2"],
    ["tune"],
    ["critical", "--find", "pressure"],
    ["path", "--steps", "6"],
]


@pytest.mark.parametrize("command", BREAKDOWN_COMMANDS, ids=lambda c: c[0])
def test_breakdown_is_flagged_in_text_and_json(command):
    text = run(*command, *BREAKDOWN, *MESH)
    assert "warning: true field above the breakdown field" in text
    flags = _all_flags(json.loads(run(*command, *BREAKDOWN, *MESH, "--json")))
    assert any("breakdown" in f for f in _flat(flags)), flags


@pytest.mark.parametrize("ext", [".json", ".csv", ".nc"])
@pytest.mark.parametrize("command", BREAKDOWN_COMMANDS, ids=lambda c: c[0])
def test_breakdown_is_flagged_in_every_out_format(tmp_path, command, ext):
    out = tmp_path / f"r{ext}"
    run(*command, *BREAKDOWN, *MESH, "--out", out)
    assert "true field above the breakdown field" in _file_text(out)


@pytest.mark.parametrize("command", BREAKDOWN_COMMANDS, ids=lambda c: c[0])
def test_no_breakdown_flag_below_the_breakdown_field(command):
    case = ["--case", "vhb4905", "--set", "breakdown_field=1 GV/m", "--set", "voltage=1 kV"]
    flags = _all_flags(json.loads(run(*command, *case, *MESH, "--json")))
    assert not any("breakdown" in f for f in _flat(flags)), flags


# λ0 = 1 with a voltage: the rim region loses tension (σ2 < 0 near R = 1)
SLACK = ["--prestretch", "1", "--pressure", "0.05"]


@pytest.mark.parametrize("voltage", ["0.3", "0.5"])
@pytest.mark.parametrize(
    "command", [["equilibrium"], ["modes", "--count", "2"], ["tune"]], ids=lambda c: c[0]
)
def test_loss_of_tension_is_flagged_in_every_format(tmp_path, command, voltage):
    args = [*command, *SLACK, "--voltage", voltage, *MESH]
    assert "warning: loss of tension" in run(*args)
    assert any("loss of tension" in f for f in _flat(_all_flags(json.loads(run(*args, "--json")))))
    for ext in (".json", ".csv", ".nc"):
        out = tmp_path / f"r{ext}"
        run(*args, "--out", out)
        assert "loss of tension" in _file_text(out), ext


def test_path_flags_each_point_that_loses_tension():
    d = json.loads(
        run(
            "path",
            "--prestretch",
            "1",
            "--parameter",
            "voltage",
            "--pressure",
            "0.05",
            "--steps",
            "10",
            *MESH,
            "--json",
        )  # fmt: skip
    )
    pts = d["points"]
    assert len(pts["point_flags"]) == len(pts["pressure"])
    assert any(any("loss of tension" in f for f in fl) for fl in pts["point_flags"])


@pytest.mark.parametrize("field", ["1 V/m", "1 kV/m", "1 MV/m"])
@pytest.mark.parametrize("volts", [500.0, 1000.0, 2000.0])
def test_state_flags_applies_the_case_breakdown_field(field, volts):
    case = load_case("vhb4905", [f"breakdown_field={field}", f"voltage={volts} V"])
    setup = case.to_setup(MeshSpec(4, 4))
    eq = dm.solve_equilibrium(setup.membrane.build(), setup.loads.pressure, setup.loads.voltage)
    e_max = eq.true_field.max() * case.scales.field  # V/m
    flagged = any("breakdown" in f for f in state_flags(eq, case))
    assert flagged == (e_max > case.breakdown_field)
    assert not any("breakdown" in f for f in state_flags(eq, None))  # no case, no field
