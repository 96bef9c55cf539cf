"""Issue 18, item 1: bad input to `sensitivities` and `demembrane sensitivity` — an unknown
quantity or parameter, a mode that does not exist — is one `InputError` naming the key (in
the CLI one line, exit status 2), raised before any long computation."""

from __future__ import annotations

import pytest

import demembrane as dm
from demembrane.analyses.sensitivity import sensitivities

from ._cli import one_line_error, run

MESH = dm.MeshSpec(4, 3)


@pytest.fixture(scope="module")
def case():
    return dm.load_case("vhb4905")


@pytest.mark.parametrize(
    ("quantities", "parameters", "words"),
    [
        pytest.param(["f9x"], None, ["'f9x'", "critical_pressure", "f(n,k)"], id="unknown q"),
        pytest.param(["omega1"], None, ["'omega1'", "apex"], id="another name"),
        pytest.param(["f0"], None, ["'f0'", "f1"], id="mode 0"),
        pytest.param(["f(1,0)"], None, ["'f(1,0)'", "k = 1"], id="harmonic mode 0"),
        pytest.param(["f1"], ["mu"], ["'mu'", "shear_modulus", "electrode_mass"], id="unknown p"),
        pytest.param(["f1"], ["jm"], ["'jm'", "prestretch"], id="a constant of another law"),
        pytest.param(["f1"], [], ["parameters", "prestretch"], id="no parameter"),
        pytest.param([], None, ["quantities"], id="no quantity"),
    ],
)
def test_bad_names_are_refused_naming_the_key(case, quantities, parameters, words):
    with pytest.raises(dm.InputError) as info:
        sensitivities(case, quantities, parameters, mesh=MESH)
    message = str(info.value)
    assert "\n" not in message
    for w in words:
        assert w in message, (w, message)
    assert info.value.parameter in ("quantities", "parameters")


@pytest.mark.parametrize(
    ("quantity", "words"),
    [
        # 4 elements of order 3: 13 nodes, 23 r–z unknowns, so at most 22 r–z modes
        pytest.param("f500", ["mode 500", "does not exist"], id="beyond the mesh"),
        pytest.param("f(2,40)", ["f(2,40)", "no out-of-plane mode"], id="harmonic beyond"),
        pytest.param("f(201,1)", ["quantities", "201"], id="harmonic beyond the largest"),
    ],
)
def test_a_mode_that_does_not_exist_is_refused(case, quantity, words):
    with pytest.raises(dm.InputError) as info:
        sensitivities(case, [quantity], ["density"], mesh=MESH)
    for w in words:
        assert w in str(info.value), (w, str(info.value))


def test_setup_or_case_must_be_a_case_or_a_setup():
    with pytest.raises(dm.InputError, match="setup_or_case"):
        sensitivities("vhb4905")


@pytest.mark.parametrize(
    ("args", "words"),
    [
        pytest.param(["--quantity", "f9x"], ["unknown quantity 'f9x'", "apex"], id="quantity"),
        pytest.param(["--parameter", "mu"], ["unknown parameter 'mu'", "density"], id="param"),
        pytest.param(["--quantity", "f(1,0)"], ["'f(1,0)'"], id="mode 0"),
        pytest.param(["--quantity", "f500"], ["mode 500", "does not exist"], id="mode beyond"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(args, words):
    rc, _, err = run("sensitivity", "vhb4905", "--elements", "4", "--order", "3", *args)
    one_line_error(rc, err, 2, *words, absent=("Traceback",))


def test_a_critical_load_the_case_lacks_is_left_out_of_the_defaults_with_a_note():
    # a Gent membrane that stiffens has no limit point in pressure: the default table keeps
    # the other quantities and says why the critical pressure is missing; asked for by
    # name, the missing quantity is an error
    sets = ["material.model=gent", "material.jm=97.2", "loads.voltage=1kV"]
    case = dm.load_case("vhb4905", sets)
    res = sensitivities(case, parameters=("shear_modulus",))
    assert "critical_pressure" not in res.quantities
    assert {"f1", "critical_voltage", "apex"} <= set(res.quantities)
    assert any("critical_pressure left out" in n and "no limit point" in n for n in res.notes)
    with pytest.raises(dm.InputError, match="no limit point"):
        sensitivities(case, quantities=("critical_pressure",), parameters=("shear_modulus",))
