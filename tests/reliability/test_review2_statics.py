"""Issue 13, third review, statics and the Python API: grid and curve sizes that ran for
hours, `tune` arguments that failed as a TypeError or as every point's error, a fit whose
confidence interval came from a finite difference across the edge of the admissible
range, a case thicker than its radius, and a snap-through message naming a keyword that
`snap-through` does not have.
"""

import numpy as np
import pytest
from click.testing import CliRunner

import demembrane as dm
from demembrane.analyses.critical_curve import MAX_CURVE_POINTS, critical_curve
from demembrane.analyses.fitting import fit_pv
from demembrane.analyses.snap import snap_through
from demembrane.analyses.tuning import MAX_POINTS, tune
from demembrane.cases import load_case
from demembrane.cases.measurements import read_pv_csv
from demembrane.cli import main
from demembrane.errors import InputError, NumericalError
from demembrane.membrane import MembraneSpec, MeshSpec


def run(*args):
    r = CliRunner().invoke(main, [str(a) for a in args])
    return r.exit_code, r.stdout, r.stderr


def one_line(code_expected, args, needle=None):
    code, out, err = run(*args)
    assert code == code_expected, (args, code, out, err)
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    if needle:
        assert needle.lower() in err.lower(), err
    return err


# -- sizes: refused at once instead of running for hours ----------------------------------


@pytest.mark.parametrize(
    "args",
    [
        ["--pressure", "0:0.5:1000000"],
        ["--prestretch", "2:3:1000", "--pressure", "0:0.1:1000", "--voltage", "0:0.1:1000"],
        ["--prestretch", "2:3:1000000", "--voltage", "0:0.1:1000000"],
    ],
)
def test_tune_grid_too_large_is_refused(args):
    one_line(2, ["tune", *args], needle=f"at most {MAX_POINTS}")


@pytest.mark.parametrize("points", [2, MAX_CURVE_POINTS + 1, 100000])
def test_critical_curve_points_out_of_range(points):
    one_line(2, ["critical-curve", "--prestretch", "3", "--points", points], needle="points")


@pytest.mark.parametrize(
    "args", [["--prestretch", "1.5:3:100000"], ["--prestretch", "1.5:3:11", "--points", "2000"]]
)
def test_critical_curve_too_many_points_in_all(args):
    # 100000 curves of 40 points ran for hours; refused before any work
    one_line(2, ["critical-curve", *args], needle="at most")


@pytest.mark.parametrize("points", [2, 10**5, 3.0, True, "40"])
def test_critical_curve_api_points(points):
    with pytest.raises(InputError, match="points"):
        critical_curve(dm.Membrane(3.0), points=points)


# -- tune(): bad arguments are InputErrors, checked before any work -----------------------


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"pressures": None}, "pressures"),
        ({"prestretches": "3"}, "prestretches"),
        ({"prestretches": [np.nan]}, "prestretch"),
        ({"prestretches": [0.5]}, "prestretch"),
        ({"pressures": [-1.0]}, "pressure"),
        ({"voltages": [np.inf]}, "voltage"),
        ({"membrane": MembraneSpec(3.0, "gent")}, "material"),
        ({"membrane": MembraneSpec(3.0, mesh=MeshSpec(0, 4))}, "elements"),
        ({"membrane": MembraneSpec(3.0, electrode_mass=-1.0)}, "electrode_mass"),
        ({"membrane": 3.0}, "membrane"),
        ({"count": 0}, "count"),
        ({"breakdown_field": "x"}, "breakdown_field"),
        ({"breakdown_field": -1.0}, "breakdown_field"),
        ({"pressures": np.linspace(0, 0.5, 1001), "voltages": np.linspace(0, 0.1, 1000)}, "grid"),
    ],
)
def test_tune_api_bad_arguments(kwargs, needle):
    args = {
        "membrane": MembraneSpec(3.0, mesh=MeshSpec(3, 4)),
        "prestretches": [3.0],
        "pressures": [0.0],
        "voltages": [0.0],
    } | kwargs
    with pytest.raises(InputError, match=needle):
        tune(args.pop("membrane"), args.pop("pressures"), args.pop("voltages"), **args)


@pytest.mark.parametrize(
    ("kwargs", "parameter"),
    [
        ({"pressures": None}, "pressures"),
        ({"pressures": [-1.0]}, "pressure"),
        ({"voltages": [np.inf]}, "voltage"),
        ({"count": 0}, "count"),
        ({"breakdown_field": -1.0}, "breakdown_field"),
    ],
)
def test_tune_api_errors_name_the_parameter(kwargs, parameter):
    args = {"pressures": [0.0], "voltages": [0.0]} | kwargs
    with pytest.raises(InputError) as exc:
        tune(
            MembraneSpec(3.0, mesh=MeshSpec(3, 4)),
            args.pop("pressures"),
            args.pop("voltages"),
            **args,
        )
    assert exc.value.parameter == parameter  # the CLI maps it to its flag


def test_tune_varies_the_prestretch_of_the_membrane():
    spec = MembraneSpec(2.0, dm.gent(97.2), mesh=MeshSpec(3, 4))
    res = tune(spec, [0.1], [0.0], prestretches=[1.5, 3.0])
    assert [p.prestretch for p in res.points] == [1.5, 3.0]
    for p in res.points:  # each point is the spec's membrane (its material) at its λ0
        eq = dm.solve_equilibrium(spec.with_prestretch(p.prestretch), 0.1)
        assert p.omega[0] == dm.natural_modes(eq, count=1).omega[0]  # the same solve: bitwise
    assert tune(spec, [0.1], [0.0]).points[0].prestretch == 2.0  # none given: the spec's


