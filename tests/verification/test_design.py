"""Inverse design (issue 18, item 3): the design meets its targets with every margin, an
unreachable target names its binding bound, and the optimum is the best of a grid."""

from __future__ import annotations

import json

import numpy as np
import pytest

import demembrane as dm
from demembrane import DemembraneError
from demembrane.analyses.critical import critical_pressure, critical_voltage
from demembrane.analyses.design import InfeasibleDesign, _onto_targets, _Problem, _sobol, design
from demembrane.analyses.design_spec import Margins, free_variable, target
from demembrane.reports import new_figure
from tests.reliability._cli import one_line_error, run


def _f1_hz(case) -> float:
    """f1 of `case` (Hz), computed here from the forward solve alone."""
    setup = case.to_setup()
    eq = dm.solve_equilibrium(setup.membrane.build(), setup.loads.pressure, setup.loads.voltage)
    return float(case.scales.to_hz(dm.natural_modes(eq, count=1).omega[0]))


@pytest.mark.slow
def test_vhb4905_f1_70hz_through_the_cli(tmp_path):
    out = tmp_path / "design"
    rc, stdout, err = run(
        "design",
        "vhb4905",
        "--target",
        "f1 = 70 Hz",
        "--free",
        "prestretch=2:4",
        "--free",
        "pressure=20Pa:150Pa",
        "--starts",
        "8",
        "--json",
        "--out",
        str(out),
    )
    assert rc == 0, err
    res = json.loads(stdout)  # the schema demembrane/1: tables of columns, SI per row
    free = res["design_variables"]
    x = dict(zip(free["variable"], free["variable_value"]))
    assert free["variable_unit"] == ["1", "Pa"]
    assert 2 <= x["prestretch"] <= 4 and 20 <= x["pressure"] <= 150
    assert res["pressure"] == pytest.approx(x["pressure"], rel=1e-14)  # one value, twice
    achieved = dict(zip(res["targets"]["target"], res["targets"]["achieved"]))
    # the 1e-6 relative; SLSQP's equality and the Gauss-Newton step give ~1e-12
    assert achieved["f1"] == pytest.approx(70.0, rel=1e-6)
    # the designed membrane, solved here from its values alone (the ring is held: A = a/λ0)
    case = dm.load_case("vhb4905")
    designed = case.with_values(
        prestretch=x["prestretch"],
        pressure=x["pressure"],
        radius=case.ring_radius / x["prestretch"],
    )
    assert _f1_hz(designed) == pytest.approx(70.0, rel=1e-6)  # the same forward model
    cons = res["constraints"]
    margin = dict(zip(cons["constraint"], cons["margin"]))
    for name, m, q in zip(cons["constraint"], cons["margin"], cons["required_margin"]):
        assert m >= q - 1e-9, name  # every constraint met (round-off)
    # the margins reported are those of the critical loads computed here (AC peak included)
    setup = designed.to_setup()
    m = setup.membrane.build()
    pc = critical_pressure(m, setup.loads.voltage + setup.loads.ac).pressure
    phic = critical_voltage(m, setup.loads.pressure).voltage
    # the critical loads are refined to ~1e-10 in P (critical.py); 1e-8 leaves room
    assert margin["critical pressure"] == pytest.approx(1 - setup.loads.pressure / pc, abs=1e-8)
    assert margin["critical voltage"] == pytest.approx(
        1 - (setup.loads.voltage + setup.loads.ac) / phic, abs=1e-8
    )
    for name in ("report.md", "report.html", "design.png", "design.nc", "equilibrium.png"):
        assert (out / name).is_file(), name
    assert "critical voltage" in (out / "report.md").read_text()
    # the report's data are the schema's Result, the one --json printed (review item 3)
    summary = json.loads((out / "summary.json").read_text())
    assert summary == res
    jsonschema = pytest.importorskip("jsonschema")
    from demembrane.output import schema

    schema_obj = json.loads(schema.PATH.read_text())
    jsonschema.validate(summary, schema_obj, cls=jsonschema.Draft202012Validator)
    xr = pytest.importorskip("xarray")
    with xr.open_dataset(out / "design.nc") as ds:
        assert ds.attrs["schema"] == "demembrane/1" and ds.attrs["command"] == "design"
        for name, var in ds.data_vars.items():
            if var.dtype.kind == "f":
                assert "units" in var.attrs, name
        assert ds["pressure"].attrs["units"] == "Pa"
        np.testing.assert_allclose(ds["margin"].values, cons["margin"], rtol=1e-15)


