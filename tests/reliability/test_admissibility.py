"""Issue 13, classes 1 and 12: every material declares its admissible domain, no state
outside it is reported as valid, and `Membrane(...)` validates its arguments.

The domains: neo-Hookean and Mooney–Rivlin λ1, λ2 > 0; Gent I1 − 3 < Jm; Arruda–Boyce
chain stretch √(I1/3) < λm; a formula: Ŵ and its derivatives finite and real.
"""

import re

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

import demembrane as dm
from demembrane.errors import (
    InadmissibleStateError,
    InputError,
    NoEquilibriumError,
    NumericalError,
)
from demembrane.materials.base import first_invariant

GENT_FORMULA = "-jm/2*log(1-(I1-3)/jm)"

#: name -> (material, the phrase a refusal must contain, analytic predicate of the domain)
MATERIALS = {
    "neo-hookean": (dm.neo_hookean(), "not positive", lambda a, b: (a > 0) & (b > 0)),
    "mooney-rivlin": (dm.mooney_rivlin(0.2), "not positive", lambda a, b: (a > 0) & (b > 0)),
    "gent jm=3": (dm.gent(3.0), "I1 − 3", lambda a, b: first_invariant(a, b) - 3 < 3.0),
    "gent jm=10": (dm.gent(10.0), "I1 − 3", lambda a, b: first_invariant(a, b) - 3 < 10.0),
    "arruda-boyce λm=1.5": (
        dm.arruda_boyce(1.5),
        "chain stretch √(I1/3)",
        lambda a, b: np.sqrt(first_invariant(a, b) / 3) < 1.5,
    ),
    "arruda-boyce λm=2.2": (
        dm.arruda_boyce(2.2),
        "chain stretch √(I1/3)",
        lambda a, b: np.sqrt(first_invariant(a, b) / 3) < 2.2,
    ),
    "formula gent jm=3": (
        dm.Material.from_expression(GENT_FORMULA, jm=3.0),
        "not finite and real",
        lambda a, b: first_invariant(a, b) - 3 < 3.0,
    ),
}

rng = np.random.default_rng(13)
# stretches on both sides of every limit, and some non-positive ones
A = np.concatenate([rng.uniform(0.3, 3.5, 300), [-1.0, 0.0, 1.0, 2.0]])
B = np.concatenate([rng.uniform(0.3, 3.5, 300), [1.0, 1.0, 0.0, -0.5]])


def _far_from_limit(name, a, b):
    """Points not within round-off of the limit, where the two predicates may differ."""
    mat = MATERIALS[name][0]
    if mat.limit is None and "formula" not in name:
        return np.ones(a.shape, bool)
    i1 = first_invariant(np.where(a > 0, a, 1.0), np.where(b > 0, b, 1.0))
    bound = {"gent jm=3": 6.0, "gent jm=10": 13.0, "formula gent jm=3": 6.0}.get(name)
    if bound is None:
        bound = 3 * mat.limit.bound**2
    # relative margin 1e-9: the kernel tests g = 1 − (I1 − 3)/Jm, the predicate I1 − 3 < Jm
    return np.abs(i1 - bound) > 1e-9 * bound


@pytest.mark.parametrize("name", MATERIALS)
def test_predicate_is_the_declared_domain(name):
    mat, _, inside = MATERIALS[name]
    with np.errstate(all="ignore"):
        expected = inside(A, B) & (A > 0) & (B > 0)  # every domain requires λ1, λ2 > 0
    keep = _far_from_limit(name, A, B)
    np.testing.assert_array_equal(mat.admissible(A, B, 0.05)[keep], expected[keep])


@pytest.mark.parametrize("name", MATERIALS)
@pytest.mark.parametrize("phi", [0.0, 0.1])
def test_kernels_mark_every_inadmissible_point(name, phi):
    """Ŵ = inf and NaN derivatives outside the domain; finite inside."""
    mat = MATERIALS[name][0]
    ok = mat.admissible(A, B, phi)
    hat = mat.evaluate_raw(A, B, phi)
    assert np.all(np.isinf(hat[~ok, 0]))
    assert np.all(np.isnan(hat[~ok, 1:]))
    assert np.all(np.isfinite(hat[ok]))


@pytest.mark.parametrize(
    "name", ["gent jm=3", "gent jm=10", "arruda-boyce λm=1.5", "formula gent jm=3"]
)
def test_time_stepping_stresses_are_nan_outside(name):
    """The force kernel of the time stepping (the point kernel's `stress`) returns NaN
    beyond the limit, so a trajectory that leaves the domain shows it; inside it agrees
    with `hat_points`."""
    mat = MATERIALS[name][0]
    kernel = mat.kernel
    ok = mat.admissible(A, B, 0.1)
    hat = mat.evaluate_raw(A, B, 0.1)
    for k in np.flatnonzero((A > 0) & (B > 0)):
        s1, s2 = kernel.module.stress(kernel.law, A[k], B[k], 0.1)
        if ok[k]:
            # the same formula evaluated in another order: round-off of a few ulps of |s|
            np.testing.assert_allclose([s1, s2], hat[k, 1:3], rtol=1e-12, atol=1e-12)
        else:
            assert np.isnan(s1) and np.isnan(s2)


