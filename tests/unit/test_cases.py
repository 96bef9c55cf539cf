"""Case files in physical units: parsing, units, errors that name the key."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

from demembrane.cases import load_case, preset_names
from demembrane.cli import main
from demembrane.errors import InputError
from demembrane.scaling import EPSILON_0, Scales


def run(*args):
    r = CliRunner().invoke(main, list(args))
    return r.exit_code, r.stdout, r.stderr


def test_presets_load():
    assert {"vhb4905", "vhb4910", "sylgard184", "sylgard186"} <= set(preset_names())
    c = load_case("vhb4905")
    assert c.radius == pytest.approx(0.0254 * 1.75 / 3)  # ring 3.5 in across, λ0 = 3
    assert c.thickness == 0.5e-3 and c.shear_modulus == 25.1e3 and c.electrode_mass_ratio == 4
    assert load_case("vhb4910").thickness == 1.0e-3


def test_unit_round_trips():
    s = Scales(0.0148, 5e-4, 25.1e3, 4.55 * EPSILON_0, 960.0)
    x = np.array([0.0, 0.37, 12.5])
    for to, back in (
        (s.to_pressure, s.from_pressure),
        (s.to_voltage, s.from_voltage),
        (s.to_time, s.from_time),
    ):
        np.testing.assert_allclose(back(to(x)), x, rtol=1e-15)
    np.testing.assert_allclose(s.to_hz(s.to_omega_from_hz(x)), x, rtol=1e-15)
    # the groups themselves, docs/model.md, normalisation
    assert s.pressure == pytest.approx(25.1e3 * 5e-4 / 0.0148)
    assert s.voltage == pytest.approx(5e-4 * np.sqrt(25.1e3 / (4.55 * EPSILON_0)))
    assert s.to_hz(1.0) == pytest.approx(np.sqrt(25.1e3 / 960.0) / 0.0148 / (2 * np.pi))


def test_quantities_in_any_unit_agree():
    a = load_case("vhb4905", ["thickness=0.5 mm", "ring_radius=1.75 in", "pressure=80 Pa"])
    b = load_case("vhb4905", ["thickness=500 um", "ring_radius=44.45 mm", "pressure=0.08 kPa"])
    sa, sb = a.to_setup(), b.to_setup()
    assert sa.membrane == sb.membrane
    la, lb = sa.loads, sb.loads
    # 1e-12: the same quantities written in other units differ by pint's unit factors only
    for key in ("pressure", "voltage", "ac", "omega", "duration"):
        assert getattr(la, key) == pytest.approx(getattr(lb, key), rel=1e-12), key


def test_electrode_mass_per_area(tmp_path):
    """m per mounted area × λ0² / (ρH) is the ratio to the membrane's mass."""
    c = load_case("vhb4905")
    rho_h = c.density * c.thickness
    per_area = 4 * rho_h / c.prestretch**2  # what gives a ratio of 4
    text = tmp_path / "c.toml"
    src = (
        open(_preset_path("vhb4905"))
        .read()
        .replace("electrode_mass_ratio = 4", f'electrode_mass_per_area = "{per_area * 1e3} g/m^2"')
    )
    text.write_text(src)
    assert load_case(str(text)).electrode_mass_ratio == pytest.approx(4.0, rel=1e-12)


def _preset_path(name):
    from importlib import resources

    return resources.files("demembrane.presets").joinpath(f"{name}.toml")


@pytest.mark.parametrize(
    "sets,needle",
    [
        (["thicknes=1 mm"], "did you mean 'thickness'"),
        (["membrane.thickness=1 kg"], "wrong dimension"),
        (["thickness=-1 mm"], "thickness must be > 0"),
        (["prestretch=0.5"], "prestretch must be ≥ 1"),
        (["model=rubber"], "not a built-in model"),
        (["model=gent"], "missing entry material.jm"),
        (["pressure=nan Pa"], "finite"),
        (["undeformed_radius=1 cm"], "exactly one of"),
        (["thickness"], "key=value"),
    ],
)
def test_errors_name_the_key(sets, needle):
    with pytest.raises(InputError, match=needle):
        load_case("vhb4905", sets)


