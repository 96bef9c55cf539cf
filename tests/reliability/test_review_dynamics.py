"""Review findings of issue 13 on the dynamics: runs too short for an amplitude or a
dominant frequency, messages of --case runs in the case's keys and units, case damping
modes, --modes of stability-chart, Ω of periodic beyond the mesh, and no -0 in tables."""

import json
import math
import re

import pytest

from demembrane import InputError
from demembrane.analyses.response import MIN_MEASURED_PERIODS, dynamic_membrane, respond
from demembrane.analyses.spectrum import SPECTRUM_PERIODS

from ._cli import one_line_error, run

CASE_BODY = """[membrane]
ring_radius = "1.75 in"
thickness = "0.5 mm"
prestretch = 3
density = "960 kg/m^3"
electrode_mass_ratio = 4
[material]
model = "neo-hookean"
shear_modulus = "25.1 kPa"
relative_permittivity = 4.55
[loads]
pressure = "80 Pa"
voltage = "0 kV"
ac_voltage = "1.5 kV"
frequency = "29 Hz"
duration = "0.5 s"
"""

SMALL = ["--elements", "2", "--order", "2"]  # 7 unknowns: messages, not accuracy


# -- 1. too short for an amplitude: refused; too short for the spectrum: flagged ----------


@pytest.mark.parametrize("duration", ["1e-300", "0.1", "0.6"])
@pytest.mark.parametrize("command", ["respond", "sweep"])
def test_a_run_shorter_than_an_excitation_period_is_refused(command, duration):
    # Ω = 5, Φdc = 0: the excitation period is π/5 = 0.628; every duration is below it
    extra = ["--quiet", "--workers", "1"] if command == "sweep" else []
    rc, _, err = run(command, "--omega", "5", "--ac", "0.05", "--duration", duration, *extra)
    one_line_error(rc, err, 2, "--duration", "0.628319")


@pytest.mark.parametrize("settle, ok", [("0.3", True), ("0.5", False)])
def test_the_measured_part_after_settle_must_hold_an_excitation_period(settle, ok):
    # duration 1, T_e = 0.628: settle 0.3 leaves 0.7 (enough), 0.5 leaves 0.5 (not)
    rc, out, err = run(
        "respond", "--omega", "5", "--ac", "0.05", "--duration", "1", "--settle", settle,
        "--pressure", "0.05", "--json",
    )  # fmt: skip
    if ok:
        assert rc == 0, err
    else:
        one_line_error(rc, err, 2, "--duration", "--settle", "0.628319")


@pytest.mark.parametrize("duration, flagged", [(1.0, True), (8.0, True), (40.0, False)])
def test_a_run_too_short_for_the_spectrum_is_flagged_in_every_output(tmp_path, duration, flagged):
    # ω_low = min(Ω_exc/2, ω1) = min(5, ω1 ≈ 2.4): 4 periods need about 10.5 time units
    args = ["--omega", "5", "--ac", "0.05", "--pressure", "0.05", "--duration", f"{duration:g}"]
    rc, out, err = run("respond", *args, "--json")
    assert rc == 0, err
    has = any("dominant frequency not resolved" in f for f in json.loads(out)["flags"])
    assert has == flagged
    rc, out, err = run("respond", *args)
    assert rc == 0 and ("dominant frequency not resolved" in err) == flagged
    path = tmp_path / "r.json"
    rc, _, err = run("respond", *args, "--out", str(path))
    assert rc == 0 and (
        any("dominant frequency not resolved" in f for f in json.loads(path.read_text())["flags"])
        == flagged
    )
    rc, out, err = run("sweep", *args, "--quiet", "--workers", "1", "--json")
    assert rc == 0 and (
        any("dominant frequency not resolved" in f for f in json.loads(out)["points"]["flags"][0])
        == flagged
    )


def test_the_library_refuses_and_flags_by_the_same_rule():
    m = dynamic_membrane(3.0, elements=2, order=2)
    te = math.pi / 5.0  # Φdc = 0: the excitation is 2Ω
    with pytest.raises(InputError, match="duration must be at least"):
        respond(m, 0.05, 0.0, 0.05, 5.0, 0.99 * MIN_MEASURED_PERIODS * te)
    r = respond(m, 0.05, 0.0, 0.05, 5.0, 1.01 * MIN_MEASURED_PERIODS * te)
    assert any("not resolved" in f for f in r.flags) and r.amplitude > 0
    assert SPECTRUM_PERIODS >= 2  # the flag asks for more than the refusal


# -- 2. with --case: the case's keys and SI units ------------------------------------------


