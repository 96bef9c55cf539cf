"""The statics' calling convention (issue 14): the membrane first, as a `Membrane` or a
`MembraneSpec`; loads `pressure`, `voltage`; options keyword-only; errors naming the Python
parameter; results holding what their plots draw."""

import numpy as np
import pytest

import demembrane as dm
from demembrane.analyses import (
    PathEnd,
    SolveStats,
    critical_curve,
    critical_pressure,
    critical_voltage,
    fit_pv,
    snap_through,
    solve_equilibrium,
    trace_path,
    tune,
    volume_path,
)
from demembrane.analyses.fitting import PVData, model_pressure
from demembrane.cases import load_case
from demembrane.cases.measurements import read_pv_csv, write_pv_csv
from demembrane.membrane import MembraneSpec, MeshSpec

SPEC = MembraneSpec(3.0, mesh=MeshSpec(4, 4))


def test_a_spec_and_its_membrane_give_the_same_numbers():
    m = SPEC.build()
    # the same membrane built twice: the same arithmetic, so bitwise equal
    assert np.array_equal(solve_equilibrium(SPEC, 0.1, 0.05).x, solve_equilibrium(m, 0.1, 0.05).x)
    assert critical_pressure(SPEC, 0.05).pressure == critical_pressure(m, 0.05).pressure
    assert critical_voltage(SPEC, 0.1).voltage == critical_voltage(m, 0.1).voltage
    assert np.array_equal(
        critical_curve(SPEC, points=4).pressure, critical_curve(m, points=4).pressure
    )
    vols = [1.0, 2.0]
    assert np.array_equal(volume_path(SPEC, vols).pressure, volume_path(m, vols).pressure)


def test_options_are_keyword_only():
    with pytest.raises(TypeError):
        critical_curve(SPEC, 4)
    with pytest.raises(TypeError):
        tune(SPEC, [0.0], [0.0], 2)
    with pytest.raises(TypeError):
        trace_path(SPEC, 0.0, 0.0, "voltage")


def test_solve_stats_are_a_dataclass():
    eq = solve_equilibrium(SPEC, 0.1)
    assert isinstance(eq.stats, SolveStats)
    assert eq.stats.unknowns == eq.membrane.n_dof and eq.stats.newton_iterations > 0
    assert set(eq.stats.to_dict()) == {
        "newton_iterations",
        "load_steps",
        "continuation_steps",
        "elapsed_s",
        "unknowns",
    }


@pytest.mark.parametrize(
    ("args", "kwargs", "parameter"),
    [
        ((-1.0,), {}, "pressure"),
        ((0.1, float("nan")), {}, "voltage"),
        ((0.1,), {"min_step": 0.9}, "min_step"),
        ((0.1,), {"stretch_limit": 0.5}, "stretch_limit"),
        ((0.1,), {"initial": [1.0]}, "initial"),
    ],
)
def test_solve_equilibrium_errors_name_the_parameter(args, kwargs, parameter):
    with pytest.raises(dm.InputError) as exc:
        solve_equilibrium(SPEC, *args, **kwargs)
    assert exc.value.parameter == parameter  # the CLI maps it to its flag


def test_trace_path_starts_at_the_given_loads():
    # a voltage path from (P, φ) = (0.1, 0.02): its first point is that state
    p = trace_path(SPEC, 0.1, 0.02, parameter="voltage", max_steps=3)
    assert p.pressure[0] == 0.1 and p.voltage[0] == 0.02
    # a prestretch path starts at the membrane's prestretch, the loads fixed
    q = trace_path(SPEC, 0.1, 0.02, parameter="prestretch", max_steps=3)
    assert q.prestretch[0] == 3.0 and np.all(q.pressure == 0.1) and np.all(q.voltage == 0.02)


def test_path_end_says_why_it_ends():
    assert trace_path(SPEC, max_steps=3).end is PathEnd.MAX_STEPS
    p = trace_path(SPEC, max_steps=500, apex_limit=50.0, stretch_limit=4.0)
    assert p.end is PathEnd.STRETCH_LIMIT and "stretch_limit = 4" in p.note
    p = trace_path(SPEC, max_steps=500, stop=0.2)
    assert p.end is PathEnd.STOP and p.pressure[-1] >= 0.2


def test_tune_varies_the_prestretch_of_a_membrane():
    res = tune(SPEC.build(), [0.1], [0.0], prestretches=[2.0, 3.0], count=2)
    assert [p.prestretch for p in res.points] == [2.0, 3.0]
    eq = solve_equilibrium(SPEC.with_prestretch(2.0), 0.1)
    assert res.points[0].omega == dm.natural_modes(eq, count=2).omega.tolist()  # the same solve


def test_snap_through_takes_a_spec():
    st = snap_through(MembraneSpec(1.2, dm.gent(97.2), mesh=MeshSpec(6, 6)))
    assert st.jump_up.pressure == st.maximum.pressure
    assert st.to_dict()["jump_up"] == st.jump_up.to_dict()


@pytest.fixture(scope="module")
def fit():
    c = load_case("vhb4910")
    v = np.tile(np.linspace(10e-6, 40e-6, 4), 2)
    volt = np.repeat([0.0, 2e3], 4)
    data = PVData(v, model_pressure(c, v, volt) * 1.01, volt)
    return fit_pv(c, data)


def test_fit_holds_its_model_curves(fit):
    assert [c.voltage for c in fit.curves] == [0.0, 2e3]
    for c in fit.curves:
        sel = fit.data.voltage == c.voltage
        assert c.volume[0] == fit.data.volume[sel].min()
        assert c.volume[-1] == fit.data.volume[sel].max()
        # the curve is the fitted case's model: the same volume-control solve, bitwise
        ref = model_pressure(fit.case, c.volume, np.full(c.volume.size, c.voltage))
        assert np.array_equal(c.pressure, ref)


def test_plot_fit_draws_the_held_curves_without_solving(fit, monkeypatch):
    pytest.importorskip("matplotlib")
    import demembrane.analyses.fitting as fitting

    def refuse(*args, **kwargs):
        raise AssertionError("plot_fit solved the model")

    monkeypatch.setattr(fitting, "model_pressure", refuse)
    ax = fit.plot()
    lines = [ln for ln in ax.get_lines() if ln.get_label().startswith("model")]
    assert len(lines) == 2
    assert np.array_equal(lines[0].get_ydata(), fit.curves[0].pressure)


def test_pv_csv_round_trip(tmp_path):
    data = PVData(np.array([1e-5, 2e-5]), np.array([100.0, 150.0]), np.array([0.0, 1e3]))
    write_pv_csv(data, tmp_path / "pv.csv")
    back = read_pv_csv(tmp_path / "pv.csv")
    # written with 8 significant digits in ml, Pa and kV: these values are exact in them
    assert back.volume.tolist() == pytest.approx(data.volume.tolist(), rel=1e-12)
    assert back.pressure.tolist() == data.pressure.tolist()
    assert back.voltage.tolist() == pytest.approx(data.voltage.tolist(), rel=1e-12)