def test_file_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[membrane\nthickness = 1")
    with pytest.raises(InputError, match="malformed TOML"):
        load_case(str(bad))
    unknown = tmp_path / "u.toml"
    unknown.write_text(open(_preset_path("vhb4905")).read() + "\n[lods]\nx = 1\n")
    with pytest.raises(InputError, match="did you mean 'loads'"):
        load_case(str(unknown))
    missing = tmp_path / "m.toml"
    missing.write_text(open(_preset_path("vhb4905")).read().replace('thickness = "0.5 mm"', ""))
    with pytest.raises(InputError, match="missing entry membrane.thickness"):
        load_case(str(missing))
    with pytest.raises(InputError, match="neither a file nor a preset"):
        load_case("vhb49")


def test_case_in_si_equals_normalised_flags():
    code, out, _ = run("modes", "--case", "vhb4905", "--count", "5", "--json")
    assert code == 0
    si = json.loads(out)
    setup = load_case("vhb4905").to_setup()
    code, out, _ = run(
        "modes",
        "--prestretch",
        str(setup.membrane.prestretch),
        "--pressure",
        repr(setup.loads.pressure),
        "--voltage",
        repr(setup.loads.voltage),
        "--electrode-mass",
        str(setup.membrane.electrode_mass),
        "--count",
        "5",
        "--json",
    )
    flags = json.loads(out)
    s = load_case("vhb4905").scales
    # the same normalised problem: ω in rad/s is the normalised ω times √(μ/ρ)/A exactly
    np.testing.assert_array_equal(si["modes"]["omega"], np.array(flags["modes"]["omega"]) * s.omega)
    assert si["units"]["frequency_hz"] == "Hz" and si["units"]["pressure"] == "Pa"
    np.testing.assert_allclose(
        si["modes"]["frequency_hz"], s.to_hz(np.array(flags["modes"]["omega"])), rtol=1e-14
    )
    assert si["apex_height"] == pytest.approx(flags["apex_height"] * s.length, rel=1e-14)


def test_case_cli_errors():
    code, _, err = run("modes", "--case", "vhb4905", "--pressure", "0.1")
    assert code == 2 and "give a unit" in err  # a bare number is normalised: not with a case
    code, _, err = run("modes", "--set", "thickness=1 mm")
    assert code == 2 and "--set needs --case" in err
    code, _, err = run("modes", "--case", "vhb4905", "--set", "thickness=1 s")
    assert code == 2 and "membrane.thickness" in err and len(err.strip().splitlines()) == 1


def test_every_command_takes_a_case():
    for args in (
        ["equilibrium", "--json"],
        ["critical", "--json"],
        ["tune", "--json"],
        ["path", "--steps", "3", "--json"],
        ["respond", "--set", "duration=0.05 s", "--json"],
        [
            "sweep",
            "--frequency",
            "20,30",
            "--set",
            "duration=0.05 s",
            "--workers",
            "1",
            "--json",
            "--quiet",
        ],
        ["critical-curve", "--points", "4", "--json"],
    ):
        code, out, err = run(args[0], "--case", "vhb4905", *args[1:])
        assert code == 0, (args, err)
        assert "units" in json.loads(out), args


def test_to_setup_of_a_viscoelastic_damped_case():
    """`to_setup` normalises every section itself: loads by the case's scales, the branches
    by μ and A√(ρ/μ), the material the equilibrium network's (docs/model.md)."""
    from demembrane.materials import material_by_name
    from demembrane.membrane import Damping, MeshSpec
    from demembrane.membrane.dissipation import VHB_WANG_2016

    c = load_case(
        "vhb4905", ["viscoelastic.preset=vhb-wang2016", "damping.ratio=0.05", "damping.mode=2"]
    )
    setup, s = c.to_setup("dynamics"), c.scales
    assert setup.membrane.mesh == MeshSpec.named("dynamics")
    assert setup.membrane.material == material_by_name("arruda-boyce:stretch_limit=5.99")
    assert (setup.membrane.prestretch, setup.membrane.electrode_mass) == (3.0, 4.0)
    assert setup.damping == Damping(0.05, 2, "stiffness")
    # exact: the same arithmetic as the named conversions of `Scales`
    ve, branches = setup.viscoelastic, VHB_WANG_2016["branches"]
    assert ve.equilibrium_factor == 15.36e3 / 25.1e3
    assert ve.moduli == tuple(g / 25.1e3 for g, _ in branches)
    assert ve.times == tuple(t / s.time for _, t in branches)
    loads = setup.loads
    assert (loads.pressure, loads.voltage, loads.ac) == (80 / s.pressure, 0.0, 1500 / s.voltage)
    assert loads.omega == 2 * np.pi * 29.0 / s.omega and loads.duration == 0.5 / s.time
    assert setup.breakdown_field is None
    assert load_case("vhb4905").to_setup().viscoelastic is None


@pytest.mark.parametrize(
    "setting", ["loads.pressure=1,000 Pa", "thickness=1,5 mm", "prestretch=2,3,4"]
)
def test_a_comma_inside_a_quantity_is_refused_not_misread(setting):
    # issue 16: "1,5 mm" once ran as 15 mm and "prestretch=2,3,4" as 234
    with pytest.raises(InputError, match="comma is not accepted"):
        load_case("vhb4905", [setting])