@pytest.mark.parametrize(
    "args, words",
    [
        (["respond", "--set", "duration=1e-30 s"], ["loads.duration", "0.0172414 s", "1e-30 s"]),
        (["respond", "--set", "duration=1e6 s"], ["loads.duration", "1e+06 s", "time steps"]),
        (
            ["sweep", "--frequency", "10:20:2", "--set", "duration=1e-30 s", "--quiet"],
            ["loads.duration", "0.05 s"],
        ),
        (
            ["sweep", "--frequency", "10:20:2", "--set", "duration=1e6 s", "--quiet"],
            ["loads.duration", "--frequency"],
        ),
        (["respond", "--settle", "0.49 s"], ["loads.duration", "--settle", "0.49 s"]),
        (["respond", "--settle", "0.49"], ["--settle", "0.49 s", "a unit"]),
        (["periodic", "--frequency", "1e9"], ["--frequency", "Hz", "1e+09 Hz"]),
    ],
)
def test_case_messages_name_the_case_keys_in_si(args, words):
    rc, _, err = run(args[0], "--case", "vhb4905", *args[1:])
    # no normalised option (refused with --case) and no normalised number of the duration
    one_line_error(rc, err, 2, *words, absent=["--duration", "--omega", "3.45105e+08"])


# -- 3. case damping: an integer mode, named as the case's key, one range -------------------


@pytest.mark.parametrize(
    "mode, words",
    [
        ("2.7", ["damping.mode", "integer", "2.7"]),
        ("0", ["damping.mode", "≥ 1"]),
        ("1e30", ["damping.mode", "1…7"]),
        ("1000", ["damping.mode", "1…7"]),
    ],
)
@pytest.mark.parametrize(
    "command",
    [["respond"], ["sweep", "--frequency", "20:30:2", "--quiet", "--workers", "1"],
     ["periodic", "--frequency", "29"]],
)  # fmt: skip
def test_case_damping_mode(tmp_path, command, mode, words):
    case = tmp_path / "c.toml"
    case.write_text(CASE_BODY + f"[damping]\nratio = 0.05\nmode = {mode}\n")
    rc, _, err = run(*command, "--case", str(case), *SMALL)
    one_line_error(rc, err, 2, *words, absent=["--damping-mode"])


@pytest.mark.parametrize("mode, ok", [(5, True), (7, True), (8, False)])
@pytest.mark.parametrize("command", ["respond", "sweep"])
def test_damping_mode_range_is_the_modes_of_the_dynamics_mesh(command, mode, ok):
    # the 2×2 mesh has 7 unknowns, so 7 modes; mode 5 used to fail in the settle estimate
    # with "1…2"
    extra = ["--quiet", "--workers", "1"] if command == "sweep" else []
    rc, out, err = run(
        command, "--omega", "5", "--ac", "0.05", "--pressure", "0.05", "--duration", "5",
        "--damping-ratio", "0.1", "--damping-mode", str(mode), *SMALL, *extra,
    )  # fmt: skip
    if ok:
        assert rc == 0, err
    else:
        one_line_error(rc, err, 2, "--damping-mode", "1…7")


# -- 4. stability-chart --modes ------------------------------------------------------------


@pytest.mark.parametrize("modes, ok", [("7", True), ("8", False), ("1000", False)])
def test_stability_chart_refuses_more_modes_than_the_mesh(modes, ok):
    rc, out, err = run(
        "stability-chart", "--modes", modes, *SMALL, "--omega", "4:6", "--ac", "0:0.05",
        "--quiet",
    )  # fmt: skip
    if ok:
        assert rc == 0, err
    else:
        one_line_error(rc, err, 2, "--modes", "1…7")


# -- 5. periodic: Ω beyond the mesh, huge φac ----------------------------------------------


@pytest.mark.parametrize("omega", ["1e300", "1e5", "9700"])
def test_periodic_refuses_omega_far_above_the_mesh(omega):
    # default mesh: ω_max ≈ 96.8, the bound 100·ω_max ≈ 9681
    rc, _, err = run("periodic", "--omega", omega, "--ac", "0.05", "--pressure", "0.05")
    one_line_error(rc, err, 2, "--omega", "(0, 968", "100 ×")  # ω_max varies with P


def test_periodic_accepts_omega_above_the_spectrum_within_the_bound():
    rc, out, err = run("periodic", "--omega", "500", "--ac", "0.05", "--pressure", "0.05")
    assert rc == 0, err


def test_periodic_huge_ac_names_the_ac_asked_for():
    rc, _, err = run("periodic", "--omega", "5", "--ac", "1e300")
    one_line_error(rc, err, 1, "φac=1e+300", "no periodic orbit")


# -- 6. no negative zero in the text tables ------------------------------------------------


@pytest.mark.parametrize(
    "args",
    [
        ["respond", "--omega", "5", "--ac", "0.05", "--duration", "20"],
        ["sweep", "--omega", "4:6:3", "--ac", "0.05", "--duration", "20", "--quiet"],
        ["periodic", "--omega", "4:6:3", "--ac", "0.05"],
    ],
)
def test_no_negative_zero_in_text_output(args):
    # P = 0, Φdc = 0: the flat membrane stays flat, every amplitude is 0
    rc, out, err = run(*args, "--workers", "1") if args[0] == "sweep" else run(*args)
    assert rc == 0, err
    assert not re.search(r"(?<![\w.])-0(\.0*)?(?![\d.eE])", out), out