def test_unreachable_target_names_the_binding_bound():
    rc, _, err = run(
        "design",
        "vhb4905",
        "--target",
        "f1 = 500 Hz",
        "--free",
        "prestretch=2:4",
        "--free",
        "pressure=20Pa:150Pa",
        "--starts",
        "4",
    )
    one_line_error(rc, err, 2, "f1 = 500 Hz", "beyond what the bounds allow", "prestretch ≤ 4")
    # the value the message gives at the bound is the forward model's there
    reach = float(err.split("f1 ≤ ")[1].split(" Hz")[0])
    case = dm.load_case("vhb4905")
    corner = case.with_values(prestretch=4.0, pressure=20.0, radius=case.ring_radius / 4)
    assert reach == pytest.approx(_f1_hz(corner), rel=1e-3)  # the message prints 4 digits


def test_margins_out_of_reach_name_the_binding_constraint():
    case = dm.load_case("vhb4905")
    free = [free_variable("prestretch", 2, 4), free_variable("pressure", 20, 150)]
    with pytest.raises(InfeasibleDesign, match="critical voltage margin binds"):
        design(case, [target("f1", 70.0)], free, margins=Margins(critical=0.9), starts=4)


#: A flat membrane under DC and AC voltage with an operating band: cheap designs (no
#: pressure continuation), a trade-off between the critical voltage and the band.
def _flat_band_problem():
    case = dm.load_case("vhb4905").with_values(
        pressure=0.0, voltage=1000.0, ac_voltage=300.0, band=(100.0, 150.0)
    )
    free = [free_variable("prestretch", 1.5, 4), free_variable("voltage", 500, 6000)]
    return case, free


@pytest.mark.slow
def test_optimum_is_the_best_of_a_grid():
    case, free = _flat_band_problem()
    res = design(case, (), free, starts=8, tongue_modes=1)
    pb = _Problem(case, free, (), Margins(), (1,))
    n = 9
    axis = np.linspace(0, 1, n)
    grid = np.array([[_worst(pb, a, b) for b in axis] for a in axis])
    best = np.unravel_index(np.argmax(grid), grid.shape)
    u = (res.values - pb.low) / pb.width
    # no grid point is better than the optimum (1e-9: the margins' round-off)
    assert grid.max() <= res.worst + 1e-9
    # the optimum lies within one grid step of the grid's best point ...
    assert np.all(np.abs(u - axis[list(best)]) <= 1 / (n - 1) + 1e-12), (u, best)
    # ... and better than it by no more than the worst slack changes over one grid step
    ok = np.isfinite(grid)
    step = max(np.nanmax(np.abs(np.diff(np.where(ok, grid, np.nan), axis=k))) for k in (0, 1))
    assert res.worst - grid.max() <= step
    assert res.worst >= 0  # feasible
    # the result's forms: a dataset, a figure on given axes, a Jupyter table
    ds = res.to_xarray()
    assert list(ds["constraint"].values) == list(res.constraints)
    assert np.allclose(ds["margin"].values, res.margins)
    _, axes = new_figure((8, 3), 1, 2)
    assert res.plot(ax=axes) is axes
    assert "binding" in res._repr_html_()


def _worst(pb, a, b) -> float:
    """The worst slack at the grid point (a, b); −∞ where no equilibrium exists there
    (the DC voltage beyond the critical voltage): no design at all."""
    try:
        return float(pb.margins(np.array([a, b]))[0].min())
    except DemembraneError:
        return -np.inf


