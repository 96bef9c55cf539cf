"""Issue 13, second review, statics: critical pressure at large prestretch, the path's
stretch limit relative to λ0 and its notes in the CLI's words, snap-through refusals
that name the material, a stall at the flat loss of tension, and no negative zeros.
"""

import json

import numpy as np
import pytest
from click.testing import CliRunner

import demembrane as dm
from demembrane.analyses.critical import critical_pressure
from demembrane.analyses.fold_search import NoLimitPointError
from demembrane.analyses.path import trace_path
from demembrane.analyses.snap import snap_through
from demembrane.cli import main


def run(*args):
    return CliRunner().invoke(main, list(args))


@pytest.mark.parametrize("prestretch", [10.0, 30.0, 100.0, 300.0, 1000.0])
def test_neo_hookean_critical_pressure_at_large_prestretch(prestretch):
    c = critical_pressure(dm.Membrane(prestretch))
    # P_c·λ0/2 → 1 as λ0 grows; the gap is 1.1e-4 at λ0 = 3, 1.7e-6 at λ0 = 6, 8e-8 at
    # λ0 = 10 and shrinks further, and the fold is refined to ~1e-10 in P: 1e-6 is slack
    assert c.pressure * prestretch / 2 == pytest.approx(1.0, abs=1e-6)
    # the hemisphere: apex stretch 2λ0 (to the same relative accuracy as the pressure)
    assert c.stretch1 == pytest.approx(2 * prestretch, rel=1e-5)


@pytest.mark.parametrize("prestretch", ["300", "1000"])
def test_cli_critical_at_large_prestretch(prestretch):
    r = run("critical", "--prestretch", prestretch, "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    # as above: the large-prestretch limit to 1e-6
    assert d["pressure"] * float(prestretch) / 2 == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize(
    ("material", "prestretch"),
    [("mooney-rivlin:alpha=0.1", 3.0), ("mooney-rivlin:alpha=0.01", 3.0)],
)
def test_no_maximum_is_claimed_only_over_the_searched_range(material, prestretch):
    m = dm.Membrane(prestretch, dm.material_by_name(material))
    with pytest.raises(NoLimitPointError) as exc:
        critical_pressure(m)
    text = str(exc.value)
    # the claim names the range it covers, max(10, 3λ0), and reaches past it
    assert "max(10, 3·prestretch)" in text and "no maximum" not in text
    assert exc.value.reached > 0


@pytest.mark.parametrize(("alpha", "expected"), [(0.003, 0.718954815), (0.001, 0.68326495)])
def test_mooney_rivlin_with_a_maximum_finds_it(alpha, expected):
    c = critical_pressure(dm.Membrane(3.0, dm.mooney_rivlin(alpha)))
    # a refined fold, and the same maximum as a trace_path limit point at ds = 0.01 (9 digits)
    assert c.pressure == pytest.approx(expected, rel=1e-7)


@pytest.mark.parametrize("prestretch", [3.0, 12.0, 30.0])
def test_path_stretch_limit_is_relative_to_the_prestretch(prestretch):
    p = trace_path(dm.Membrane(prestretch, elements=6, order=6), max_steps=2000, apex_limit=1e3)
    limit = max(10.0, 3.0 * prestretch)
    assert f"stretch_limit = {limit:g}" in p.note and "default" in p.note
    assert p.apex_stretch[-1] > limit
    assert p.limit_points and p.limit_points[0].kind == "maximum"  # the peak came first


@pytest.mark.parametrize(
    ("args", "says", "not_says"),
    [
        (["--prestretch", "12"], "--stretch-limit 36", "stretch_limit"),
        (["--prestretch", "12", "--stretch-limit", "40"], "--stretch-limit 40", "stretch_limit"),
        (["--steps", "5"], "--steps 5", "max_steps"),
    ],
)
def test_cli_path_notes_name_its_options(args, says, not_says):
    r = run("path", *args, "--json")
    assert r.exit_code == 0, r.output
    note = json.loads(r.output)["note"]
    assert says in note and not_says not in note


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["--stretch-limit", "1"], "--stretch-limit"),
        (["--stretch-limit", "nan"], "--stretch-limit"),
        (["--steps", "0"], "--steps"),
        (["--step-size", "0"], "--step-size"),
        (["--step-size", "inf"], "--step-size"),
        (["--parameter", "volume", "--volume", "1:2:3", "--stretch-limit", "5"], "--stretch-limit"),
    ],
)
def test_cli_path_refuses_bad_options_naming_them(args, option):
    r = run("path", *args)
    assert r.exit_code == 2 and option in r.output
    assert len(r.output.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "material", [dm.neo_hookean(), dm.mooney_rivlin(0.0)], ids=["neo-hookean", "mr-alpha0"]
)
@pytest.mark.parametrize("prestretch", [1.2, 3.0])
def test_snap_through_of_a_non_stiffening_material_is_refused_at_once(material, prestretch):
    m = dm.Membrane(prestretch, material)
    with pytest.raises(dm.InputError, match="does not stiffen") as exc:
        snap_through(m)
    assert material.name in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize(
    ("spec", "prestretch", "phrase"),
    [
        ("gent:jm=1e6", 1.2, "behaves like a neo-Hookean membrane"),
        ("gent:jm=20", 3.0, "rises without a maximum"),
        ("arruda-boyce:stretch_limit=4", 3.0, "rises without a maximum"),
        ("mooney-rivlin:alpha=0.003", 3.0, "no minimum after it up to apex stretch"),
    ],
)
def test_no_snap_through_names_the_material(spec, prestretch, phrase):
    m = dm.Membrane(prestretch, dm.material_by_name(spec))
    with pytest.raises(dm.InputError) as exc:
        snap_through(m)
    text = str(exc.value)
    assert phrase in text and m.material.name in text
    assert "a neo-Hookean membrane has only the maximum" not in text
    assert "stretch_limit =" not in text or "arruda" in spec  # no trace_path keyword


