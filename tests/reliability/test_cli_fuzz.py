"""Issue 13: a fuzz test of the whole command line.  Hypothesis draws a command and, for
each of its options (found by introspecting the click group), plausible or hostile
values: numbers, NaN, inf, negative, huge, empty, lists, ranges, reversed ranges, unit
strings, paths into missing folders, devices, binary files.  Every run, in process, must
end in one of three ways: exit 0 with a result (and not every point failed), exit 2 with
one line on stderr (bad input), or exit 1 with one line (a numerical failure); never a
traceback, an "internal error", or a run past the time limit.

Runs are kept short: a small mesh and a short duration come first on every command line,
and the drawn values of the options that set the amount of work (mesh, counts, steps,
durations, periods) are bounded when plausible; hostile values of those options are still
drawn (they must be refused).  Not run: `reproduce` and `analyze` (minutes per run; their
inputs are tested in test_cli_inputs.py), `demo` (no options), `stability-chart` (tens of
seconds per admissible run), the `--workers`, `--scheduler` and `--resume` options (they
start process pools or connect to schedulers; tested in test_faults.py).
"""

import json
import math
import signal

import click
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from demembrane.cli import main

# uncertainty: a CASE argument (as analyze) and a sampling run of tens of seconds; its bad
# inputs are tests/reliability/test_uncertainty_inputs.py
# acoustic: a CASE argument too, and a pool of workers per run; its bad inputs are
# tests/reliability/test_acoustic_inputs.py
# design: a CASE argument, --out a report folder, and an optimisation of seconds per run;
# its bad inputs are tests/reliability/test_design_inputs.py
# explore: serves a web page until interrupted; its inputs are tested in tests/browser
# and tests/unit/test_explore_*.py
SKIP_COMMANDS = {
    "explore",
    "reproduce",
    "analyze",
    "demo",
    "stability-chart",
    "uncertainty",
    "acoustic",
    "design",
}
SKIP_OPTIONS = {"--workers", "--scheduler", "--resume", "--quiet", "--help", "-h"}
TIME_LIMIT_S = 60  # per command line: far above any bounded run here (≤ a few s), so a hang

COMMANDS = sorted(set(main.commands) - SKIP_COMMANDS)

#: first on every command line (later drawn values override them): keep runs short
BASE = {
    "--elements": ["--elements", "3"],
    "--order": ["--order", "4"],
    "--duration": ["--duration", "2"],
    "--periods": ["--periods", "2"],
    "--settle-periods": ["--settle-periods", "1"],
    "--steps": ["--steps", "20"],
    "--points": ["--points", "4"],
    "--count": ["--count", "2"],
}

HOSTILE_NUMBERS = ["nan", "inf", "-inf", "-1", "-0", "0", "1e300", "-1e300", "1e-300", "", "abc"]
HOSTILE_INTS = ["0", "-1", "-100", "10000000000", "1.5", "x", "", "nan"]
#: plausible values of the options that set the amount of work
WORK = {
    "--elements": ["2", "3", "4"],
    "--order": ["2", "3", "4", "6"],
    "--count": ["1", "2", "3"],
    "--points": ["3", "4"],
    "--steps": ["5", "20"],
    "--modes": ["1", "2"],
    "--periods": ["1", "2"],
    "--settle-periods": ["0", "1"],
    "--duration": ["0.5", "1", "2"],
    "--steps-per-period": ["40", "64"],
    "--damping-mode": ["1", "2", "3", "1000"],
    "--cfl": ["0.3", "0.5", "1e-7", "2"],
    "--settle": ["0", "0.5", "30"],
}
VALUES = {
    "--prestretch": ["1", "1.2", "2", "3", "0.5", "1e300", "3,2", "1:3:3", "3:1:3"],
    "--pressure": ["0", "0.05", "0.1", "0.5", "2", "10", "0:0.2:3", "0.2:0:3", "0,0.1"],
    "--voltage": ["0", "0.05", "0.1", "0.3", "0.9", "0:0.1:2", "1 kV"],
    "--ac": ["0", "0.001", "0.01", "0.1", "1", "0:0.01:2"],
    "--omega": ["1", "2.3", "5", "1:3:3", "3:1:3", "1:2:1000000000", "0", "1:2"],
    "--frequency": ["50 Hz", "10:60:3", "1 kV", "50"],
    "--volume": ["1:2:3", "2:1:3", "0:1:2", "1"],
    "--step-size": ["0.01", "0.05", "0", "-1"],
    "--electrode-mass": ["0", "1", "4", "1e300"],
    "--damping-ratio": ["0", "0.01", "0.05", "2", "-0.1"],
    "--max-amplitude": ["0.5", "2", "0"],
    "--memory-limit": ["1 GB", "100 MB", "1 kB", "abc", "-1 GB", "1e30 GB"],
    "--material": [
        "neo-hookean",
        "gent:jm=20",
        "gent:jm=97.2",
        "gent:jm=3",
        "gent:jm=-1",
        "gent:jm=nan",
        "arruda-boyce:stretch_limit=1.5",
        "arruda-boyce",
        "mooney-rivlin:alpha=0.2",
        "rubber",
        "gent:jm",
        "--debug",
        "",
    ],
    "--set": [
        "voltage=1 kV",
        "pressure=60 Pa",
        "pressure=-1 Pa",
        "breakdown_field=1 V/m",
        "thickness=0 mm",
        "bogus=1",
        "pressure",
        "frequency=50 Hz",
        "prestretch=1e300",
    ],
}


