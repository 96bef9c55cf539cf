"""Issue 13, classes 7 and 11 on the command line: bad inputs give one line on stderr and
exit status 2 (never a traceback, a hang or an "internal error"), checked before any
computing; messages name the option; numbers are never printed as -0."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from demembrane.cli import main
from demembrane.cli.outputs import fmt
from demembrane.cli.values import MAX_RANGE_COUNT, parse_values
from demembrane.errors import InputError

# small meshes: these tests are about the plumbing, not the accuracy
MESH = ["--elements", "3", "--order", "4"]


def run(*args):
    r = CliRunner().invoke(main, [str(a) for a in args])
    return r.exit_code, r.stdout, r.stderr


def one_line_exit_2(args, needle=None):
    code, out, err = run(*args)
    assert code == 2, (args, code, out, err)
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    if needle:
        assert needle.lower() in err.lower(), err
    return err


# -- case files and fit data: only small regular UTF-8 files ------------------------------

PRESET = (Path(__file__).parents[2] / "src/demembrane/presets/vhb4905.toml").read_text()


def _case_file(tmp_path, kind):
    p = tmp_path / f"{kind}.toml"
    if kind == "binary":
        p.write_bytes(bytes(range(256)) * 4)
    elif kind == "utf16":
        p.write_bytes(PRESET.encode("utf-16"))
    elif kind == "latin1":
        p.write_bytes(b"# caf\xe9\n" + PRESET.encode())  # one Latin-1 byte in UTF-8 text
    elif kind == "nul":
        p.write_bytes(PRESET.encode() + b"\x00")
    elif kind == "huge":
        p.write_text("# " + "x" * 1_100_000 + "\n" + PRESET)
    elif kind == "fifo":
        os.mkfifo(p)
    elif kind == "folder":
        p.mkdir()
    elif kind == "missing":
        pass
    return str(p)


@pytest.mark.parametrize(
    "kind", ["binary", "utf16", "latin1", "nul", "huge", "fifo", "folder", "missing"]
)
@pytest.mark.parametrize("command", ["modes", "equilibrium", "critical"])
def test_case_file_that_is_not_small_utf8_text_is_refused(tmp_path, kind, command):
    one_line_exit_2([command, "--case", _case_file(tmp_path, kind)], "--case")


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/null", "/dev/urandom"])
def test_device_as_case_file_is_refused_without_reading(device):
    if not os.path.exists(device):
        pytest.skip(f"no {device}")
    one_line_exit_2(["modes", "--case", device], "not a regular file")


@pytest.mark.parametrize("bom", [b"", b"\xef\xbb\xbf"])
def test_case_file_in_utf8_with_or_without_bom_is_read(tmp_path, bom):
    p = tmp_path / "mine.toml"
    p.write_bytes(bom + PRESET.encode())
    code, out, err = run("modes", "--case", p, "--count", "1", *MESH, "--json")
    assert code == 0, err
    assert json.loads(out)["case"] == "mine"


def _csv(tmp_path, body: bytes, name="data.csv"):
    p = tmp_path / name
    p.write_bytes(body)
    return str(p)


@pytest.mark.parametrize(
    "body,needle",
    [
        (b"volume [ml],pressure [Pa]\n10,0\n20,0\n30,0\n", "pressures must be > 0"),
        (b"volume [ml],pressure [Pa]\n10,-5\n20,-6\n30,-7\n", "pressures must be > 0"),
        (b"volume [ml],pressure [Pa]\n10,50\n20,60,7\n30,65\n", "line 3"),
        (b"volume [ml],pressure [Pa]\n10,50\n20\n", "line 3"),
        (b"volume [ml],pressure [Pa],voltage [kV]\n10,50,-1\n20,60,-1\n", "voltages"),
        (b"volume [ml],pressure [Pa]\n", "header and at least one"),
        (b"volume [ml],volume [ml]\n1,2\n", "twice"),
        ("volume [ml],pressure [Pa]\n10,50\n".encode("utf-16"), "UTF-16"),
        (b"\x00\x01\x02\xff\xfe\x80", "UTF-8"),
    ],
)
def test_bad_fit_data_is_one_line(tmp_path, body, needle):
    one_line_exit_2(["fit", _csv(tmp_path, body), "--case", "vhb4910"], needle)


@pytest.mark.parametrize("data", ["/dev/zero", "fifo", "folder"])
def test_fit_data_must_be_a_regular_file(tmp_path, data):
    if data == "fifo":
        data = str(tmp_path / "pipe.csv")
        os.mkfifo(data)
    elif data == "folder":
        data = str(tmp_path)
    code, _, err = run("fit", data, "--case", "vhb4910")
    assert code == 2 and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("bom", [b"", b"\xef\xbb\xbf"])
def test_fit_csv_header_with_a_bom_is_read(tmp_path, bom):
    from demembrane.cases.measurements import read_pv_csv

    p = _csv(tmp_path, bom + b"volume [ml],pressure [Pa],voltage [kV]\n10,50,0\n20,60,1\n")
    d = read_pv_csv(p)
    assert d.volume.tolist() == pytest.approx([10e-6, 20e-6])  # ml -> m^3, exact scaling
    assert d.voltage.tolist() == pytest.approx([0.0, 1e3])


# -- figure and folder outputs, checked before computing -----------------------------------


@pytest.mark.parametrize(
    "plot", ["{tmp}/missing/p.png", "{tmp}/missing/sub/p.pdf", "/dev/null/p.svg"]
)
def test_plot_into_a_missing_folder_is_refused_up_front(tmp_path, plot):
    plot = plot.format(tmp=tmp_path)
    data = _csv(tmp_path, b"volume [ml],pressure [Pa]\n10,50\n20,60\n30,65\n")
    one_line_exit_2(["fit", data, "--case", "vhb4910", "--plot", plot], "--plot")
    assert not (tmp_path / "missing").exists()


@pytest.mark.parametrize("command", [["reproduce", "--quick"], ["analyze", "vhb4905", "--quick"]])
@pytest.mark.parametrize("target", ["/dev/null", "file", "/dev/null/x"])
def test_folder_outputs_refuse_files_and_devices(tmp_path, command, target):
    if target == "file":
        target = tmp_path / "a-file"
        target.write_text("keep me")
    one_line_exit_2([*command, "--quiet", "--out", target], "--out")
    if isinstance(target, Path):
        assert target.read_text() == "keep me"


@pytest.mark.parametrize("command", [["reproduce", "--quick"], ["analyze", "vhb4905", "--quick"]])
def test_folder_output_may_not_contain_the_current_folder(tmp_path, command, monkeypatch):
    monkeypatch.chdir(tmp_path)
    one_line_exit_2([*command, "--quiet", "--out", "."], "current folder")


_NO_MPL = """
import sys
sys.modules['matplotlib'] = None  # any import of matplotlib now raises ImportError
from demembrane.cli import main
main({args!r})
"""


@pytest.mark.parametrize(
    "args",
    [
        ["reproduce", "--quick", "--quiet", "--out", "{tmp}/r"],
        ["analyze", "vhb4905", "--quick", "--quiet", "--out", "{tmp}/a"],
        ["fit", "{tmp}/d.csv", "--case", "vhb4910", "--plot", "{tmp}/f.png"],
        ["periodic", "--ac", "0.01", "--omega", "2", "--plot", "{tmp}/o.png"],
    ],
)
def test_missing_matplotlib_is_named_before_computing(tmp_path, args):
    (tmp_path / "d.csv").write_text("volume [ml],pressure [Pa]\n10,50\n20,60\n30,65\n")
    args = [a.format(tmp=tmp_path) for a in args]
    r = subprocess.run(
        [sys.executable, "-c", _NO_MPL.format(args=args)],
        capture_output=True,
        text=True,
        timeout=120,  # a generous bound: the check must come before any computing
    )
    assert r.returncode == 2, r.stderr
    assert "pip install 'demembrane[plot]'" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not (tmp_path / "r").exists() and not (tmp_path / "a").exists()


# -- --debug where it is not the global flag -------------------------------------------------


@pytest.mark.parametrize(
    "args",
    [
        ["modes", "--debug"],
        ["equilibrium", "--pressure", "0.1", "--debug"],
        ["critical", "--debug"],
        ["tune", "--debug"],
    ],
)
def test_debug_after_the_command_is_a_usage_error(args):
    one_line_exit_2(args, "demembrane --debug COMMAND")


@pytest.mark.parametrize(
    "args",
    [
        ["modes", "--material", "--debug"],
        ["modes", "--case", "--debug"],
        ["tune", "--pressure", "--debug"],
        ["equilibrium", "--set", "--debug"],
    ],
)
def test_debug_as_an_option_value_asks_for_no_traceback(args):
    err = one_line_exit_2(args)
    assert "Traceback" not in err


@pytest.mark.parametrize(
    "args, code",
    [
        (["modes", "--prestretch", "0.5"], 2),  # an input error stays exit 2 with --debug
        (["modes", "--elements", "0", "--order", "0"], 2),
        (["modes", "--no-such-option"], 2),  # a usage error too
    ],
)
def test_debug_before_the_command_shows_the_traceback_with_the_same_status(args, code, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--debug", *args])
    assert exc.value.code == code
    assert "Traceback" in capsys.readouterr().err


# -- mesh and membrane arguments: refused, never replaced by defaults ----------------------


@pytest.mark.parametrize(
    "args",
    [
        ["modes", "--elements", "0"],
        ["modes", "--order", "0"],
        ["modes", "--elements", "0", "--order", "0"],
        ["modes", "--elements", "-3"],
        ["critical", "--elements", "1", "--order", "1"],
        ["equilibrium", "--elements", "1", "--order", "1"],
        ["modes", "--electrode-mass", "1e300"],
        ["modes", "--electrode-mass", "-1"],
        ["modes", "--electrode-mass", "nan"],
        ["modes", "--prestretch", "1e300"],
        ["critical", "--prestretch", "1e300"],
        ["tune", "--prestretch", "1e300"],
        ["path", "--prestretch", "1e300"],
        ["equilibrium", "--order", "1000"],
    ],
)
def test_bad_membrane_arguments_are_one_line(args):
    one_line_exit_2(args)


# -- value lists and ranges ------------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        f"0:1:{MAX_RANGE_COUNT + 1}",
        "0:1:1000000000",
        "0:1:10000000000000000000000",
        "0:1:0",
        "0:1:-5",
        "1:0:3",
        "0:1",
        "0:1:2:3",
        "0:nan:3",
        "inf:1:3",
        "0:1:x",
        "",
        "1,,2",
        "1,nan",
        "abc",
    ],
)
def test_parse_values_refuses_bad_lists_naming_the_option(text):
    with pytest.raises(InputError, match="--pressure"):
        parse_values("pressure", text)


@pytest.mark.parametrize("text,n", [("0:1:1", 1), ("0:1:5", 5), ("1,2,3", 3), ("0.5", 1)])
def test_parse_values_accepts_good_lists(text, n):
    assert len(parse_values("pressure", text)) == n


@pytest.mark.parametrize(
    "args,needle",
    [
        (["tune", "--prestretch", "0.5,3"], "prestretch"),
        (["tune", "--prestretch", "3,0.9"], "prestretch"),
        (["tune", "--pressure", "-1,0.1"], "pressure"),
        (["tune", "--pressure", "0.1,nan"], "pressure"),
        (["tune", "--voltage", "0.1,-0.2"], "voltage"),
        (["tune", "--pressure", "0:1:2000000"], "--pressure"),
        (["critical-curve", "--prestretch", "3,0.5", "--points", "3"], "prestretch"),
    ],
)
def test_tune_validates_every_value_before_any_work(args, needle):
    one_line_exit_2([*args, *MESH], needle)


def test_tune_point_beyond_critical_is_still_a_per_point_result():
    code, out, err = run("tune", "--pressure", "0.1,5", *MESH, "--json")
    assert code == 0, err
    pts = json.loads(out)["points"]
    assert pts["omega_1"][0] is not None and pts["omega_1"][1] is None and pts["error"][1]


def test_tune_with_every_point_beyond_critical_is_not_exit_0():
    code, _, err = run("tune", "--pressure", "5,6", *MESH)
    assert code == 2 and "no point" in err


@pytest.mark.parametrize(
    "args,needle",
    [
        (["path", "--volume", "1:2:3"], "--volume"),
        (["path", "--parameter", "voltage", "--volume", "1:2:3"], "--volume"),
        (["path", "--parameter", "prestretch", "--volume", "1:2:3"], "--volume"),
        (["path", "--parameter", "volume", "--volume", "1:2:3", "--steps", "5"], "--steps"),
        (["path", "--parameter", "volume", "--volume", "1:2:3", "--step-size", "0.1"], "--step"),
        (["path", "--parameter", "volume", "--volume", "1:2:3", "--pressure", "0.1"], "--press"),
        (["path", "--parameter", "volume"], "--volume"),
    ],
)
def test_path_refuses_options_that_do_not_apply(args, needle):
    one_line_exit_2([*args, *MESH], needle)


# -- numbers as printed ----------------------------------------------------------------------


@pytest.mark.parametrize("value", [-0.0, -1e-12, -4e-9, -1e-300])
@pytest.mark.parametrize("spec", [".6g", ">12.7f", ">10.4f", ".3f", ">9.5f", "g"])
def test_fmt_never_prints_negative_zero(value, spec):
    text = fmt(value, spec).strip()
    assert not (text.startswith("-") and float(text) == 0), text


@pytest.mark.parametrize(
    "args",
    [
        ["modes", "--prestretch", "1.5", "--count", "3"],
        ["equilibrium", "--prestretch", "2"],
        ["critical", "--prestretch", "2"],
        ["tune", "--prestretch", "1.5,2", "--count", "2"],
    ],
)
def test_tables_print_no_negative_zero(args):
    import re

    code, out, err = run(*args, *MESH)
    assert code == 0, err
    assert not re.search(r"(?<![\w.])-0(\.0*)?(?![\d.e])", out), out


# -- errors for a case are in the case's units -----------------------------------------------


@pytest.mark.parametrize("pressure", ["2 kPa", "5 kPa", "1e5 Pa"])
@pytest.mark.parametrize("command", ["equilibrium", "modes"])
def test_errors_for_a_case_are_restated_in_its_units(command, pressure):
    err = one_line_exit_2(
        [command, "--case", "vhb4905", "--set", f"pressure={pressure}", *MESH], "Pa"
    )
    assert "case vhb4905" in err
    assert "critical pressure" in err and " Pa" in err.split("[normalised")[0]
