"""The CLI's one Setup builder (cli.inputs) and its one place of error messages (cli.messages)."""

import click
import pytest
from click.testing import CliRunner

from demembrane.cases import load_case
from demembrane.cli import main
from demembrane.cli.inputs import Inputs
from demembrane.cli.messages import mark, restate
from demembrane.errors import InputError, NoEquilibriumError
from demembrane.materials import gent
from demembrane.membrane import Damping, MeshSpec


def test_setup_from_the_flags():
    flags = {
        "prestretch": 2.5,
        "material": "gent:jm=50",
        "electrode_mass": 0.5,
        "elements": 7,
        "order": None,
        "pressure": 0.1,
        "voltage": 0.02,
        "ac": 0.01,
        "omega": 2.0,
        "duration": 30.0,
        "damping_ratio": 0.05,
        "damping_mode": 2,
        "damping_kind": "mass",
    }
    setup = Inputs("dynamics", None, flags).setup()
    spec = setup.membrane
    assert (spec.prestretch, spec.electrode_mass) == (2.5, 0.5)
    assert spec.material.name == gent(50.0).name
    # --elements refines the dynamics preset; its order and quadrature rule stay
    assert spec.mesh == MeshSpec.named("dynamics").refined(elements=7)
    loads = setup.loads
    assert (loads.pressure, loads.voltage, loads.ac, loads.omega, loads.duration) == (
        0.1,
        0.02,
        0.01,
        2.0,
        30.0,
    )
    assert setup.damping == Damping(0.05, 2, "mass")
    assert setup.viscoelastic is None and setup.breakdown_field is None


def test_setup_from_a_case_is_the_cases_own():
    case = load_case("vhb4910", ["damping.ratio=0.02"])
    keys = ("prestretch", "pressure", "voltage", "ac", "duration", "material", "electrode_mass")
    given = Inputs("dynamics", case, {"elements": 6, "damping_ratio": None}, keys + ("omega",))
    own = case.to_setup(MeshSpec.named("dynamics").refined(elements=6))
    setup = given.setup()
    assert setup.membrane.mesh == own.membrane.mesh
    assert setup.membrane.prestretch == own.membrane.prestretch
    assert setup.membrane.electrode_mass == own.membrane.electrode_mass
    assert setup.loads == own.loads  # bitwise: the case's normalised loads, not recomputed
    assert setup.damping == own.damping == Damping(0.02, 1, "stiffness")
    assert setup.breakdown_field == own.breakdown_field


def test_a_flag_the_case_does_not_give_comes_from_the_flags():
    case = load_case("vhb4910")
    given = Inputs("static", case, {"voltage": 0.3}, ("prestretch", "material"))
    assert given.value("voltage") == 0.3  # not a case key of this command
    assert given.value("prestretch") == 3.0  # the case's
    assert given.value("electrode_mass") == 0.0  # no such flag: the default


def test_parameter_is_restated_as_its_flag():
    exc = InputError("step_size must be > 0, got -1", parameter="step_size")
    assert restate(exc) == "--step-size must be > 0, got -1"
    # the option names of the command take precedence over the default flag
    exc = mark(InputError("omegas must be > 0", parameter="omegas"), {"omegas": "--frequency"})
    assert restate(exc) == "--frequency must be > 0"
    # a flag already in the message is left alone
    assert restate(InputError("--elements must be ≥ 1", parameter="elements")) == (
        "--elements must be ≥ 1"
    )


def test_loads_of_an_error_are_restated_in_the_cases_units():
    case = load_case("vhb4910")
    exc = NoEquilibriumError("beyond", pressure=1.0, critical_pressure=0.5)
    text = restate(mark(exc, case=case))
    # 1 unit of P is μH/A = 25.1 kPa · 1 mm / (1.75 in / 3) = 1694.04 Pa (6 digits shown)
    assert text == (
        "case vhb4910: no stable equilibrium at pressure 1694.04 Pa; "
        "critical pressure 847.019 Pa [normalised: beyond]"
    )


def test_cli_names_the_flag_of_a_library_parameter():
    res = CliRunner().invoke(main, ["equilibrium", "--pressure", "-1"])
    assert res.exit_code == 2
    assert res.output.startswith("demembrane: error: --pressure must be ≥ 0")


def test_damping_mode_alone_is_refused():
    given = Inputs("dynamics", None, {"damping_ratio": None})

    @click.command()
    @click.option("--damping-mode", type=int, default=1)
    def cmd(damping_mode):
        given.damping()

    res = CliRunner().invoke(cmd, ["--damping-mode", "2"])
    assert res.exit_code == 2 and "--damping-mode needs --damping-ratio" in res.output
    assert Inputs("dynamics", None, {"damping_ratio": None}).damping() is None


@pytest.mark.parametrize("command", ["equilibrium", "modes", "critical", "path"])
def test_case_refuses_a_bare_load_and_the_material(command):
    """With a case a load flag overrides the case but needs a unit (a bare 80 is not 80 Pa),
    and --material is the case's (--set changes it)."""
    res = CliRunner().invoke(main, [command, "--case", "vhb4910", "--pressure", "80"])
    assert res.exit_code == 2 and "--pressure 80: give a unit (e.g. '80 Pa')" in res.output
    res = CliRunner().invoke(main, [command, "--case", "vhb4910", "--material", "gent:jm=9"])
    assert res.exit_code == 2
    assert "--material cannot be combined with --case; use --set material.model" in res.output