#: plausible values of one command's option, where others make admissible runs long
#: (snap-through away from the default Gent case traces up to 2000 steps: ~30 s)
BOUNDED = {
    ("snap-through", "--material"): ["gent:jm=97.2"],
    ("snap-through", "--prestretch"): ["1.2"],
    ("snap-through", "--voltage"): ["0"],
}


def _paths(tmp):
    binary = tmp / "binary.toml"
    binary.write_bytes(bytes(range(256)) * 8)
    utf16 = tmp / "utf16.csv"
    utf16.write_bytes("volume [ml],pressure [Pa]\n10,50\n".encode("utf-16"))
    data = tmp / "data.csv"
    data.write_text("volume [ml],pressure [Pa]\n10,50\n20,60\n30,65\n")
    missing = tmp / "missing-dir"  # never created: --plot and --case must refuse it
    return {  # option -> (plausible, hostile)
        "--case": (
            ["vhb4905", "vhb4910"],
            ["nosuch", str(binary), "/dev/zero", f"{missing}/c.toml", str(tmp)],
        ),
        "--out": (
            [str(tmp / "r.json"), str(tmp / "r.csv"), str(tmp / "r.nc")],
            [str(tmp / "r.txt"), "/dev/null/r.json", "/dev/null", str(tmp)],
        ),
        "--plot": ([str(tmp / "p.png")], [f"{missing}/p.png", str(tmp / "p.txt")]),
        "data": (
            [str(data)],
            [str(utf16), str(binary), "/dev/zero", str(tmp / "missing.csv")],
        ),
        # the CASE argument of sensitivity, uncertainty, design and acoustic
        "case_spec": (
            ["vhb4905", "vhb4910"],
            ["nosuch", str(binary), "/dev/zero", f"{missing}/c.toml", str(tmp)],
        ),
    }


def _option_values(command, param, paths):
    """(option name, plausible values, hostile values); (name, None, None) for a flag."""
    name = param.opts[0] if param.opts else param.name
    if getattr(param, "is_flag", False):
        return name, None, None
    if isinstance(param.type, click.Choice):
        return name, list(param.type.choices), ["bogus", ""]
    if name in paths:
        good, bad = paths[name]
        return name, good, bad
    if (command, name) in BOUNDED:
        return name, BOUNDED[command, name], HOSTILE_NUMBERS
    if name in WORK:
        good, bad = WORK[name], HOSTILE_INTS
    elif name in VALUES:
        good, bad = VALUES[name], HOSTILE_NUMBERS
    elif isinstance(param.type, click.types.IntParamType):
        good, bad = ["1", "2"], HOSTILE_INTS
    else:
        good, bad = ["0.1", "1", "1,2", "0:1:3"], HOSTILE_NUMBERS
    if isinstance(param.type, (click.types.FloatParamType, click.types.IntParamType)):
        # values the option's type cannot parse are hostile, not plausible
        parse = float if isinstance(param.type, click.types.FloatParamType) else int
        bad = bad + [v for v in good if not _parses(parse, v)]
        good = [v for v in good if _parses(parse, v)]
    return name, good, bad


def _parses(parse, text):
    try:
        parse(text)
        return True
    except ValueError:
        return False


#: options that a case sets (combined with --case they are refused): not drawn with one
CASE_SET = {"--prestretch", "--pressure", "--voltage", "--material", "--electrode-mass", "--ac"}