@pytest.mark.parametrize(
    "grid", [(3.0, 0.1, 0.0), ([3.0], (0.1,), np.array([0.0])), (3.0, 0.1, 0.0)]
)
def test_tune_api_numbers_and_sequences(grid):
    lam, pressures, voltages = grid
    res = tune(MembraneSpec(2.0, mesh=MeshSpec(3, 4)), pressures, voltages, prestretches=lam)
    ref = dm.natural_modes(
        dm.solve_equilibrium(dm.Membrane(3.0, elements=3, order=4), 0.1), count=1
    )
    assert len(res.points) == 1
    # the same equilibrium and eigensolve: equal to rounding (1e-9 relative is slack)
    assert res.points[0].omega[0] == pytest.approx(ref.omega[0], rel=1e-9)


# -- fit: no confidence interval from a step across the edge of the admissible range -----


@pytest.mark.slow
def test_fit_on_edge_of_admissible_range_is_a_numerical_error(tmp_path):
    # pressures too high for the case at 1 kV: the best fit pushes the permittivity to
    # where a step of 1e-6 in the shear modulus leaves no equilibrium; the interval was
    # printed as ±3.5e-06 from that jump
    data = tmp_path / "pv.csv"
    data.write_text("volume [ml],pressure [Pa],voltage [kV]\n2,40,1\n5,70,1\n8,80,1\n")
    with pytest.raises(NumericalError, match="edge of the model's admissible range"):
        fit_pv(
            load_case("vhb4905"),
            read_pv_csv(data),
            fit=["shear_modulus", "relative_permittivity"],
        )


def test_fit_inside_admissible_range_still_fits(tmp_path):
    data = tmp_path / "pv.csv"
    data.write_text("volume [ml],pressure [Pa]\n2,40\n5,70\n8,80\n")
    res = fit_pv(load_case("vhb4905"), read_pv_csv(data))
    # a finite, positive interval (its size depends on the data: only its sign is checked)
    assert np.all(np.isfinite(res.ci95)) and np.all(res.ci95 > 0)
    assert res.values[0] > 0


# -- case files: a membrane is thin --------------------------------------------------------


@pytest.mark.parametrize(
    "override", ["thickness=1e300 m", "thickness=2 in", "ring_radius=1e-30 m", "ring_radius=1 mm"]
)
def test_case_thicker_than_its_radius_is_refused(override):
    with pytest.raises(InputError, match="thickness") as exc:
        load_case("vhb4905", [override])
    assert "\n" not in str(exc.value)
    one_line(2, ["equilibrium", "--case", "vhb4905", "--set", override], needle="thickness")


# -- snap-through: the message names no keyword of another function -----------------------


@pytest.mark.slow
def test_snap_through_jump_beyond_trace_names_no_option():
    mem = dm.Membrane(1.2, dm.gent(97.2))
    with pytest.raises(NumericalError) as exc:
        snap_through(mem, 0.3)
    msg = str(exc.value)
    assert "stretch_limit" not in msg and "--stretch-limit" not in msg, msg
    err = one_line(1, ["snap-through", "--voltage", "0.3"])
    assert "stretch_limit" not in err and "--stretch-limit" not in err, err


# -- materials: wrong types and negative zeros ---------------------------------------------


@pytest.mark.parametrize("spec", [3, None, b"gent", ["gent"], 9.72])
def test_material_by_name_wrong_type(spec):
    # was an AttributeError ('int' object has no attribute 'strip')
    with pytest.raises(InputError, match="material name must be a string"):
        dm.material_by_name(spec)


@pytest.mark.parametrize("expression", ["0*I1", "1", "l1+l2-2", "0*(I1-3)"])
def test_degenerate_formula_message_has_no_negative_zero(expression):
    with pytest.raises(InputError, match="not positive definite") as exc:
        dm.Material.from_expression(expression)
    assert "-0," not in str(exc.value) and "-0)" not in str(exc.value), str(exc.value)


# -- tune --case: the table in SI, errors saying their loads are normalised ----------------


def test_tune_case_table_gives_hz_like_modes():
    code, out, _ = run("tune", "--case", "vhb4905", "--count", "2")
    assert code == 0 and "Hz" in out.splitlines()[0], out
    code, mout, _ = run("modes", "--case", "vhb4905", "--count", "2", "--harmonics", "0")
    # the row n = 0, k = 1 (columns n, k, kind, mult, omega, f (Hz)): tune's mode 1
    hz_modes = [
        float(line.split()[5]) for line in mout.splitlines() if line.split()[:2] == ["0", "1"]
    ]
    # the row of tune's point (prestretch, Pa, V, then f in Hz): its mode 1
    hz_tune = float(out.splitlines()[1].split()[3].rstrip(","))
    # the same equilibrium and eigensolve; both printed to 6 significant digits: 1e-5
    assert hz_tune == pytest.approx(hz_modes[0], rel=1e-5)


def test_tune_case_error_says_loads_are_normalised():
    code, out, err = run("tune", "--case", "vhb4905", "--set", "loads.pressure=1 kPa")
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert "normalised" in out and "normalised" in err, (out, err)


# -- analyze: a flat membrane's zero apex motion is plotted without a log-scale warning ----


@pytest.mark.slow
def test_analyze_flat_case_plots_without_warning(tmp_path):
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code, out, err = run("analyze", "sylgard184", "--quick", "--quiet", "--out", tmp_path / "a")
    assert code == 0, (out, err)
    assert not [w for w in caught if "log-scaled" in str(w.message)], [
        str(w.message) for w in caught
    ]
    assert "log-scaled" not in err, err
