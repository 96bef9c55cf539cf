"""Load flags with units (issue 16): `cli.quantities` and the scale flags' case."""

import math

import numpy as np
import pytest

from demembrane.cases import load_case
from demembrane.cli.quantities import has_unit, normalised, normalised_values
from demembrane.cli.scale_flags import case_from_flags
from demembrane.errors import InputError

S = load_case("vhb4905").scales
VHB = {
    "modulus": "25.1kPa",
    "thickness": "0.5mm",
    "ring_radius": "1.75 in",
    "density": "960kg/m3",
    "permittivity": "4.55",
}


@pytest.mark.parametrize(
    "text,unit", [("0.1", False), ("-2e-3", False), (".5", False), ("80 Pa", True),
                  ("80Pa", True), ("2kV", True), ("1.75 in", True)],
)  # fmt: skip
def test_has_unit(text, unit):
    assert has_unit(text) is unit


def test_quantities_divide_by_the_scales_exactly():
    # the same arithmetic as a case's loads (Case.to_setup): value / scale
    assert normalised("pressure", "80 Pa", "pressure", S) == 80 / S.pressure
    assert normalised("voltage", "2kV", "voltage", S) == pytest.approx(2000 / S.voltage, 1e-15)
    assert normalised("duration", "0.5 s", "time", S) == pytest.approx(0.5 / S.time, 1e-15)
    assert normalised("volume", "10 ml", "volume", S) == pytest.approx(1e-5 / S.volume, 1e-15)


def test_a_frequency_in_hz_and_an_angular_one_in_rad_s():
    """pint counts the radian as 1, so rad/s and Hz would convert 1:1; the flag tells
    them apart by the unit written (50 Hz is 2π·50 rad/s)."""
    w_hz = normalised("omega", "50 Hz", "omega", S)
    assert w_hz == pytest.approx(2 * math.pi * 50 / S.omega, rel=1e-15)
    assert normalised("omega", "314.159 rad/s", "omega", S) == pytest.approx(314.159 / S.omega)
    assert normalised("omega", "0.05 kHz", "omega", S) == pytest.approx(w_hz, rel=1e-14)
    assert normalised("frequency", "50", "frequency", S) == pytest.approx(w_hz, rel=1e-15)
    with pytest.raises(InputError, match="Hz or an angular frequency in rad/s"):
        normalised("omega", "314 1/s", "omega", S)


@pytest.mark.parametrize(
    "flag,text,kind,needle",
    [
        ("pressure", "80 m", "pressure", "expected Pa (a pressure)"),
        ("omega", "5 kV", "omega", "a frequency"),
        ("voltage", "3 Pa", "voltage", "expected V (a voltage)"),
        ("pressure", "1,000 Pa", "pressure", "comma"),
        ("pressure", "80", "pressure", "give a unit (e.g. '80 Pa')"),
        ("pressure", "abc", "pressure", "cannot read"),
    ],
)
def test_misreadings_are_refused_naming_the_flag(flag, text, kind, needle):
    with pytest.raises(InputError) as exc:
        normalised(flag, text, kind, S)
    assert needle in str(exc.value) and f"--{flag}" in str(exc.value)


def test_zero_and_bare_numbers():
    assert normalised("pressure", "0", "pressure", S) == 0.0  # 0 is 0 in every unit
    assert normalised("pressure", "0.1", "pressure", None) == 0.1  # normalised run
    with pytest.raises(InputError, match="needs the membrane's scales"):
        normalised("pressure", "80 Pa", "pressure", None)
    with pytest.raises(InputError, match="--frequency is in Hz and needs"):
        normalised("frequency", "20", "frequency", None)


def test_lists_and_ranges_take_a_unit_on_every_value():
    got = normalised_values("frequency", "20Hz:80Hz:61", "omega", S)
    want = np.linspace(2 * math.pi * 20 / S.omega, 2 * math.pi * 80 / S.omega, 61)
    np.testing.assert_allclose(got, want, rtol=1e-14)
    assert normalised_values("voltage", "0:2kV:5", "voltage", S)[-1] == pytest.approx(
        2000 / S.voltage
    )
    got = normalised_values("voltage", "1kV,2kV", "voltage", S)
    assert got == pytest.approx([1000 / S.voltage, 2000 / S.voltage])
    with pytest.raises(InputError, match="the unit on every value"):
        normalised_values("frequency", "20:80Hz:61", "omega", S)
    with pytest.raises(InputError, match="stop must exceed start"):
        normalised_values("omega", "80Hz:20Hz:3", "omega", S)


def test_scale_flags_make_the_presets_case():
    case = case_from_flags(VHB, "3", "neo-hookean", "4")
    ref = load_case("vhb4905")
    assert case.scales == ref.scales  # the same floats: the same builder
    assert case.electrode_mass_ratio == 4 and case.name == "command line"
    radius = dict(VHB, radius=f"{ref.radius!r} m")  # A = 1.75 in / 3, as the preset has it
    del radius["ring_radius"]
    assert case_from_flags(radius, "3", None, None).scales == ref.scales
    eps = dict(VHB, permittivity=f"{4.55 * 8.8541878128e-12!r} F/m")
    assert case_from_flags(eps, "3", None, None).relative_permittivity == pytest.approx(4.55)
    per_area = case_from_flags(VHB, "3", "gent:jm=97.2", "20 g/m^2")
    # per area of the mounted membrane, as a case's electrode_mass_per_area: × λ0²
    assert per_area.electrode_mass_ratio == pytest.approx(0.02 * 9 / (960 * 5e-4), rel=1e-14)
    assert per_area.model == "gent" and per_area.model_parameter == 97.2


