"""Issue 18, item 1: the sensitivities against finite differences of the forward solve, and
the exact scaling laws of the frequencies.

The forward solve (equilibrium by Newton, eigenvalues by Lanczos, folds by the minimally
augmented system) converges to ≈ 1e-12 relative (folds ≈ 1e-10 in P).  A central
difference of step h = 0.1% extrapolated by Richardson, (4 D(h/2) − D(h))/3, has
truncation O(h⁴): measured 1.5e-8 at 0.95 of the critical pressure, where ω1 ∝ (P_c − P)^¼
bends most (1.3e-6 at h = 0.3%, 1.6e-4 at h = 1%: the h⁴ law), and noise ≈ 1e-12/h ≈ 1e-9
(folds: ≤ 1e-7): 1e-6 relative is above both.  The meshes
are small (6 elements of order 4) to keep the 40 forward runs per case short; the
sensitivities are those of the same discrete model, whatever the mesh.
"""

from __future__ import annotations

import numpy as np
import pytest

import demembrane as dm
from demembrane.analyses.sensitivity import sensitivities
from demembrane.scaling import EPSILON_0

pytestmark = pytest.mark.slow

MESH = dm.MeshSpec(6, 4)
QUANTITIES = ("f1", "f2", "f(1,1)", "f(2,1)", "critical_pressure", "critical_voltage", "apex")
#: The case field that holds each parameter (ε through εr = ε/ε0).
FIELDS = {
    "prestretch": "prestretch",
    "pressure": "pressure",
    "voltage": "voltage",
    "shear_modulus": "shear_modulus",
    "jm": "model_parameter",
    "permittivity": "relative_permittivity",
    "density": "density",
    "thickness": "thickness",
    "radius": "radius",
    "electrode_mass": "electrode_mass_ratio",
}


def forward(case, quantities=QUANTITIES) -> dict:
    """Every quantity of `case` by the forward analyses (SI: Hz, Pa, V, m)."""
    s = case.scales
    setup = case.to_setup(MESH)
    m = setup.membrane.build()
    P, phi = setup.loads.pressure, setup.loads.voltage
    eq = dm.solve_equilibrium(m, P, phi)
    w = dm.natural_modes(eq, count=2).omega
    sp = dm.mode_spectrum(eq, harmonics=[1, 2], count=8)
    out = {"f1": w[0], "f2": w[1], "f(1,1)": sp.omega[sp.select(1, 1)]}
    out["f(2,1)"] = sp.omega[sp.select(2, 1)]
    out = {k: float(s.to_hz(v)) for k, v in out.items()}
    if "critical_pressure" in quantities:
        out["critical_pressure"] = dm.critical_pressure(m, phi).value * s.pressure
    out["critical_voltage"] = dm.critical_voltage(m, P).value * s.voltage
    out["apex"] = eq.apex_height * s.radius
    return out


def richardson(case, parameter: str, quantities=QUANTITIES, rel: float = 1e-3) -> dict:
    """d q/d p of every quantity by Richardson-extrapolated central differences."""
    name = FIELDS[parameter]
    v0 = float(getattr(case, name))
    h = rel * abs(v0)

    def diff(step):
        a = forward(case.with_values(**{name: v0 + step}), quantities)
        b = forward(case.with_values(**{name: v0 - step}), quantities)
        return {q: (a[q] - b[q]) / (2 * step) for q in a}

    d1, d2 = diff(h), diff(h / 2)
    out = {q: (4 * d2[q] - d1[q]) / 3 for q in d1}
    if parameter == "permittivity":  # the case holds εr; d/dε = d/dεr / ε0
        out = {q: v / EPSILON_0 for q, v in out.items()}
    return out


def _vhb(**kw):
    return dm.load_case("vhb4905").with_values(**({"voltage": 1000.0} | kw))


def _near_critical():
    """VHB 4905 at 1 kV and 0.95 of its critical pressure there."""
    case = _vhb()
    pc = dm.critical_pressure(
        case.to_setup(MESH).membrane.build(), case.to_setup(MESH).loads.voltage
    )
    return case.with_values(pressure=0.95 * pc.value * case.scales.pressure)


#: Each case and its quantities: the Gent membrane stiffens and its pressure path has no
#: limit point (`NoLimitPointError`), so it has no critical pressure to differentiate.
WITHOUT_PC = tuple(q for q in QUANTITIES if q != "critical_pressure")
CASES = {
    "vhb4905 at 80 Pa, 1 kV": (_vhb, QUANTITIES),
    "gent jm=97.2, λ0 = 2.5, 300 Pa, 1 kV": (
        lambda: _vhb(model="gent", model_parameter=97.2, prestretch=2.5, pressure=300.0),
        WITHOUT_PC,
    ),
    "vhb4905 at 0.95 of the critical pressure": (_near_critical, QUANTITIES),
}


@pytest.fixture(scope="module", params=list(CASES))
def case_and_result(request):
    make, quantities = CASES[request.param]
    case = make()
    return case, sensitivities(case, quantities, mesh=MESH), forward(case, quantities)


def test_every_sensitivity_matches_finite_differences(case_and_result):
    case, res, base = case_and_result
    worst = {}
    for p in res.parameters:
        fd = richardson(case, p, res.quantities)
        for q in res.quantities:
            got, want = res.si[q][p], fd[q]
            # 1e-6 relative; where the derivative vanishes (ρ for a critical load, Φ at
            # Φ = 0) an absolute floor of an elasticity of 1e-9 (the differences' noise)
            floor = 1e-9 * abs(base[q]) / abs(res.parameter_values[p] or 1.0)
            err = abs(got - want) / max(abs(want), floor / 1e-6)
            worst[(q, p)] = err
            assert abs(got - want) <= 1e-6 * abs(want) + floor, (q, p, got, want)
    # every value is the forward one (the same analyses, 1e-10: the folds' refinement)
    for q in res.quantities:
        assert res.values[q] == pytest.approx(base[q], rel=1e-9), q
    assert max(worst.values()) < 1e-6