def test_gradients_agree_with_differences_of_the_forward_model():
    case, free = _flat_band_problem()
    pb = _Problem(case, free, (), Margins(), (1,))
    u = np.array([0.3, 0.4])
    sides = [None] * len(pb.cons)
    g, J = pb.margins(u, sides, grad=True)
    h = 1e-5
    for i in range(2):
        e = np.zeros(2)
        e[i] = h
        fd = (pb.margins(u + e, sides)[0] - pb.margins(u - e, sides)[0]) / (2 * h)
        # central difference: truncation ~h² ≈ 1e-10, solver round-off ~1e-12/h ≈ 1e-7
        np.testing.assert_allclose(J[:, i], fd, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("name, value", [("f(2,1)", 120.0), ("f2/f1", 1.62)])
def test_harmonic_and_ratio_targets_are_met(name, value):
    case = dm.load_case("vhb4905")
    free = [free_variable("prestretch", 2, 4), free_variable("pressure", 20, 150)]
    pb = _Problem(case, free, [target(name, value)], Margins(), ())
    points = _onto_targets(pb, _sobol(2, 4, 0))
    assert len(points) >= 1
    for u in points:
        designed = pb.model.case_at(pb.x(u))
        setup = designed.to_setup()
        m = setup.membrane.build()
        eq = dm.solve_equilibrium(m, setup.loads.pressure, setup.loads.voltage)
        if name == "f(2,1)":  # out-of-plane mode 1 of harmonic 2, as `sensitivities` names it
            sp = dm.mode_spectrum(eq, harmonics=[2], count=9)
            got = float(designed.scales.to_hz(sp.omega[sp.select(2, 1)]))
        else:
            w = dm.natural_modes(eq, count=2).omega
            got = float(w[1] / w[0])
        # the targets are met to TARGET_TOL = 1e-9 (relative); 1e-8 leaves room for the
        # independent forward solve here (the same model, converged to ~1e-12)
        assert got == pytest.approx(value, rel=1e-8)


def test_gradients_in_thickness_electrode_mass_and_voltage():
    """The chain rule from the sensitivities' SI derivatives (H, mₑ, Φdc) to the margins
    and targets, against central differences of the forward model."""
    case = dm.load_case("vhb4905").with_values(voltage=300.0)
    free = [
        free_variable("thickness", 3e-4, 1e-3),
        free_variable("electrode_mass", 0.0, 8.0),
        free_variable("voltage", 100.0, 1000.0),
    ]
    pb = _Problem(case, free, [target("f2/f1", 1.6)], Margins(), ())
    u = np.array([0.4, 0.5, 0.3])
    g, J = pb.margins(u, grad=True)
    r, Jr = pb.residuals(u, grad=True)
    h = 1e-5
    for i in range(3):
        e = np.zeros(3)
        e[i] = h
        fd = (pb.margins(u + e)[0] - pb.margins(u - e)[0]) / (2 * h)
        fr = (pb.residuals(u + e)[0] - pb.residuals(u - e)[0]) / (2 * h)
        # central differences: truncation ~h² ≈ 1e-10; the critical searches converge to
        # ~1e-10 in P, so their difference quotients carry ~1e-10/h ≈ 1e-5 of noise
        np.testing.assert_allclose(J[:, i], fd, rtol=1e-4, atol=1e-5)
        # f2/f1 is independent of mₑ exactly (ω ∝ 1/√(1 + mₑ)): there the exact derivative
        # is 0 and the difference quotient its noise, eigenvalue round-off ~1e-13/h ≈ 1e-8
        np.testing.assert_allclose(Jr[:, i], fr, rtol=1e-6, atol=1e-7)
    assert abs(Jr[0, 1]) < 1e-12  # the exact derivative in mₑ: 0 to round-off


class _Boxed:
    """A design problem in u ∈ [0, 1]² with exact margins g1 = u0, g2 = 1.5 − u0 − ½(1 −
    u1): the largest worst slack min(g1, g2) is 0.75 at u = (0.75, 1) exactly.  Its forward
    evaluation raises a solver failure (`NumericalError`) inside `bad` (a sub-box)."""

    def __init__(self, bad=None):
        from demembrane.analyses.design_margins import Constraint

        self.cons = [Constraint("a", 0.0, "pressure"), Constraint("b", 0.0, "voltage")]
        self.targets = ()
        self.free = (free_variable("prestretch", 2, 4), free_variable("pressure", 0, 100))
        self.bad = bad

    def x(self, u):
        return np.array([2, 0]) + np.clip(u, 0, 1) * np.array([2, 100])

    def at(self, u):
        return None

    def evaluate(self, u, full=True, grad=False):
        (a0, a1), (b0, b1) = self.bad or ((2, 2), (2, 2))
        if a0 <= u[0] <= a1 and b0 <= u[1] <= b1:
            from demembrane.errors import NumericalError

            raise NumericalError("the voltage path could not be followed (simulated)")
        return None, None

    def margins(self, u, sides=None, grad=False):
        self.evaluate(u)
        g = np.array([u[0], 1.5 - u[0] - 0.5 * (1 - u[1])])
        return g, (np.array([[1.0, 0.0], [-1.0, 0.5]]) if grad else None)


@pytest.mark.parametrize(
    "bad, holds_optimum",
    [
        (None, False),  # nothing fails: the true optimum, certified
        (((0.6, 0.9), (0.8, 1.0)), True),  # the optimum lies where the model fails
        (((0.0, 0.2), (0.0, 1.0)), False),  # a failing strip away from the optimum
    ],
)
def test_search_survives_failed_evaluations_and_says_so(bad, holds_optimum):
    """Item 1 of the review: a design where the forward model fails is read as
    infeasible (SLSQP backs off), and the optimum is the true one or is flagged as not
    certified, with the note saying why."""
    from demembrane.analyses.design_search import Failures, best_margin

    pb = _Boxed(bad)
    found = best_margin(pb, _sobol(2, 16, 0), Failures())
    if holds_optimum:  # the true optimum cannot be reached: flagged, and no better claimed
        assert not found.certified
        assert "not certified" in found.notes[0] and "failed" in found.notes[0]
        assert found.t < 0.75
    else:  # SLSQP's ftol 1e-9 on t; the optimum is a vertex of two linear margins
        assert found.t == pytest.approx(0.75, abs=1e-7)
        np.testing.assert_allclose(found.u, [0.75, 1.0], atol=1e-6)
    if bad is None:
        assert found.certified and found.notes == ()
    else:  # a start (or a trial point) failed: never certified, the failure named
        assert not found.certified and "simulated" in found.notes[0]


@pytest.mark.slow
def test_design_that_meets_a_failing_region_is_flagged(monkeypatch):
    """The issue's vhb4905 design (f1 = 70 Hz), its best pressure, the lower bound 20 Pa,
    made unevaluable (the forward model raises a solver failure for p < 40 Pa, as the
    critical-voltage search did for 1–6 Pa): the result is flagged in every output."""
    from demembrane.analyses import design_model
    from demembrane.case_analysis.design_output import design_result
    from demembrane.case_analysis.design_report import report_blocks
    from demembrane.errors import NumericalError

    raw = design_model.DesignModel.raw

    def failing(self, x, full=True):
        if full and x[1] < 40.0:
            raise NumericalError("the voltage path could not be followed (simulated)")
        return raw(self, x, full)

    monkeypatch.setattr(design_model.DesignModel, "raw", failing)
    case = dm.load_case("vhb4905")
    # two starts, not four: the same design and note (measured: both end at λ0 = 3.5593,
    # p = 41.32 Pa, not certified, after 298 failed points), at half the evaluations (680
    # against 1335, each a critical-load search; the SLSQP runs creep along the failing edge)
    res = dm.design(case, {"f1": 70.0}, {"prestretch": (2, 4), "pressure": (20, 150)}, starts=2)
    assert not res.certified and "simulated" in res.notes[0]
    assert res.design["pressure"] >= 40.0  # SLSQP backed off from the failing region
    record = design_result(res).to_json()
    assert record["certified"] is False
    assert any("not certified" in f for f in record["flags"])
    assert any("not certified" in str(b) for b in report_blocks(res))