@pytest.mark.parametrize(
    "change,needle",
    [
        ({"density": None}, "missing --density"),
        ({"radius": "1 cm"}, "give one of --radius"),
        ({"thickness": "-1 mm"}, "--thickness"),
        ({"modulus": "25 m"}, "material.shear_modulus"),
    ],
)
def test_scale_flag_errors(change, needle):
    flags = {k: v for k, v in (VHB | change).items() if v is not None}
    with pytest.raises(InputError) as exc:
        case_from_flags(flags, "3", None, None)
    text = str(exc.value).replace("--modulus", "material.shear_modulus")
    assert needle in text, exc.value


def test_a_prestretch_list_needs_the_undeformed_radius():
    with pytest.raises(InputError, match="give --radius"):
        case_from_flags(VHB, "2,3", None, None)
    flags = dict(VHB, radius="1 cm")
    del flags["ring_radius"]
    assert case_from_flags(flags, "2,3", None, None).radius == pytest.approx(0.01)


def test_fit_reads_the_csv_demembrane_writes(tmp_path):
    """fit reads its own --out .csv (voltage_dc [V] and the tool's other columns passed
    over), and still refuses a column it does not know (a misspelt voltage never goes
    silently missing)."""
    from demembrane.cases.measurements import read_pv_csv

    path = tmp_path / "own.csv"
    path.write_text(
        "point,volume [m^3],pressure [Pa],voltage_dc [V],fitted_pressure [Pa],flags\n"
        "1,1e-05,100,500,101,\n2,2e-05,150,500,149,\n"
    )
    data = read_pv_csv(path)
    np.testing.assert_array_equal(data.voltage, [500.0, 500.0])
    np.testing.assert_array_equal(data.volume, [1e-05, 2e-05])
    path.write_text("volume [ml],pressure [Pa],votlage [kV]\n10,100,1\n")
    with pytest.raises(InputError, match="unknown column 'votlage"):
        read_pv_csv(path)
    path.write_text("volume [normalised: A^3],pressure [normalised: mu*H/A]\n1,0.1\n")
    with pytest.raises(InputError):  # a normalised table is not measured data
        read_pv_csv(path)


@pytest.mark.parametrize(
    "text",
    # pint alone reads these as 0 V, 160 Pa, 80 Pa, 1 Pa, 81 Pa, 80 Pa, 80 Pa, 5 mm
    ["1.5.0 kV", "2'000 V", "80 Pa 2", "1 80 Pa", "Pa", "80 Pa + 1 Pa", "160 Pa/2",
     "80 Pa # x", "1 5 mm", "８０ Pa"],
)  # fmt: skip
def test_one_number_and_a_unit_or_nothing(text):
    from demembrane.cases.quantities import quantity

    with pytest.raises(InputError, match="cannot read"):
        quantity("--pressure", text, "a pressure", "Pa")


@pytest.mark.parametrize(
    "text,unit,value",
    [("10 psi", "Pa", 68947.57293168364), ("1 N/m²", "Pa", 1.0), ("960 kg m^-3", "kg/m^3", 960),
     ("3 kg/(m*s^2)", "Pa", 3.0), ("1.5 µm", "m", 1.5e-6), ("−80 Pa", "Pa", -80.0)],
)  # fmt: skip
def test_engineering_units_are_read(text, unit, value):
    from demembrane.cases.quantities import quantity

    assert quantity("x", text, "", unit) == pytest.approx(value, rel=1e-14)


def test_a_negative_quantity_is_refused_as_written():
    # the Unicode minus is a minus: refused in the user's own words, not as -0.0944 P
    with pytest.raises(InputError, match="--pressure must be ≥ 0, got '−80 Pa'"):
        normalised("pressure", "−80 Pa", "pressure", S)


def test_a_relative_permittivity_below_one_is_refused():
    with pytest.raises(InputError, match="--permittivity must be ≥ 1"):
        case_from_flags(dict(VHB, permittivity="4.03e-11"), "3", None, None)


def test_periodic_max_amplitude_is_a_length():
    """--max-amplitude takes a length with a case; its default (1, normalised) still
    holds with a case (it was refused as a bare number once)."""
    import json

    from click.testing import CliRunner

    from demembrane.cli import main

    args = ["periodic", "--case", "vhb4905", "--omega", "29 Hz", "--elements", "3"]
    args += ["--order", "4", "--json"]
    for extra in ([], ["--max-amplitude", "5 mm"]):
        res = CliRunner().invoke(main, [*args, *extra])
        assert res.exit_code == 0, res.output
        assert json.loads(res.stdout)["units"]["amplitude"] == "m"
    res = CliRunner().invoke(main, [*args, "--max-amplitude", "5"])
    assert res.exit_code == 2 and "give a unit" in res.output


def test_a_library_refusal_of_a_case_names_its_loads_in_si():
    from click.testing import CliRunner

    from demembrane.cli import main

    res = CliRunner().invoke(main, ["snap-through", "--case", "vhb4905", "--voltage", "1kV"])
    assert res.exit_code == 2 and "voltage 1000 V" in res.output
    assert "voltage=0.08" not in res.output  # not the normalised φ
