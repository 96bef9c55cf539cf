"""Formula materials in the dynamics (issue 14): `respond`, `integrate`, `sweep` and
`periodic_orbit` run a material given by its formula through the same compiled time step as
the built-ins (the point-kernel contract, `materials.point`), and agree with the equal
built-in material.

Tolerance 1e-10 (the issue's): the formula's compiled derivatives are the same functions as
the built-in law's, evaluated in another order (sympy's expressions against the invariant
chain rule), so they differ by a few ulps per point (≈1e-15 relative); over the few
thousand steps of a stable, non-chaotic run that difference grows at most linearly, to
≈1e-13 here, a margin of about 1000 below the bound.
"""

from __future__ import annotations

import numpy as np
import pytest

import demembrane as dm
from demembrane.analyses.integrate import integrate
from demembrane.analyses.load_history import LoadHistory
from demembrane.analyses.periodic import periodic_orbit
from demembrane.analyses.response import dynamic_membrane, respond
from demembrane.errors import InadmissibleStateError
from demembrane.membrane import Damping, MembraneSpec, Viscoelastic

TOL = 1e-10  # see the module docstring
P, PHI, AC, OMEGA = 0.1, 0.1, 0.01, 2.0  # the paper's §6 case

#: formula, its parameters, and the equal built-in material
PAIRS = {
    "neo-hookean": ("0.5*(I1-3)", {}, dm.neo_hookean()),
    "gent": ("-0.5*jm*log(1-(I1-3)/jm)", {"jm": 97.2}, dm.gent(97.2)),
    "mooney-rivlin": ("0.5*(1-a)*(I1-3) + 0.5*a*(I2-3)", {"a": 0.1}, dm.mooney_rivlin(0.1)),
}


def _pair(name):
    text, params, builtin = PAIRS[name]
    return dm.Material.from_expression(text, **params), builtin


@pytest.mark.parametrize("name", list(PAIRS))
def test_respond_agrees_with_the_builtin(name):
    formula, builtin = _pair(name)
    rf = respond(dynamic_membrane(3.0, formula), P, PHI, AC, OMEGA, 20.0)
    rb = respond(dynamic_membrane(3.0, builtin), P, PHI, AC, OMEGA, 20.0)
    tf, tb = rf.trajectory, rb.trajectory
    assert tf.apex_height.shape == tb.apex_height.shape
    for a, b in [
        (tf.samples, tb.samples),
        (tf.velocities, tb.velocities),
        (tf.apex_height, tb.apex_height),
        (tf.apex_stretch, tb.apex_stretch),
    ]:
        np.testing.assert_allclose(a, b, rtol=0, atol=TOL)
    assert abs(rf.amplitude - rb.amplitude) <= TOL
    assert abs(rf.stretch_amplitude - rb.stretch_amplitude) <= TOL


def test_damped_viscoelastic_integrate_agrees_with_the_builtin():
    """The damped kick and the Maxwell branches act on the formula's stresses too."""
    formula, builtin = _pair("gent")
    loads = LoadHistory.sinusoidal(P, PHI, AC, OMEGA)
    ve = Viscoelastic(0.61, (1.04, 1.06, 0.43), (209.6, 2263.9, 21137.7))
    kw = {"damping": Damping(0.05), "viscoelastic": ve}
    tf = integrate(dynamic_membrane(3.0, formula), loads, 10.0, **kw)
    tb = integrate(dynamic_membrane(3.0, builtin), loads, 10.0, **kw)
    np.testing.assert_allclose(tf.samples, tb.samples, rtol=0, atol=TOL)
    np.testing.assert_allclose(tf.apex_height, tb.apex_height, rtol=0, atol=TOL)


@pytest.mark.parametrize("name", ["neo-hookean", "gent"])
def test_periodic_orbit_agrees_with_the_builtin(name):
    """Shooting converged to 1e-12 (below the 1e-10 compared), with and without damping."""
    formula, builtin = _pair(name)
    for damping in (None, Damping(0.02)):
        of = periodic_orbit(
            dynamic_membrane(3.0, formula), P, PHI, AC, OMEGA, damping=damping, tol=1e-12
        )
        ob = periodic_orbit(
            dynamic_membrane(3.0, builtin), P, PHI, AC, OMEGA, damping=damping, tol=1e-12
        )
        np.testing.assert_allclose(of.y, ob.y, rtol=0, atol=TOL)
        np.testing.assert_allclose(of.apex, ob.apex, rtol=0, atol=TOL)
        assert abs(of.amplitude - ob.amplitude) <= TOL
        # the multipliers as a set (on the unit circle their order by modulus is rounding)
        mf = np.sort_complex(np.round(of.multipliers, 8))
        mb = np.sort_complex(np.round(ob.multipliers, 8))
        np.testing.assert_allclose(mf, mb, rtol=0, atol=1e-7)  # eigenvalues: √ε-conditioned pairs
        assert of.stable == ob.stable and of.loss == ob.loss


def test_sweep_takes_a_formula_spec():
    """A `MembraneSpec` with a formula material pickles to the workers (by its formula)."""
    formula, builtin = _pair("neo-hookean")
    from demembrane.analyses.sweep import sweep

    omegas = [1.8, 2.2]
    sf = sweep(
        MembraneSpec(3.0, formula, mesh="dynamics"),
        P,
        PHI,
        AC,
        omegas,
        20.0,
        workers=2,
        progress=False,
    )
    sb = sweep(
        MembraneSpec(3.0, builtin, mesh="dynamics"),
        P,
        PHI,
        AC,
        omegas,
        20.0,
        workers=2,
        progress=False,
    )
    np.testing.assert_allclose(sf.amplitude, sb.amplitude, rtol=0, atol=TOL)


def test_a_formula_leaving_its_domain_is_refused_as_the_builtin_is():
    """A step load drives a Gent membrane past the lock: both refuse at the same step,
    naming the material (the formula's domain is where its energy is finite and real)."""
    formula = dm.Material.from_expression("-jm/2*log(1-(I1-3)/jm)", jm=10.0)
    loads = LoadHistory.step(0.0, 0.0, 2.0, 0.0, at=0.01)
    errors = []
    for mat in (formula, dm.gent(10.0)):
        with pytest.raises(InadmissibleStateError) as err:
            integrate(dynamic_membrane(2.4, mat), loads, 5.0)
        errors.append(str(err.value))
    assert errors[0].startswith("expression: the energy or its derivatives are not finite")
    assert errors[1].startswith("gent: I1 − 3 = ")
    assert "t = 1.885 of the motion" in errors[0] and "t = 1.885 of the motion" in errors[1]


def test_formula_stepping_is_compiled_once_per_formula(tmp_path, monkeypatch):
    """The stepping kernels of a formula are a copy of `membrane.stepping` importing the
    formula's point module, written once to the cache folder (numba caches it there)."""
    from demembrane.membrane import integrator

    monkeypatch.setenv("DEMEMBRANE_CACHE", str(tmp_path))
    monkeypatch.setattr(integrator, "_STEPPING", {})
    mat = dm.Material.from_expression("0.5*(I1-3) + 0.001*(I2-3)")
    a = integrator.stepping_module(mat.kernel)
    b = integrator.stepping_module(mat.kernel)
    assert a is b
    (copy,) = (tmp_path / "demembrane" / "materials").glob("stepping_*.py")
    src = copy.read_text()
    assert f"from {mat.kernel.module.__name__} import hat_points, stress" in src
    assert integrator.POINT_IMPORT not in src
    from demembrane.membrane import stepping

    assert integrator.stepping_module(dm.gent(3.0).kernel) is stepping