def test_elasticities_are_the_derivatives_times_p_over_q(case_and_result):
    _, res, _ = case_and_result
    for q in res.quantities:
        for p in res.parameters:
            pv, e = res.parameter_values[p], res.elasticity[q][p]
            if pv == 0:
                assert np.isnan(e)
            else:  # one multiplication and one division: round-off
                assert e == pytest.approx(res.si[q][p] * pv / res.values[q], rel=1e-14)


def test_frequencies_scale_as_sqrt_mu_over_rho_over_a_at_fixed_normalised_loads():
    """ω ∝ √(μ/ρ)/A exactly: the forward frequencies of a case with μ, ρ, A changed and
    p, Φ moved so that P, φ stay, and the elasticities' combinations (the chain rule)."""
    case = _vhb()
    s = case.scales
    P, phi = case.pressure / s.pressure, case.voltage / s.voltage
    other = case.with_values(shear_modulus=2 * case.shear_modulus, density=3 * case.density)
    other = other.with_values(radius=1.5 * case.radius, thickness=0.7 * case.thickness)
    other = other.with_values(relative_permittivity=2.0 * case.relative_permittivity)
    t = other.scales
    other = other.with_values(pressure=P * t.pressure, voltage=phi * t.voltage)
    a, b = forward(case), forward(other)
    ratio = np.sqrt(2 / 3) / 1.5
    for q in ("f1", "f2", "f(1,1)", "f(2,1)"):
        # the same normalised problem, to the few round-offs of the scales: 1e-12
        assert b[q] / a[q] == pytest.approx(ratio, rel=1e-12), q
    res = sensitivities(case, ("f1", "f(2,1)"), mesh=MESH)
    for q in res.quantities:
        e = res.elasticity[q]
        # at fixed P = pA/(μH), φ = Φ/(H√(μ/ε)): p ∝ μH/A, Φ ∝ H√(μ/ε)
        assert e["shear_modulus"] + e["pressure"] + 0.5 * e["voltage"] == pytest.approx(
            0.5, abs=1e-12
        )
        assert e["density"] == pytest.approx(-0.5, abs=1e-12)
        assert e["radius"] - e["pressure"] == pytest.approx(-1.0, abs=1e-12)
        assert e["thickness"] + e["pressure"] + e["voltage"] == pytest.approx(0.0, abs=1e-12)
        assert e["permittivity"] - 0.5 * e["voltage"] == pytest.approx(0.0, abs=1e-12)


def test_frequencies_scale_as_one_over_sqrt_one_plus_electrode_mass():
    """M = (1 + mₑ) M₀ exactly (a uniform electrode mass: the model's only kind) and K, x₀
    do not depend on mₑ, so ω ∝ 1/√(1 + mₑ) for every mode and harmonic."""
    case = _vhb()
    a = forward(case.with_values(electrode_mass_ratio=0.0))
    b = forward(case.with_values(electrode_mass_ratio=4.0))
    for q in ("f1", "f2", "f(1,1)", "f(2,1)"):
        # one eigen-solve each with M scaled by 5: the solver's round-off, 1e-12
        assert b[q] / a[q] == pytest.approx(1 / np.sqrt(5.0), rel=1e-12), q
    res = sensitivities(case, ("f1", "f(1,1)", "apex"), ["electrode_mass"], mesh=MESH)
    me = case.electrode_mass_ratio
    for q in ("f1", "f(1,1)"):
        assert res.elasticity[q]["electrode_mass"] == pytest.approx(-0.5 * me / (1 + me), abs=1e-15)
    assert res.si["apex"]["electrode_mass"] == 0.0


def test_a_normalised_setup_gives_normalised_values():
    """Without a case: ω in √(μ/ρ)/A, and the physical parameters per unit of their scale
    (the elasticities are those of the case with the same normalised loads)."""
    case = _vhb()
    setup = case.to_setup(MESH)
    res = sensitivities(setup, ("f1", "apex"), mesh=MESH)
    si = sensitivities(case, ("f1", "apex"), mesh=MESH)
    assert res.units["f1"] == "sqrt(mu/rho)/A" and res.scales is None
    assert res.values["f1"] == pytest.approx(si.values["f1"] * 2 * np.pi / case.scales.omega)
    for q in res.quantities:
        for p in res.parameters:
            a, b = res.elasticity[q][p], si.elasticity[q][p]
            assert (np.isnan(a) and np.isnan(b)) or a == pytest.approx(b, rel=1e-12, abs=1e-15)


def test_flat_critical_voltage_scales_exactly_at_zero_pressure():
    # at p = 0 the critical voltage is the flat loss of tension, Φc = H√(μ/ε)·φ_flat(λ0)
    # (docs/model.md): its elasticities are ½ in μ, −½ in ε, 1 in H, 0 in A and ρ, to
    # rounding (the normalised P = pA/(μH) stays 0 whatever μ, H or A; its one-sided
    # derivative must not leak into theirs as 0·NaN)
    case = dm.load_case("vhb4905", ["loads.pressure=0 Pa"])
    e = sensitivities(case, quantities=("critical_voltage",)).elasticity["critical_voltage"]
    want = {"shear_modulus": 0.5, "permittivity": -0.5, "thickness": 1.0}
    want |= {"radius": 0.0, "density": 0.0, "electrode_mass": 0.0}
    for p, v in want.items():
        assert e[p] == pytest.approx(v, abs=1e-12), p