@st.composite
def command_lines(draw, paths):
    """A command and some of its options: each option with probability 1/3, its value
    hostile with probability 1/4 (so that admissible runs are drawn too); a case
    (with --set overrides) one time in four for the static commands, instead of the
    normalised flags."""
    name = draw(st.sampled_from(COMMANDS))
    cmd = main.commands[name]
    args = [name]
    drawn = []
    opts = {p.opts[0] for p in cmd.params if p.opts}
    # dynamics commands take their duration and frequency from a case: too long a run here
    static = "--duration" not in opts and "--periods" not in opts
    with_case = "--case" in opts and (name == "fit" or (static and draw(st.integers(0, 3)) == 0))
    for param in cmd.params:
        opt, good, bad = _option_values(name, param, paths)
        if opt in SKIP_OPTIONS:
            continue
        if with_case and opt == "--case":
            drawn += [opt, draw(st.sampled_from(good + bad))]
            continue
        if (opt in ("--case", "--set") and not with_case) or (with_case and opt in CASE_SET):
            continue
        if opt in BASE:
            args += BASE[opt]
        required = isinstance(param, click.Argument) or param.required
        if not required and draw(st.integers(0, 2)) != 0:
            continue
        if good is None:
            drawn.append(opt)
            continue
        for _ in range(2 if param.multiple and draw(st.booleans()) else 1):
            pool = bad if draw(st.integers(0, 3)) == 0 else good
            value = draw(st.sampled_from(pool))
            drawn += [value] if isinstance(param, click.Argument) else [opt, value]
    return args + drawn


class Hang(BaseException):
    """Raised by the alarm: not an Exception, so nothing in the CLI can swallow it."""


def _alarm(signum, frame):
    raise Hang()


def _all_points_failed(record) -> bool:
    pts = record.get("points") if isinstance(record, dict) else None
    if not isinstance(pts, list) or not pts:
        return False
    return all(isinstance(p, dict) and p.get("error") for p in pts)


def _numbers(obj):
    if isinstance(obj, bool):
        return []
    if isinstance(obj, (int, float)):
        return [obj]
    if isinstance(obj, dict):
        return [v for x in obj.values() for v in _numbers(x)]
    if isinstance(obj, list):
        return [v for x in obj for v in _numbers(x)]
    return []


def check(args):
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(TIME_LIMIT_S)
    try:
        r = CliRunner().invoke(main, args)
    except Hang:
        pytest.fail(f"ran past {TIME_LIMIT_S} s: demembrane {' '.join(args)}")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    where = f"demembrane {' '.join(map(repr, args))}"
    err = r.stderr
    assert r.exit_code in (0, 1, 2), (where, r.exit_code, err, r.exception)
    assert "Traceback" not in err and "internal error" not in err, (where, err)
    assert not isinstance(r.exception, Hang)
    if r.exit_code == 0:
        assert r.exception is None, (where, r.exception)
        if "--json" in args and r.stdout.strip():
            record = json.loads(r.stdout)
            assert not _all_points_failed(record), (where, "exit 0 with every point failed")
            numbers = _numbers(record)
            assert all(math.isfinite(v) for v in numbers), where
    else:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("demembrane: error:"), (where, err)


# CI: 100 examples stay well within a minute on 2 cores (most hostile lines are refused in
# milliseconds; an admissible one runs a 3-element mesh or a 2-unit duration)
@settings(
    max_examples=100,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(data=st.data())
def test_cli_fuzz_ends_in_a_result_or_one_line(tmp_path_factory, data):
    tmp = tmp_path_factory.mktemp("fuzz")
    args = data.draw(command_lines(_paths(tmp)))
    check(args)


#: The commands given every numeric option NaN: those the random lines skip for their
#: run time are refused before any work, so only the whole-report ones stay out.
HOSTILE_COMMANDS = sorted(set(main.commands) - {"reproduce", "analyze", "demo", "stability-chart"})


@pytest.mark.parametrize("name", HOSTILE_COMMANDS)
def test_every_command_with_only_hostile_numbers_is_one_line(tmp_path, name):
    """Each command once with every numeric option NaN: refused with one line."""
    cmd = main.commands[name]
    args = [name]
    for param in cmd.params:
        opt = param.opts[0] if param.opts else param.name
        if isinstance(param, click.Argument):
            args.append(_paths(tmp_path)[opt][0][0])
        elif opt in SKIP_OPTIONS or getattr(param, "is_flag", False):
            continue
        elif isinstance(param.type, (click.types.FloatParamType, click.types.IntParamType)):
            args += [opt, "nan"]
    if name == "fit":
        args += ["--case", "vhb4910", "--set", "shear_modulus=nan kPa"]
    if len(args) == 1 or (name == "fit" and len(args) == 2):
        pytest.skip(f"{name} has no numeric options")
    check(args)
