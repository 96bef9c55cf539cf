"""Uncertainty (issue 18, item 2): the sampled statistics agree with the first-order
estimate for a small spread, and the Saltelli estimator recovers known Sobol indices."""

from __future__ import annotations

import numpy as np
import pytest

from demembrane.cases import load_case
from demembrane.solvers.sobol import saltelli_design, sobol_indices


def ishigami(u, a=7.0, b=0.1):
    x = -np.pi + 2 * np.pi * u  # uniform on [−π, π]³
    return np.sin(x[..., 0]) + a * np.sin(x[..., 1]) ** 2 + b * x[..., 2] ** 4 * np.sin(x[..., 0])


def ishigami_indices(a=7.0, b=0.1):
    """The exact first-order and total indices (Ishigami & Homma 1990; Sobol' 1999)."""
    v1 = 0.5 * (1 + b * np.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * np.pi**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


def covered(est, ci, exact):
    return bool(np.all((ci[:, 0] <= exact) & (exact <= ci[:, 1]))), est


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ishigami_indices_within_the_interval(seed):
    """a = 7, b = 0.1, N = 2048 rows: every exact index lies inside the estimator's own 95%
    bootstrap interval.  The bootstrap treats the points as independent, which overstates
    the error of a scrambled Sobol sample (solvers/sobol.py), so each interval covers its
    index with probability above 95%; three seeds guard against a lucky one."""
    first, total = ishigami_indices()
    r = sobol_indices(ishigami(saltelli_design(2048, 3, seed)), seed=seed)
    assert covered(r.first, r.first_ci, first)[0], (r.first, r.first_ci, first)
    assert covered(r.total, r.total_ci, total)[0], (r.total, r.total_ci, total)
    # and the intervals are informative, not merely wide: the iid bootstrap at N = 2048
    # gives widths of 0.04–0.12 (measured); an interval of width ≥ 0.2 would say little
    assert np.max(np.diff(r.first_ci, axis=1)) < 0.2 and np.max(np.diff(r.total_ci, axis=1)) < 0.2


def test_linear_model_indices_within_the_interval():
    """f = Σ c_i x_i with x_i uniform on [0, 1]: S_i = S_Ti = c_i² / Σ c_j² (no interactions)."""
    c = np.array([1.0, 2.0, 0.5, 0.0])
    exact = c**2 / np.sum(c**2)
    r = sobol_indices(saltelli_design(1024, 4, 3) @ c)
    assert covered(r.first, r.first_ci, exact)[0], (r.first, r.first_ci, exact)
    assert covered(r.total, r.total_ci, exact)[0], (r.total, r.total_ci, exact)
    # an input that does nothing has S_T = 0 exactly (f_A = f_AB4 point by point)
    assert r.total[3] == 0.0


def test_failed_rows_are_left_out_of_the_indices():
    u = saltelli_design(256, 2, 0)
    f = u @ np.array([1.0, 1.0])
    f[2, 7] = np.nan  # one failed evaluation removes its row from every block
    r = sobol_indices(f)
    assert r.n == 255


@pytest.fixture(scope="module")
def small_spread():
    """vhb4905 with 1% spreads: μ normal (σ = 1%), ρ uniform (±1%, σ = 1/√3 %)."""
    from demembrane import uncertainty

    case = load_case("vhb4905", ["shear_modulus=25.1 kPa ± 1%"])
    case = case.with_values(
        uncertainty=tuple(
            s
            if s.key != "membrane.density"
            else type(s)(
                s.key, "uniform", s.nominal, s.unit, low=0.99 * s.nominal, high=1.01 * s.nominal
            )
            for s in case.uncertainty
        )
    )
    return uncertainty(case, 512, modes=2, progress=False)


def test_f1_mean_and_sd_agree_with_the_first_order_estimate(small_spread):
    """The sampled mean and sd of f1 against q(x0) and σ² = Σ(∂q/∂x σ)².

    Tolerances: 3 standard errors of the sample, computed as for 2N = 256 independent
    draws (the sample of A and B; a scrambled Sobol sample errs less, so this is
    conservative): sem = s/√n for the mean, s/√(2(n − 1)) for the sd.  The first-order
    estimate's own error is second order, (1/8)(σ/μ)² ≈ 1e-5 relative for f ∝ √(μ/ρ), far
    below these."""
    res = small_spread
    st = res.statistics("f1")
    mean, sd = res.linear["f1"]
    n = st["n"]
    assert n == 2 * res.stats["rows"] and res.failed == 0
    assert abs(st["mean"] - mean) < 3 * st["sd"] / np.sqrt(n), (st, mean)
    assert abs(st["sd"] - sd) < 3 * st["sd"] / np.sqrt(2 * (n - 1)), (st, sd)
    # f ∝ √(μ/ρ) at fixed normalised loads; here P = pA/(μH) varies with μ too, so the
    # first-order sd is not simply ½·1%: check it lies near, not equal (a smoke bound)
    assert 0.3e-2 < sd / mean < 0.8e-2


def test_sobol_indices_of_f1_match_the_linearised_shares(small_spread):
    """For a small spread f1 is linear in (μ, ρ), so S_i = S_Ti = (∂f/∂x_i σ_i)²/σ_f²; the
    exact shares come from the sensitivities and must lie inside the 95% intervals."""
    from demembrane.analyses.sensitivity import sensitivities

    res = small_spread
    case = load_case("vhb4905")
    sens = sensitivities(case, quantities=("f1",))
    sd = {s.key: s.sd for s in res.spreads}
    share = np.array(
        [
            (sens.si["f1"]["shear_modulus"] * sd["material.shear_modulus"]) ** 2,
            (sens.si["f1"]["density"] * sd["membrane.density"]) ** 2,
        ]
    )
    share /= share.sum()
    order = [list(res.parameters).index(k) for k in ("material.shear_modulus", "membrane.density")]
    s = res.sobol["f1"]
    assert covered(s.first[order], s.first_ci[order], share)[0], (s.first, s.first_ci, share)
    assert covered(s.total[order], s.total_ci[order], share)[0], (s.total, s.total_ci, share)


def test_density_does_not_move_the_critical_loads(small_spread):
    """ρ enters only the frequency scale: its total index on every static quantity is 0."""
    res = small_spread
    i = list(res.parameters).index("membrane.density")
    for q in ("critical_pressure", "critical_voltage", "apex"):
        assert abs(res.sobol[q].total[i]) < 1e-12, q


def test_result_outputs(small_spread, tmp_path):
    res = small_spread
    ds = res.to_xarray()
    assert ds.sizes["point"] == res.stats["solves"] and "sobol_total" in ds
    assert "<table>" in res._repr_html_()
    import json

    json.dumps(res.to_dict(), allow_nan=False)
    import matplotlib

    matplotlib.use("Agg")
    axes = res.plot()
    axes[0].figure.savefig(tmp_path / "u.png")


@pytest.mark.parametrize(
    "sets, changes",
    [
        ([], {"material.shear_modulus": 1.08, "membrane.density": 0.95}),
        (["voltage=1 kV"], {"material.shear_modulus": 0.93, "loads.voltage": 1.2}),
        (["pressure=200 Pa"], {"membrane.prestretch": 0.9, "membrane.thickness": 1.05}),
        (["model=gent", "jm=30"], {"material.jm": 1.1, "loads.pressure": 1.5}),
    ],
)
def test_warm_started_critical_loads_equal_the_full_search(sets, changes):
    """A sample's critical loads, refined from the nominal's fold and checked
    (analyses/uncertainty_forward.py), equal those of the full search from the flat state
    with every harmonic watched.  Tolerance 1e-8 relative: both refine the same fold of the
    minimally augmented system to 1e-10 in the load."""
    import demembrane as dm
    from demembrane.analyses import uncertainty_forward as uf
    from demembrane.membrane import as_membrane

    case = load_case("vhb4905", sets)
    ref = uf.reference(case, 1)
    nominal = {
        "material.shear_modulus": case.shear_modulus,
        "membrane.density": case.density,
        "loads.voltage": case.voltage,
        "loads.pressure": case.pressure,
        "membrane.prestretch": case.prestretch,
        "membrane.thickness": case.thickness,
        "material.jm": case.model_parameter,
    }
    values = {k: nominal[k] * f for k, f in changes.items()}
    sample = case.with_spread_values(values)
    uf._CRITICAL.clear()  # nothing reused from another test's problem
    got = dict(zip(uf.quantity_names(1), uf.solve_sample((case, values, ref))["values"]))
    setup = sample.to_setup("static")
    m = as_membrane(setup.membrane)
    s = sample.scales
    # the warm start itself passed its checks (else the sample ran the full search)
    P, phi = setup.loads.pressure, setup.loads.voltage
    for control, fixed, fold in (
        ("pressure", phi, ref.pressure_fold),
        ("voltage", P, ref.voltage_fold),
    ):
        if fold is not None:  # None: the nominal's first instability is no fold (Gent)
            assert uf._warm_fold(m, control, fixed, fold, ref.harmonics) is not None, control
    if "jm" not in str(sets):  # neo-Hookean: both critical loads are folds, warm-started
        assert ref.pressure_fold is not None and ref.voltage_fold is not None
    if "pressure" in ref.absent:
        assert np.isnan(got["critical_pressure"])
    else:
        pc = s.from_pressure(dm.critical_pressure(m, setup.loads.voltage).pressure)
        assert got["critical_pressure"] == pytest.approx(pc, rel=1e-8)
    vc = s.from_voltage(dm.critical_voltage(m, setup.loads.pressure).voltage)
    assert got["critical_voltage"] == pytest.approx(vc, rel=1e-8)
    assert got["voltage_margin"] == pytest.approx(vc - sample.voltage - sample.ac_voltage, rel=1e-8)


@pytest.mark.slow
def test_first_order_estimate_is_about_the_distributions_mean(tmp_path):
    """A uniform pressure on [20, 60] Pa beside a case value of 80 Pa: the first-order
    estimate is linearised about the mean 40 Pa, not the case value (nominal column),
    and a note says they differ.  Tolerance 1e-6 relative: the sensitivities' values and
    the forward solve are the same equilibrium and fold, each converged to ~1e-10."""
    from demembrane import uncertainty
    from demembrane.analyses.uncertainty_forward import quantity_names, reference, solve_sample

    path = tmp_path / "c.toml"
    path.write_text(
        '[material]\nrelative_permittivity = 4.55\nshear_modulus = "25.1 kPa"\n'
        '[membrane]\nprestretch = 3\nundeformed_radius = "14.8 mm"\nthickness = "0.5 mm"\n'
        'electrode_mass_ratio = 4\ndensity = "960 kg/m^3"\n[loads]\npressure = "80 Pa"\n'
        '[uncertainty.pressure]\ndistribution = "uniform"\nlow = "20 Pa"\nhigh = "60 Pa"\n'
    )
    case = load_case(str(path))
    res = uncertainty(case, 48, modes=1, progress=False, workers=1)
    at_mean = dict(
        zip(
            quantity_names(1),
            solve_sample((case, {"loads.pressure": 40.0}, reference(case, 1)))["values"],
        )
    )
    for q in ("f1", "critical_pressure", "pressure_margin", "apex"):
        assert res.linear[q][0] == pytest.approx(at_mean[q], rel=1e-6), q
    assert res.nominal["pressure_margin"] == pytest.approx(at_mean["critical_pressure"] - 80.0)
    assert any("means" in n and "loads.pressure mean 40" in n for n in res.notes), res.notes
    # the sampled mean of the margin is linear in p (p_c does not depend on it): equal
    st = res.statistics("pressure_margin")
    assert st["mean"] == pytest.approx(res.linear["pressure_margin"][0], abs=3 * st["sem"])
