"""Fuzzing: random malformed case files and command lines never end in a traceback.

At least 1000 generated inputs in all: 600 case files and 500 command lines.
"""

import string

from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from demembrane.cases import SCHEMA, load_case
from demembrane.cli import main
from demembrane.errors import InputError

KEYS = [k for sec in SCHEMA.values() for k in sec] + ["thicknes", "radius", "mu", "", "x.y"]
SECTIONS = list(SCHEMA) + ["membrane ", "lods", "", "material.extra"]
UNITS = [
    "mm",
    "m",
    "in",
    "kg",
    "Pa",
    "kPa",
    "kV",
    "V",
    "Hz",
    "s",
    "kg/m^3",
    "g/m^2",
    "",
    "MV/m",
    "furlong",
    "mm^2",
    "1/s",
    "degC",
]
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-10, 10**6),
    st.sampled_from(["nan", "inf", "-1", "1e400", "0", "3", "abc", "1,2"]),
)
VALUES = st.one_of(
    st.builds(lambda n, u: f'"{n} {u}"', NUMBERS, st.sampled_from(UNITS)),
    NUMBERS.map(str),
    st.sampled_from(['"neo-hookean"', '"gent"', '"rubber"', "true", "[1, 2]", '""', "{}"]),
    st.text(string.printable, max_size=12).map(lambda t: repr(t)),
)
LINES = st.one_of(
    st.builds(lambda k, v: f"{k} = {v}", st.sampled_from(KEYS), VALUES),
    st.sampled_from(SECTIONS).map(lambda s: f"[{s}]"),
    st.text(string.printable, max_size=20),
)


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(LINES, max_size=16), st.booleans())
def test_malformed_case_files_raise_input_errors_only(tmp_path_factory, lines, base):
    path = tmp_path_factory.mktemp("case") / "case.toml"
    text = "\n".join(lines)
    if base:  # mutate a valid case rather than start from nothing
        from importlib import resources

        text = (
            resources.files("demembrane.presets").joinpath("vhb4905.toml").read_text() + "\n" + text
        )
    path.write_text(text)
    try:
        load_case(str(path))
    except InputError as exc:
        assert str(exc) and "\n" not in str(exc).strip()


TOKENS = [
    "--prestretch",
    "--pressure",
    "--voltage",
    "--material",
    "--count",
    "--json",
    "--elements",
    "--order",
    "--electrode-mass",
    "--case",
    "--set",
    "--out",
    "--csv",
    "--find",
    "--steps",
    "--parameter",
    "3",
    "0.1",
    "1",
    "-1",
    "0",
    "nan",
    "inf",
    "1e9",
    "abc",
    "1:2:0",
    "5:1:3",
    "gent",
    "gent:jm=-1",
    "rubber",
    "vhb4905",
    "thickness=1 kg",
    "x.txt",
    "pressure",
    "volume",
    "2",
    "12",
    "13",
    "0.5",
    "",
]
COMMANDS = ["modes", "equilibrium", "critical", "tune", "path", "nonexistent"]


@settings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(COMMANDS), st.lists(st.sampled_from(TOKENS), max_size=6))
def test_random_command_lines_never_trace_back(cmd, args):
    if "--steps" not in args and cmd == "path":
        args = args + ["--steps", "3"]
    r = CliRunner().invoke(main, [cmd, *args])
    out = r.stdout + r.stderr
    assert "Traceback" not in out
    assert r.exit_code in (0, 1, 2), (cmd, args, r.exit_code, out)
    if r.exit_code != 0:
        assert len(r.stderr.strip().splitlines()) == 1, (cmd, args, r.stderr)
        assert "internal error" not in r.stderr, (cmd, args, r.stderr)


PERIODIC_TOKENS = [
    "--omega",
    "--ac",
    "--pressure",
    "--voltage",
    "--periods",
    "--settle-periods",
    "--damping-ratio",
    "--damping-kind",
    "--max-amplitude",
    "--json",
    "--case",
    "--frequency",
    "2",
    "2:2.2:3",
    "1:2:0",
    "3:1:4",
    "0.01",
    "0",
    "-1",
    "nan",
    "inf",
    "abc",
    "1e9",
    "mass",
    "vhb4905",
    "",
]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.sampled_from(["2", "2:2.2:3", "nan", "1:2:0", "-1", "abc", "4.5:4.6:2"]),
    st.lists(st.sampled_from(PERIODIC_TOKENS), max_size=6),
)
def test_random_periodic_command_lines_never_trace_back(omega, args):
    r = CliRunner().invoke(main, ["periodic", "--omega", omega, *args])
    out = r.stdout + r.stderr
    assert "Traceback" not in out
    assert r.exit_code in (0, 1, 2), (args, r.exit_code, out)
    if r.exit_code != 0:
        assert len(r.stderr.strip().splitlines()) == 1, (args, r.stderr)
        assert "internal error" not in r.stderr, (args, r.stderr)
