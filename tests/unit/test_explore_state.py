"""The explorer's state without a browser: controls → case → snapshot, the TOML export,
the units switch, the address check and the 3D projection (issue 20)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from demembrane.cli import main
from demembrane.errors import InputError
from demembrane.explore import surface
from demembrane.explore.controls import BY_KEY, Explorer
from demembrane.explore.figures import Units
from demembrane.explore.server import check_address, is_loopback
from demembrane.explore.snapshot import take
from demembrane.explore.units_switch import from_shown, shown_control

pytestmark = pytest.mark.xdist_group("explore_state")


def _cli_f1(*args) -> float:
    out = CliRunner().invoke(main, ["modes", *args, "--json"])
    assert out.exit_code == 0, out.output
    return json.loads(out.output)["modes"]["frequency_hz"][0]


def test_the_preset_values_are_shown_in_display_units():
    e = Explorer.from_case("vhb4905")
    assert e.values["ring_radius"] == 44.45  # 1.75 in, rounded to 10 digits for display
    assert e.values["shear_modulus"] == 25.1  # kPa
    assert e.values["thickness"] == 0.5  # mm
    assert e.values["pressure"] == 80.0
    assert e.values["breakdown_field"] is None


def test_f1_is_the_first_row_of_modes_json():
    e = Explorer.from_case("vhb4905")
    e.set("prestretch", 3.4)
    e.set("pressure", 150.0)
    shot = take(e)
    assert shot.ok, shot.error
    cli = _cli_f1("--case", "vhb4905", "--set", "prestretch=3.4", "--set", "pressure=150 Pa")
    # the page's ring radius is 44.45 mm exactly, the preset's 1.75 in differs by 1e-16
    assert shot.f1_hz == pytest.approx(cli, rel=1e-10)
    assert f"{shot.f1_hz:.4f}" == f"{cli:.4f}"


def test_the_exported_toml_reproduces_the_state(tmp_path):
    pytest.importorskip("tomli_w")
    e = Explorer.from_case("vhb4905")
    e.set("prestretch", 2.7)
    e.set("voltage", 1200.0)
    e.set("electrode_mass_ratio", 2.5)
    e.set_model("gent")
    e.set("model_parameter", 80.0)
    path = tmp_path / "state.toml"
    path.write_text(e.to_toml())
    shot = take(e)
    assert shot.ok, shot.error
    # the same entries are read back from the file: equal to the last bit
    assert _cli_f1("--case", str(path)) == pytest.approx(shot.f1_hz, rel=1e-13)


def test_an_infeasible_pressure_names_the_critical_pressure_at_its_control():
    e = Explorer.from_case("vhb4905")
    e.set("pressure", 700.0)
    shot = take(e)
    assert not shot.ok and shot.f1_hz is None
    assert shot.error_control == "pressure"
    assert "critical pressure 564.617 Pa" in shot.error
    e.set("pressure", 80.0)
    assert take(e).ok  # the explorer answers again


def test_a_voltage_past_the_flat_loss_of_tension_is_the_voltage_control_error():
    e = Explorer.from_case("vhb4905")
    e.set("voltage", 9000.0)
    shot = take(e)
    assert shot.error_control == "voltage"
    assert "loses tension at 4157.26 V" in shot.error


@pytest.mark.parametrize(
    "key, value, words",
    [
        ("prestretch", 0.5, "membrane.prestretch must be ≥ 1"),
        ("thickness", -1.0, "membrane.thickness must be > 0"),
        ("relative_permittivity", 0.5, "relative_permittivity must be ≥ 1"),
    ],
)
def test_an_out_of_range_value_is_refused_at_its_control(key, value, words):
    e = Explorer.from_case("vhb4905")
    e.set(key, value)
    shot = take(e)
    assert not shot.ok
    assert shot.error_control == key
    assert words in shot.error


def test_a_model_parameter_out_of_range_is_refused_at_its_control():
    e = Explorer.from_case("vhb4905")
    e.set_model("gent")
    assert e.values["model_parameter"] == 100.0
    e.set("model_parameter", -3.0)
    shot = take(e)
    assert shot.error_control == "model_parameter" and "jm" in shot.error


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), "1e3; import os", None])
def test_a_value_that_is_not_a_finite_number_is_refused(bad):
    e = Explorer.from_case("vhb4905")
    with pytest.raises(InputError, match="pressure"):
        e.set("pressure", bad)


def test_the_breakdown_field_zero_means_none_and_a_value_is_drawn():
    e = Explorer.from_case("vhb4905")
    e.set("breakdown_field", 0.0)
    assert "breakdown_field" not in e.entries()["membrane"]
    e.set("breakdown_field", 30.0)
    assert e.case().breakdown_field == pytest.approx(30e6)


def test_the_units_switch_round_trips_the_loads():
    e = Explorer.from_case("vhb4905")
    s = e.case().scales
    units = Units(True)
    for key, value in (("pressure", 80.0), ("voltage", 2000.0), ("frequency", 29.0)):
        label, shown = shown_control(BY_KEY[key], value, units, s)
        assert label != BY_KEY[key].label
        # shown to 6 significant digits: back to SI within half a unit of the 6th digit
        assert from_shown(key, shown, units, s) == pytest.approx(value, rel=5e-6)
    # P = pA/(μH) of the preset's 80 Pa (docs/model.md)
    _, shown = shown_control(BY_KEY["pressure"], 80.0, units, s)
    assert shown == pytest.approx(80.0 * s.radius / (s.shear_modulus * s.thickness), rel=5e-6)


def test_only_loopback_is_served_without_allow_remote():
    for host in ("127.0.0.1", "localhost", "127.0.0.2"):
        assert is_loopback(host)
        check_address(host, 5006, False)
    for host in ("::1", "::"):  # Bokeh's origin check cannot take IPv6: refused, one line
        with pytest.raises(InputError, match="IPv6"):
            check_address(host, 5006, True)
    for host in ("0.0.0.0", "192.168.1.4", "example.org"):
        assert not is_loopback(host)
        with pytest.raises(InputError, match="--allow-remote"):
            check_address(host, 5006, False)
    check_address("0.0.0.0", 5006, True)
    with pytest.raises(InputError, match="--port"):
        check_address("127.0.0.1", 70000, False)


def test_the_3d_view_draws_far_quadrilaterals_first():
    shot = take(Explorer.from_case("vhb4905"))
    data = surface.equilibrium_patches(shot.eq)
    assert len(data["xs"]) == len(data["ys"]) == len(data["value"]) > 100
    # the value of the equilibrium view is the area stretch λ1λ2, ≥ λ0² = 9 (inflated)
    assert np.min(data["value"]) >= 9.0 - 1e-9
    depth = np.asarray(data["depth"])
    assert np.all(np.diff(depth) <= 0)  # the painter's order: far (large depth) first
    assert depth[0] > depth[-1]  # a real projection, not a flat copy
    mode = surface.mode_patches(shot.spectrum, 0, 1.0)
    assert not np.allclose(mode["ys"], data["ys"])  # the mode displaces the surface


def test_a_background_result_carries_its_warnings_flags_and_notes():
    """A partly failed job is not shown as a plain success (issue 20; 'a wrong answer
    with exit status 0')."""
    pytest.importorskip("panel")
    from demembrane.explore.background import caveats

    class Job:
        warnings = ["warning: 2 of 25 frequencies found no steady state"]
        result = {
            "flags": ["tension lost"],
            "notes": ["coarse mesh"],
            "pressure": {"schema": "demembrane/1", "flags": ["tension lost"], "notes": []},
        }

    assert caveats(Job()) == [
        "warning: 2 of 25 frequencies found no steady state",
        "flag: tension lost",
        "note: coarse mesh",
    ]  # once each, in order
