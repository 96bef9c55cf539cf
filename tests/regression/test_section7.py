"""§7 of the paper: VHB 4905 frequencies, the Φdc = 0 response, and material fitting."""

import numpy as np
import pytest

import demembrane as dm
from demembrane.analyses.fitting import PVData, fit_pv, model_pressure
from demembrane.analyses.response import respond
from demembrane.cases import load_case
from demembrane.cases.measurements import write_pv_csv

#: §7: "our theoretical results of natural frequencies are 58.7 Hz, 135.1 Hz, 211.9 Hz for
#: the 1st, 3th, and 5th out-of plane oscillation" (VHB 4905, p = 80 Pa, electrodes 4×).
PAPER_HZ = {1: 58.7, 3: 135.1, 5: 211.9}


def test_vhb4905_frequencies_within_one_percent():
    c = load_case("vhb4905")
    setup = c.to_setup()
    eq = dm.solve_equilibrium(setup.membrane.build(), setup.loads.pressure, setup.loads.voltage)
    md = dm.natural_modes(eq, count=5)
    f = c.scales.to_hz(md.omega)
    for mode, ref in PAPER_HZ.items():
        # 1%: the tolerance; the paper gives no density (960 kg/m³ assumed)
        assert f[mode - 1] == pytest.approx(ref, rel=0.01)
        assert md.kind[mode - 1] == "out-of-plane"


def test_electrode_mass_lowers_frequencies_as_one_over_sqrt():
    """Statics ignore the electrode mass, so every ω scales as 1/√(1 + mₑ) exactly."""
    c = load_case("vhb4905")
    pressure = c.to_setup().loads.pressure
    w = []
    for me in (0.0, 4.0):
        eq = dm.solve_equilibrium(dm.Membrane(3.0, electrode_mass=me), pressure, 0.0)
        w.append(dm.natural_modes(eq, count=5).omega)
    np.testing.assert_allclose(w[1], w[0] / np.sqrt(5.0), rtol=1e-10)


def test_zero_dc_response_at_29_hz_is_at_58_hz():
    c = load_case("vhb4905")
    setup = c.to_setup("dynamics")
    om = float(c.scales.to_omega_from_hz(29.0))
    r = respond(
        setup.membrane.build(),
        setup.loads.pressure,
        0.0,
        setup.loads.ac,
        om,
        float(c.scales.to_time(1.0)),
    )
    f = float(c.scales.to_hz(r.dominant_omega))
    assert f == pytest.approx(58.0, rel=0.03)  # 1 s of record resolves ±1 Hz
    assert r.response == "harmonic"  # relative to the actual excitation at 2 × 29 Hz


def test_fit_recovers_shear_modulus_from_noisy_synthetic_data():
    c = load_case("vhb4910")
    rng = np.random.default_rng(2010)
    v = np.linspace(10e-6, 120e-6, 24)
    volt = np.zeros_like(v)
    p = model_pressure(c, v, volt)
    data = PVData(v, p * (1 + 0.02 * rng.standard_normal(v.size)), volt)
    res = fit_pv(c.with_values(shear_modulus=18e3), data)
    assert res.values[0] == pytest.approx(25.1e3, rel=0.01)
    assert res.ci95[0] < 0.02 * 25.1e3
    assert 0.005 < res.average_error < 0.03  # the 2% noise shows as the average error


def test_fit_two_parameters_with_voltage_data():
    c = load_case("vhb4910")
    rng = np.random.default_rng(7)
    v = np.tile(np.linspace(10e-6, 60e-6, 10), 3)
    volt = np.repeat([0.0, 2e3, 4e3], 10)
    p = model_pressure(c, v, volt)
    data = PVData(v, p * (1 + 0.01 * rng.standard_normal(v.size)), volt)
    res = fit_pv(
        c.with_values(shear_modulus=20e3, relative_permittivity=3.5),
        data,
        fit=["shear_modulus", "relative_permittivity"],
    )
    assert res.values[0] == pytest.approx(25.1e3, rel=0.01)
    assert res.values[1] == pytest.approx(4.55, rel=0.05)  # weaker: φ² only shifts p a little


def test_fit_cli(tmp_path):
    import json

    from click.testing import CliRunner

    from demembrane.cli import main

    c = load_case("vhb4910")
    v = np.linspace(10e-6, 80e-6, 10)
    write_pv_csv(PVData(v, model_pressure(c, v, np.zeros(10)), np.zeros(10)), tmp_path / "pv.csv")
    r = CliRunner().invoke(
        main,
        [
            "fit",
            str(tmp_path / "pv.csv"),
            "--case",
            "vhb4910",
            "--set",
            "shear_modulus=20 kPa",
            "--plot",
            str(tmp_path / "fit.png"),
            "--json",
        ],
    )
    assert r.exit_code == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["shear_modulus"] == pytest.approx(25.1e3, rel=1e-4)
    assert d["shear_modulus_low"] < d["shear_modulus"] < d["shear_modulus_high"]
    assert d["units"]["shear_modulus"] == "Pa" and d["average_error"] < 1e-4
    assert d["data"]["fitted_pressure"] == pytest.approx(d["data"]["pressure"], rel=1e-4)
    assert (tmp_path / "fit.png").stat().st_size > 10_000
    bad = tmp_path / "bad.csv"
    bad.write_text("volume,pressure\n1,2\n")
    r = CliRunner().invoke(main, ["fit", str(bad), "--case", "vhb4910"])
    assert r.exit_code == 2 and "unit in brackets" in r.stderr