@pytest.mark.parametrize(
    "material, prestretch, phrase",
    [
        (dm.gent(3.0), 3.0, "gent: I1 − 3 = 15.0123 exceeds jm = 3"),
        (dm.gent(3.0), 1.8, "exceeds jm = 3"),
        (dm.gent(10.0), 2.6, "exceeds jm = 10"),
        (dm.arruda_boyce(1.5), 3.0, "exceeds stretch_limit = 1.5"),
        (dm.arruda_boyce(1.5), 1.9, "exceeds stretch_limit = 1.5"),
        (dm.arruda_boyce(2.0), 2.5, "exceeds stretch_limit = 2"),
        (MATERIALS["formula gent jm=3"][0], 3.0, "not finite and real"),
        (MATERIALS["formula gent jm=3"][0], 1.8, "not finite and real"),
    ],
)
def test_prestretch_outside_the_domain_is_refused(material, prestretch, phrase):
    with pytest.raises(InadmissibleStateError, match=re.escape(phrase)) as err:
        dm.Membrane(prestretch, material, elements=2, order=2)
    assert "prestretch" in str(err.value) and "\n" not in str(err.value)
    ok = dm.Membrane(1.2, material, elements=2, order=2)
    with pytest.raises(InadmissibleStateError, match=re.escape(phrase)):
        ok.with_prestretch(prestretch)


@pytest.mark.parametrize("name", ["gent jm=3", "arruda-boyce λm=1.5", "formula gent jm=3"])
@pytest.mark.parametrize("apex", [1.5, 3.0, 6.0])
def test_state_check_names_the_limit_and_where(name, apex):
    mat, phrase, _ = MATERIALS[name]
    m = dm.Membrane(1.2, mat, elements=3, order=3)
    x = m.cap_state(apex)
    g = m.gauss_state(x, 0.0)
    assert not g.valid
    assert not np.all(mat.admissible(g.l1, g.l2, 0.0))
    with pytest.raises(InadmissibleStateError, match=re.escape(phrase)) as err:
        m.check_admissible(x, 0.0, where="the equilibrium")
    assert "at the equilibrium" in str(err.value)
    m.check_admissible(m.cap_state(0.1), 0.0, where="the equilibrium")  # inside: no error
    assert m.gauss_state(m.cap_state(0.1), 0.0).valid


@pytest.mark.parametrize(
    "kwargs, parameter",
    [
        ({"material": "gent"}, "material"),
        ({"material": None}, "material"),
        ({"order": True}, "order"),
        ({"order": 0}, "order"),
        ({"order": 13}, "order"),
        ({"order": 2.0}, "order"),
        ({"elements": 0}, "elements"),
        ({"elements": -3}, "elements"),
        ({"elements": 1.5}, "elements"),
        ({"elements": False}, "elements"),
        ({"elements": "4"}, "elements"),
        ({"elements": 10**9}, "elements"),
        ({"elements": 5000, "order": 12}, "elements·order"),
        ({"elements": 1, "order": 1}, "elements·order"),
        ({"quadrature": -1}, "quadrature"),
        ({"quadrature": 1.5}, "quadrature"),
        ({"electrode_mass": -1.0}, "electrode_mass"),
        ({"electrode_mass": 1e300}, "electrode_mass"),
        ({"electrode_mass": float("nan")}, "electrode_mass"),
        ({"electrode_mass": "heavy"}, "electrode_mass"),
    ],
)
def test_membrane_arguments_are_checked(kwargs, parameter):
    with pytest.raises(InputError, match=parameter) as err:
        dm.Membrane(3.0, **kwargs)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize(
    "prestretch", [0.5, 0.999, -1.0, 0.0, 1e300, 1001.0, float("nan"), float("inf"), True, "3"]
)
def test_prestretch_range(prestretch):
    with pytest.raises(InputError, match="prestretch"):
        dm.Membrane(prestretch)
    with pytest.raises(InputError, match="prestretch"):
        dm.Membrane(2.0, elements=2, order=2).with_prestretch(prestretch)