def test_snap_through_found_beyond_an_apex_stretch_of_ten():
    # gent jm = 1000 at λ0 = 1.2: the minimum lies at apex stretch ~16.6, past the old fixed
    # stretch limit 10; the maximum and the minimum are refined folds (1e-6 is slack)
    st = snap_through(dm.Membrane(1.2, dm.gent(1000.0)))
    assert st.maximum.pressure == pytest.approx(1.6354169, rel=1e-6)
    assert st.minimum.pressure == pytest.approx(0.77914936, rel=1e-6)


@pytest.mark.parametrize(
    ("prestretch", "pressure", "voltage"),
    # the property test's failing example and draws like it from a random loop
    [(1.00252, 1e-11, 0.2927), (1.0148075, 4.67e-10, 0.4707), (1.0339, 8.3e-7, 0.5482)],
)
def test_stall_at_the_flat_loss_of_tension_is_refused(prestretch, pressure, voltage):
    m = dm.Membrane(prestretch, dm.arruda_boyce(1.5), elements=4, order=4)
    with pytest.raises(dm.NoEquilibriumError, match="loses tension|loss of\\s+tension") as exc:
        dm.solve_equilibrium(m, pressure, voltage)
    phi_flat = dm.analyses.critical.critical_voltage(m, 0.0).voltage
    assert exc.value.critical_voltage == pytest.approx(phi_flat, rel=1e-12)  # the same solve
    assert f"{phi_flat:.6g}" in str(exc.value) and "finer mesh" not in str(exc.value)


@pytest.mark.parametrize("prestretch", [1.5, 3.0])
def test_refusal_past_the_peak_names_no_keyword_it_was_not_given(prestretch):
    m = dm.Membrane(prestretch, elements=6, order=6)
    with pytest.raises(dm.NoEquilibriumError) as exc:
        dm.solve_equilibrium(m, 5.0)
    assert "(stretch_limit)" not in str(exc.value)
    with pytest.raises(dm.NoEquilibriumError, match="stretch_limit = 12"):
        dm.solve_equilibrium(m, 5.0, stretch_limit=12.0)


@pytest.mark.parametrize(
    "args",
    [
        ["equilibrium"],
        ["equilibrium", "--pressure", "-0", "--voltage", "-0.0"],
        ["modes", "--count", "2"],
        ["path", "--steps", "3"],
    ],
)
def test_statics_print_no_negative_zero(args):
    for fmt in ([], ["--json"]):
        r = run(*args, *fmt)
        assert r.exit_code == 0, r.output
        # the JSON's command_line repeats the words given ("--pressure -0"): not a result
        text = "\n".join(ln for ln in r.output.splitlines() if '"command_line"' not in ln)
        tokens = text.replace(",", " ").replace("[", " ").replace("]", " ").split()
        assert not [t for t in tokens if t.startswith("-0") and float(t) == 0], r.output[:300]


def test_unloaded_equilibrium_values_are_positive_zero():
    eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.0, 0.0)
    for name in ("volume", "apex_height"):
        assert not np.signbit(getattr(eq, name)), name
    for k, v in eq.table().items():
        assert not np.any(np.signbit(v) & (v == 0)), k


# -- a path in pressure for a locking material ends near the lock, not after --steps ---------
@pytest.mark.parametrize("material", ["gent:jm=20", "gent:jm=50", "arruda-boyce:stretch_limit=4"])
def test_path_in_pressure_stops_near_the_material_limit(material):
    from demembrane.analyses.path import LIMIT_FRACTION, MAX_STEPS

    m = dm.Membrane(3.0, dm.material_by_name(material), elements=3, order=4)
    p = trace_path(m, 0.0, 0.0, count=1, max_steps=MAX_STEPS, apex_limit=50.0)
    assert "material's limit" in p.note, p.note
    g = m.gauss_state(p.states[-1], 0.0)
    # the last state is past LIMIT_FRACTION of the limit, and inside the domain
    assert LIMIT_FRACTION <= m.material.limit_ratio(g.l1, g.l2) < 1.0
    assert len(p.pressure) < 2000  # ends by the limit, long before the step budget


@pytest.mark.parametrize("steps", ["0", "100001", "10000000000"])
def test_path_steps_out_of_range_names_the_option(steps):
    r = CliRunner().invoke(main, ["path", "--steps", steps])
    assert r.exit_code == 2 and "--steps" in r.output and "100000" in r.output
