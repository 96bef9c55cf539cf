"""Bad input to `demembrane design` and `design()`: one line naming the key, exit status 2,
refused before any computing (none of these runs an optimisation)."""

from __future__ import annotations

import pytest

import demembrane as dm
from demembrane import InputError
from demembrane.analyses.design_spec import Margins, free_variable, target
from tests.reliability._cli import one_line_error, run

_FREE = ("--free", "prestretch=2:4")


@pytest.mark.parametrize(
    "args, words",
    [
        # unknown design variables, in either flag form
        (("--target", "f1 = 70 Hz", "--free", "stretch=2:4"), ("--free", "'stretch'", "unknown")),
        (("--target", "f1 = 70 Hz", "--free", "modulus=1kPa:2kPa"), ("'modulus'", "unknown")),
        # inverted and empty bounds, bounds below the variable's range
        (("--target", "f1 = 70 Hz", "--free", "prestretch=4:2"), ("prestretch=4:2", "inverted")),
        (("--target", "f1 = 70 Hz", "--free", "prestretch=3:3"), ("prestretch=3:3", "empty")),
        (
            ("--target", "f1 = 70 Hz", "--free", "pressure=150Pa:20Pa"),
            ("pressure=150:20", "inverted"),
        ),
        (("--target", "f1 = 70 Hz", "--free", "prestretch=0.5:4"), ("prestretch", "> 1")),
        (("--target", "f1 = 70 Hz", "--free", "prestretch=2"), ("--free", "LOW:HIGH")),
        # a bound without its unit, of the wrong dimension, not finite
        (("--target", "f1 = 70 Hz", "--free", "pressure=20:150"), ("--free pressure", "Pa")),
        (("--target", "f1 = 70 Hz", "--free", "pressure=20V:150V"), ("--free pressure", "Pa")),
        (("--target", "f1 = 70 Hz", "--free", "thickness=inf:1mm"), ("--free thickness",)),
        # targets on modes that do not exist
        (("--target", "f0 = 70 Hz", *_FREE), ("--target", "'f0'", "no such mode")),
        (("--target", "f(2,0) = 70 Hz", *_FREE), ("'f(2,0)'", "no such mode")),
        (("--target", "f(1,99) = 70 Hz", *_FREE), ("'f(1,99)'", "no such mode")),
        (("--target", "f2/f0 = 1.5", *_FREE), ("'f0'", "no such mode")),
        # not the grammar: never evaluated
        (("--target", "__import__('os') = 1 Hz", *_FREE), ("--target", "f<k>")),
        (("--target", "f1 == 70 Hz", *_FREE), ("--target", "NAME = VALUE")),
        (("--target", "f1", *_FREE), ("--target", "NAME = VALUE")),
        (("--target", "f1/f2/f3 = 2", *_FREE), ("--target", "one ratio")),
        (("--target", "f1/f1 = 2", *_FREE), ("--target", "itself")),
        # values: no unit, not a frequency, a ratio that is not a number or ≤ 0
        (("--target", "f1 = 70", *_FREE), ("--target f1", "Hz")),
        (("--target", "f1 = 70 Pa", *_FREE), ("--target f1", "Hz")),
        (("--target", "f2/f1 = abc", *_FREE), ("--target", "bare number")),
        (("--target", "f2/f1 = -2", *_FREE), ("--target", "> 0")),
        # margins, starts, and what the design needs
        (("--target", "f1 = 70 Hz", *_FREE, "--min-margin", "150%"), ("--min-margin",)),
        (("--target", "f1 = 70 Hz", *_FREE, "--field-margin", "ten"), ("--field-margin",)),
        (("--target", "f1 = 70 Hz", *_FREE, "--starts", "0"), ("--starts",)),
        (
            (
                "--target",
                "f1 = 70 Hz",
            ),
            ("--free", "at least one"),
        ),
        (
            ("--target", "f1 = 70 Hz", "--target", "f2 = 90 Hz", *_FREE),
            ("2 targets", "free variables"),
        ),
        (("--target", "f1 = 70 Hz", *_FREE, *_FREE), ("prestretch", "twice")),
        # a target given twice (review item 2: before, "cannot be met … f1 ≥ 70.49 Hz")
        (
            (
                "--target",
                "f1 = 70 Hz",
                "--target",
                "f1 = 71 Hz",
                *_FREE,
                "--free",
                "pressure=1Pa:9Pa",
            ),
            ("target 'f1'", "twice"),
        ),
    ],
)
def test_cli_refuses_bad_input(args, words):
    rc, _, err = run("design", "vhb4905", *args)
    one_line_error(rc, err, 2, *words, absent=("Traceback",))


def test_api_errors_name_their_parameter():
    case = dm.load_case("vhb4905")
    with pytest.raises(InputError) as e:
        dm.design(case, {"f1": 70.0}, {"stretch": (2, 4)})
    assert e.value.parameter == "free" and "'stretch'" in str(e.value)
    with pytest.raises(InputError) as e:
        dm.design(case, {"f1": 70.0}, {"prestretch": (4, 2)})
    assert e.value.parameter == "free" and "inverted" in str(e.value)
    with pytest.raises(InputError) as e:
        dm.design(case, {"f(3,0)": 70.0}, {"prestretch": (2, 4)})
    assert e.value.parameter == "target" and "no such mode" in str(e.value)
    with pytest.raises(InputError, match="at least one free"):
        dm.design(case, {"f1": 70.0}, {})
    with pytest.raises(InputError, match="finite"):
        free_variable("pressure", float("nan"), 10.0)
    with pytest.raises(InputError, match="> 0"):
        target("f1", 0.0)
    with pytest.raises(InputError, match="margin critical"):
        Margins(critical=-0.1)