@pytest.mark.parametrize(
    "elements, order, prestretch", [(1, 2, 1.0), (2, 1, 3.0), (4, 4, 1000.0), (1, 12, 2.0)]
)
def test_small_and_extreme_meshes_build(elements, order, prestretch):
    m = dm.Membrane(prestretch, elements=elements, order=order)
    assert m.n_dof == 2 * (elements * order + 1) - 3
    m.check_admissible(m.flat_state(), 0.0, where="the prestretch")


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -1.0, 0.0, "x", True, None])
def test_material_parameters_are_checked(value):
    for ctor in (dm.gent, dm.arruda_boyce, dm.mooney_rivlin):
        if ctor is dm.mooney_rivlin and value == 0.0:
            continue  # α = 0 is a valid Mooney–Rivlin (neo-Hookean)
        with pytest.raises(InputError):
            ctor(value)


@pytest.mark.parametrize("spec", ["gent:jm=nan", "gent:jm=inf", "arruda-boyce:stretch_limit=nan"])
def test_material_specs_with_non_finite_parameters(spec):
    with pytest.raises(InputError, match="finite"):
        dm.material_by_name(spec)


# -- the property: random loads give an admissible state or a refusal naming the limit -----
PROPERTY_MATERIALS = [
    "neo-hookean",
    "gent jm=3",
    "arruda-boyce λm=1.5",
    "mooney-rivlin",
    "formula gent jm=3",
]


@pytest.mark.parametrize("name", PROPERTY_MATERIALS)
@settings(
    max_examples=10,
    deadline=None,
    # no shrinking: a failing solve costs seconds, and the failing example is printed as is
    phases=[Phase.explicit, Phase.reuse, Phase.generate],
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(
    prestretch=st.floats(1.0, 3.0),
    pressure=st.floats(0.0, 3.0),
    voltage=st.floats(0.0, 0.6),
)
def test_equilibria_are_admissible_or_refused_naming_the_limit(name, prestretch, pressure, voltage):
    mat, phrase, _ = MATERIALS[name]
    try:
        m = dm.Membrane(prestretch, mat, elements=4, order=4)
        eq = dm.solve_equilibrium(m, pressure, voltage)
    except InadmissibleStateError as exc:
        assert phrase in str(exc) and "\n" not in str(exc)
        return
    except NoEquilibriumError:
        return  # beyond the critical state: a refusal of the load, not of the material
    # anything else (a NumericalError "stalled", say) is a failure: a stall at the edge of the
    # domain must be refused naming the limit (`Membrane.limit_stall_error`)
    g = m.gauss_state(eq.x, voltage)
    assert np.all(mat.admissible(g.l1, g.l2, voltage))
    assert np.all(np.isfinite(eq.s1)) and np.all(np.isfinite(eq.s2))


@pytest.mark.parametrize(
    "material, prestretch, pressure",
    [(dm.arruda_boyce(1.5), 1.75, 1.19), (dm.arruda_boyce(1.5), 1.8, 0.5)],
)
def test_stall_at_the_limit_is_named(material, prestretch, pressure):
    """States close to the lock give the refusal a stalled solver must raise; others none."""
    m = dm.Membrane(prestretch, material, elements=4, order=4)
    eq = dm.solve_equilibrium(m, pressure, 0.0)
    err = m.limit_stall_error(eq.x, "load fraction 0.9")
    assert isinstance(err, InadmissibleStateError)
    assert "stretch_limit = 1.5" in str(err) and "load fraction 0.9" in str(err)
    assert m.limit_stall_error(m.cap_state(0.01), "the start") is None
    nh = dm.Membrane(prestretch, dm.neo_hookean(), elements=4, order=4)
    assert nh.limit_stall_error(eq.x, "x") is None


@pytest.mark.parametrize(
    "args, phrase",
    [
        (["equilibrium", "--material", "gent:jm=3", "--json"], "I1 − 3 = 15.0123 exceeds jm = 3"),
        (["modes", "--material", "arruda-boyce:stretch_limit=1.5"], "exceeds stretch_limit = 1.5"),
        (["critical", "--material", "gent:jm=2", "--prestretch", "2"], "exceeds jm = 2"),
        (["equilibrium", "--elements", "1", "--order", "1"], "elements·order"),
        (["critical", "--prestretch", "1e300"], "prestretch must be in [1, 1000]"),
        (["equilibrium", "--material", "gent:jm=nan"], "finite"),
    ],
)
def test_cli_refuses_in_one_line(args, phrase):
    """The examples of issue 13: exit status 2, one line naming the limit, no output."""
    from click.testing import CliRunner

    from demembrane.cli import main

    r = CliRunner().invoke(main, args)
    assert r.exit_code == 2
    assert phrase in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert r.stdout == ""


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_state_is_a_numerical_failure(bad):
    m = dm.Membrane(2.0, elements=2, order=2)
    x = m.flat_state()
    x[1] = bad
    with pytest.raises(NumericalError, match="the orbit has non-finite"):
        m.check_admissible(x, 0.0, where="the orbit")
    with pytest.raises(InputError, match="entries"):
        m.check_admissible(x[:-1], 0.0)
